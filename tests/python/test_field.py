"""rftaxis.Field: the numbers of `rftaxis field --points`, bit for bit; shapes, dtypes, bad arrays."""

import csv

import numpy as np
import pytest

import rftaxis


def cli_points(cli, tmp_path, scenario, points, episode):
    """(mean, received) as (N, nodes) arrays from `rftaxis field --points` (round-trip CSV numbers)."""
    f = tmp_path / "points.csv"
    dims = points.shape[1]
    with open(f, "w") as out:
        out.write("x,y,z\n" if dims == 3 else "x,y\n")
        for p in points:
            out.write(",".join(repr(float(v)) for v in p) + "\n")
    out_dir = tmp_path / "out"
    cli.run("field", "--scenario", scenario, "--points", f, "--episode", episode, "--out", out_dir)
    rows = list(csv.DictReader(open(out_dir / "field_points.csv")))
    nodes = len(rows) // len(points)
    mean = np.array([float(r["mean_dbm"]) for r in rows]).reshape(len(points), nodes)
    received = np.array([float(r["received_dbm"]) for r in rows]).reshape(len(points), nodes)
    return mean, received


@pytest.mark.parametrize("name, episode", [("office.yaml", 1), ("flying_3d.yaml", 0), ("bridge.yaml", 2)])
def test_field_equals_cli_points_exactly(cli, tmp_path, source_dir, name, episode):
    path = source_dir / "examples" / name
    s = rftaxis.Scenario.load(path)
    (x0, y0, z0), (x1, y1, z1) = s.bounds
    rng = np.random.default_rng(3)
    n = 200
    cols = [rng.uniform(x0, x1, n), rng.uniform(y0, y1, n)]
    if s.dimensions == 3:
        cols.append(rng.uniform(z0, z1, n))
    pts = np.column_stack(cols)
    field = s.field(episode=episode)
    mean, received = field.mean_dbm(pts), field.received_dbm(pts)
    want_mean, want_received = cli_points(cli, tmp_path, path, pts, episode)
    assert mean.shape == (n, len(s.node_names)) and received.shape == mean.shape
    assert np.array_equal(mean, want_mean)
    assert np.array_equal(received, want_received)


def test_shapes_dtypes_and_worlds(source_dir):
    s = rftaxis.Scenario.load(source_dir / "examples" / "bridge.yaml")
    field = s.field()
    assert field.node_names == s.node_names and len(field.node_names) == 2
    pts = np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]])
    out = field.received_dbm(pts)
    assert out.dtype == np.float64 and out.shape == (3, 2) and out.flags["C_CONTIGUOUS"]
    assert field.mean_dbm(np.empty((0, 2))).shape == (0, 2)
    # a 2-D world ignores z, as `field --points` reads x,y[,z]
    pts3 = np.column_stack([pts, [7.0, 8.0, 9.0]])
    assert np.array_equal(field.received_dbm(pts3), out)
    # a list is taken as an array
    assert np.array_equal(field.received_dbm(pts.tolist()), out)
    # different episodes, different worlds; the same episode, the same world
    assert not np.array_equal(s.field(episode=1).mean_dbm(pts), field.mean_dbm(pts))
    assert np.array_equal(s.field(episode=0).mean_dbm(pts), field.mean_dbm(pts))
    assert field.seed == s.seed and s.field(seed=99).seed == 99


def test_bad_arrays_raise_value_error(source_dir):
    field = rftaxis.Scenario.default().field()
    big = np.zeros((10, 4))
    with pytest.raises(ValueError, match="C-contiguous"):
        field.received_dbm(big[:, :2])  # a column slice: strided
    with pytest.raises(ValueError, match="C-contiguous"):
        field.mean_dbm(np.asfortranarray(np.zeros((5, 2))))
    with pytest.raises(ValueError, match=r"shape \(N, 2\) or \(N, 3\).*got \(10, 4\)"):
        field.received_dbm(big)
    with pytest.raises(ValueError, match=r"got \(3,\)"):
        field.received_dbm(np.zeros(3))
    with pytest.raises(ValueError, match="shape"):
        field.received_dbm(np.zeros((2, 2, 2)))
    with pytest.raises(ValueError, match="float64"):
        field.received_dbm(np.zeros((5, 2), dtype=np.float32))
    with pytest.raises(ValueError, match="float64"):
        field.received_dbm(np.zeros((5, 2), dtype=np.int64))
    bad = np.zeros((5, 2))
    bad[3, 1] = np.nan
    with pytest.raises(ValueError, match="row 3 is not finite"):
        field.received_dbm(bad)
    flying = rftaxis.Scenario.load(source_dir / "examples" / "flying_3d.yaml").field()
    with pytest.raises(ValueError, match="3-D world needs"):
        flying.received_dbm(np.zeros((4, 2)))
