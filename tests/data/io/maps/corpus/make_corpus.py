#!/usr/bin/env python3
"""Writes the map-image seed corpus (the map_fuzz target's seeds, replayed by tests/io/map_image_test):
tiny PGM and PNG images of every kind the reader decodes, and a few broken ones. MANIFEST.tsv names
what each must read as with map_server's defaults (trinary, occupied_thresh 0.65, free_thresh 0.196):
rows top first, '#' occupied, '.' free, '?' unknown, joined by '|'; or 'error'.
Standard library only; rerun after editing: python3 make_corpus.py"""
import struct
import zlib
from pathlib import Path

HERE = Path(__file__).resolve().parent

GRAY, RGB, PALETTE, GRAY_ALPHA, RGBA = 0, 2, 3, 4, 6
CHANNELS = {GRAY: 1, RGB: 3, PALETTE: 1, GRAY_ALPHA: 2, RGBA: 4}
# Adam7 passes: x start, y start, x step, y step (PNG spec, section 8.2).
ADAM7 = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2)]


def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def pack_row(pixels, bit_depth):
    """Filter type 0 + the samples (pixels = list of channel tuples)."""
    samples = [v for p in pixels for v in p]
    if bit_depth == 16:
        return b"\x00" + b"".join(struct.pack(">H", v) for v in samples)
    if bit_depth == 8:
        return b"\x00" + bytes(samples)
    out, acc, n = bytearray(), 0, 0
    for v in samples:
        acc = (acc << bit_depth) | v
        n += bit_depth
        if n == 8:
            out.append(acc)
            acc, n = 0, 0
    if n:
        out.append(acc << (8 - n))
    return b"\x00" + bytes(out)


def png(rows, color_type, bit_depth=8, plte=None, trns=None, interlace=False):
    """rows: top row first, each a list of channel tuples."""
    h, w = len(rows), len(rows[0])
    if interlace:
        raw = b""
        for xs, ys, dx, dy in ADAM7:
            for y in range(ys, h, dy):
                sub = [rows[y][x] for x in range(xs, w, dx)]
                if sub:
                    raw += pack_row(sub, bit_depth)
    else:
        raw = b"".join(pack_row(r, bit_depth) for r in rows)
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, bit_depth, color_type, 0, 0, int(interlace)))
    if plte:
        out += chunk(b"PLTE", b"".join(bytes(c) for c in plte))
    if trns:
        out += chunk(b"tRNS", bytes(trns))
    return out + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def grey(values_rows, scale=1):
    return [[(v * scale,) for v in row] for row in values_rows]


def p5(values_rows, maxval=255):
    h, w = len(values_rows), len(values_rows[0])
    body = b"".join((struct.pack(">H", v) if maxval >= 256 else bytes([v])) for row in values_rows for v in row)
    return f"P5\n{w} {h}\n{maxval}\n".encode() + body


# 0 occupied, 254 free, 205 unknown (map_saver's values)
G = [[0, 254, 205, 254], [254, 0, 254, 205], [205, 254, 0, 254]]
G_ROWS = "#.?.|.#.?|?.#."

CASES = [
    ("p5_8bit.pgm", p5(G), G_ROWS),
    ("p5_16bit.pgm", p5([[v * 257 for v in r] for r in G], 65535), G_ROWS),
    ("p2_comments.pgm", b"P2\n# a comment\n4 3 # size\n255\n" + b"\n".join(
        b" ".join(str(v).encode() for v in r) for r in G) + b"\n", G_ROWS),
    ("gray8.png", png(grey(G), GRAY), G_ROWS),
    ("gray16.png", png(grey(G, 257), GRAY, 16), G_ROWS),
    ("gray1.png", png([[(0,), (1,), (1,)], [(1,), (0,), (1,)]], GRAY, 1), "#..|.#."),
    ("gray8_adam7.png", png(grey([[(x * 7 + y * 3) % 3 * 127 for x in range(9)] for y in range(9)]), GRAY,
                            interlace=True), None),
    # grey + alpha: alpha averaged in (trinary): (3*255 + 0) / 4 -> occ .25 -> unknown
    ("gray_alpha8.png", png([[(255, 255), (255, 0), (0, 255)]], GRAY_ALPHA), ".?#"),
    ("rgb8.png", png([[(255, 0, 0), (255, 255, 0), (255, 255, 255)]], RGB), "#?."),
    ("rgba8.png", png([[(255, 255, 255, 255), (255, 255, 255, 0), (0, 0, 0, 255)]], RGBA), ".?#"),
    ("rgba16.png", png([[(65535, 65535, 65535, 65535), (0, 0, 0, 65535)]], RGBA, 16), ".#"),
    ("palette2_trns.png", png([[(0,), (1,), (2,), (3,)]], PALETTE, 2,
                              plte=[(0, 0, 0), (255, 255, 255), (205, 205, 205), (255, 255, 255)],
                              trns=[255, 255, 255, 0]), "#..?"),
]
# Broken seeds: a cut PNG, a PNG with a bad IHDR checksum, a PGM one byte short.
good_png = png(grey(G), GRAY)
bad_crc = bytearray(good_png)
bad_crc[29] ^= 1
CASES += [
    ("cut.png", good_png[: len(good_png) - 20], "error"),
    ("bad_crc.png", bytes(bad_crc), "error"),
    ("short.pgm", p5(G)[:-1], "error"),
]

# The interlaced case's expected rows, from its values: 0 occupied, 127 unknown, 254 free.
def rows_text(values_rows):
    return "|".join("".join("#" if v < 89 else ("." if v > 205 else "?") for v in r) for r in values_rows)


if __name__ == "__main__":
    manifest = ["# file\texpected rows (top first, '|' between rows) or error"]
    for name, data, rows in CASES:
        if rows is None:
            rows = rows_text([[(x * 7 + y * 3) % 3 * 127 for x in range(9)] for y in range(9)])
        (HERE / name).write_bytes(data)
        manifest.append(f"{name}\t{rows}")
    (HERE / "MANIFEST.tsv").write_text("\n".join(manifest) + "\n")
    print(f"wrote {len(CASES)} images to {HERE}")
