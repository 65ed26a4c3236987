"""Stability envelopes from Python: the closed-form circle, the CLI's own points and
boundary bit for bit, any thread count, and bad files naming the key."""

import csv

import numpy as np
import pytest

import tetherlyap as tl


def test_the_circle_is_found_and_equals_the_cli(cli, repo_root, tmp_path):
    f = repo_root / "examples" / "envelopes" / "circle.toml"
    one = tl.envelope(f, threads=1)
    two = tl.envelope(f, threads=2)
    assert [p.index for p in one.points] == [p.index for p in two.points]
    np.testing.assert_array_equal(one.boundary_points, two.boundary_points)
    # λ1 = a² + b² − 1: the boundary is the unit circle, within a cell, at ≤ 25 % cost.
    r = np.hypot(one.boundary_points[:, 0], one.boundary_points[:, 1])
    assert np.all(np.abs(r - 1) <= 3 / 63) and len(r) > 100
    assert one.ratio <= 0.25 and one.dense_points == 4096
    # The CLI's run of the same file: the same points and boundary, exactly.
    out = tmp_path / "o"
    j = cli("envelope", f, "--out", out, "--json")
    assert j["evaluations"] == one.evaluations
    with open(out / "points.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert [int(x["index"]) for x in rows] == [p.index for p in one.points]
    assert [float(x["lambda1"]) for x in rows] == [p.value for p in one.points]
    assert [x["class"] for x in rows] == [p["class"] for p in one.points]
    with open(out / "boundary.csv") as fh:
        b = np.array([[float(x["a"]), float(x["b"])] for x in csv.DictReader(fh)])
    np.testing.assert_array_equal(b, one.boundary_points)
    # The operator's table: at a ≈ 0 the stable b run from about −1 to 1.
    mid = min(one.operator_table, key=lambda row: abs(row.first))
    (lo, hi), = mid.stable
    assert lo == pytest.approx(-1, abs=0.01) and hi == pytest.approx(1, abs=0.01)


def test_bad_envelope_text_names_the_key(repo_root):
    text = (repo_root / "examples" / "envelopes" / "circle.toml").read_text()
    where = repo_root / "examples" / "envelopes"
    with pytest.raises(tl.SweepError, match="envelope.resolution") as e:
        tl.envelope(text.replace("resolution = 64", "resolution = 1"), directory=where)
    assert e.value.key == "envelope.resolution"
    with pytest.raises(tl.SweepError, match="envelope.quantity"):
        tl.envelope(text.replace('quantity = "lambda1"', 'quantity = "lambda3"'), directory=where)
    with pytest.raises(tl.SettingsError):
        tl.envelope(text, directory=where, threads=0)
