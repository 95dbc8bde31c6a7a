#!/usr/bin/env python3
"""Rasterises the Kolakowski flat (layout.csv of the BLE RSS dataset, CC BY 4.0; see
examples/maps/README.md) into a ROS map_server map: examples/maps/kolakowski_flat.pgm + .yaml.

layout.csv is one closed polyline (first vertex = last) of axis-aligned segments: the outline of the
flat's floor, walls excluded. Interior walls appear as notches in it (their two faces, 0.10-0.19 m
apart); the outer walls only by their inner face. Cells of 5 cm:
  centre inside the outline                        -> free     (254)
  centre outside, within WALL_M of the outline     -> occupied (0): the outer walls, drawn WALL_M thick,
                                                      and every interior wall (all thinner than 2 WALL_M)
  anything else (beyond the flat, and the margin)  -> unknown  (205)
  unknown pockets walled in (not 4-connected to the grid's border through unknown cells) -> occupied:
  the cores of wall blocks thicker than 2 WALL_M (one, 0.44 m x 0.44 m, by the hall), which would
  otherwise give a ray through them two wall losses instead of one.
The grid is the outline's bounding box plus MARGIN_M on each side. Arithmetic is in integer
millimetres: cell centres lie at 25 mm (mod 50 mm) and the vertices at multiples of 10 mm, so no centre
falls on the outline or at exactly WALL_M from it and the result does not depend on rounding.
Standard library only. Usage: scripts/make_flat_map.py [LAYOUT_CSV] [OUT_DIR]
"""
import csv
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LAYOUT = ROOT.parent / "shared/data/rssi-maps/kolakowski-ble-robot/layout.csv"
OUT_DIR = ROOT / "examples/maps"
NAME = "kolakowski_flat"
RES_MM = 50        # 0.05 m cells
MARGIN_MM = 500    # 0.5 m around the outline's bounding box
WALL_MM = 200      # outer wall thickness beyond the outline (about the thickest interior wall, 0.19 m)
FREE, OCCUPIED, UNKNOWN = 254, 0, 205  # map_saver's grey levels


def read_outline(path):
    with open(path, newline="") as f:
        pts = [(round(float(r["x"]) * 1000), round(float(r["y"]) * 1000)) for r in csv.DictReader(f)]
    if pts[0] != pts[-1]:
        raise SystemExit(f"{path}: the polyline is not closed")
    segments = list(zip(pts[:-1], pts[1:]))
    for a, b in segments:
        if a[0] != b[0] and a[1] != b[1]:
            raise SystemExit(f"{path}: segment {a}-{b} is not axis-aligned")
    return pts[:-1], segments


def inside(x, y, segments):
    """Even-odd rule, ray towards +x (no centre lies on a segment or at a vertex's y)."""
    crossings = 0
    for (x0, y0), (x1, y1) in segments:
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            crossings += 1
    return crossings % 2 == 1


def distance_sq(x, y, segments):
    """Squared distance to the nearest axis-aligned segment [mm^2], exact integers."""
    best = None
    for (x0, y0), (x1, y1) in segments:
        dx = max(min(x0, x1) - x, 0, x - max(x0, x1))
        dy = max(min(y0, y1) - y, 0, y - max(y0, y1))
        d = dx * dx + dy * dy
        best = d if best is None or d < best else best
    return best


def fill_pockets(pixels, width, height):
    """Unknown cells not 4-connected to the border through unknown cells become occupied; returns how many."""
    reached = bytearray(width * height)
    stack = [r * width + c for r in range(height) for c in range(width)
             if (r in (0, height - 1) or c in (0, width - 1)) and pixels[r * width + c] == UNKNOWN]
    for i in stack:
        reached[i] = 1
    while stack:
        i = stack.pop()
        r, c = divmod(i, width)
        for rr, cc in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
            j = rr * width + cc
            if 0 <= rr < height and 0 <= cc < width and not reached[j] and pixels[j] == UNKNOWN:
                reached[j] = 1
                stack.append(j)
    filled = 0
    for i, v in enumerate(pixels):
        if v == UNKNOWN and not reached[i]:
            pixels[i] = OCCUPIED
            filled += 1
    return filled


def main():
    layout = Path(sys.argv[1]) if len(sys.argv) > 1 else LAYOUT
    out_dir = Path(sys.argv[2]) if len(sys.argv) > 2 else OUT_DIR
    vertices, segments = read_outline(layout)
    min_x = min(p[0] for p in vertices) - MARGIN_MM
    min_y = min(p[1] for p in vertices) - MARGIN_MM
    width = math.ceil((max(p[0] for p in vertices) + MARGIN_MM - min_x) / RES_MM)
    height = math.ceil((max(p[1] for p in vertices) + MARGIN_MM - min_y) / RES_MM)

    pixels = bytearray()  # image row 0 is the top of the map
    for r in range(height):
        cy = min_y + (height - 1 - r) * RES_MM + RES_MM // 2
        for c in range(width):
            cx = min_x + c * RES_MM + RES_MM // 2
            if inside(cx, cy, segments):
                pixels.append(FREE)
            elif distance_sq(cx, cy, segments) <= WALL_MM * WALL_MM:
                pixels.append(OCCUPIED)
            else:
                pixels.append(UNKNOWN)
    pockets = fill_pockets(pixels, width, height)
    counts = {v: pixels.count(v) for v in (FREE, OCCUPIED, UNKNOWN)}

    out_dir.mkdir(parents=True, exist_ok=True)
    header = (f"P5\n# {NAME}: the Kolakowski BLE dataset's flat (layout.csv, CC BY 4.0), "
              f"scripts/make_flat_map.py\n{width} {height}\n255\n")
    (out_dir / f"{NAME}.pgm").write_bytes(header.encode() + bytes(pixels))
    (out_dir / f"{NAME}.yaml").write_text(
        f"# The Kolakowski flat as a ROS map_server map (scripts/make_flat_map.py; see README.md here).\n"
        f"image: {NAME}.pgm\n"
        f"resolution: {RES_MM / 1000}\n"
        f"origin: [{min_x / 1000}, {min_y / 1000}, 0.0]\n"
        f"negate: 0\n"
        f"occupied_thresh: 0.65\n"
        f"free_thresh: 0.196\n"
        f"mode: trinary\n")
    print(f"{NAME}: {width} x {height} cells of {RES_MM} mm, origin ({min_x / 1000}, {min_y / 1000}) m; "
          f"free {counts[FREE]}, occupied {counts[OCCUPIED]} ({pockets} of them walled-in pockets), "
          f"unknown {counts[UNKNOWN]}")


if __name__ == "__main__":
    main()
