"""Flight logs from Python against the CLI's flightlog on the same real PX4 logs; a log
with a damaged record; logs from columns and CSV; stability maps equal to the CLI's sweep
on any thread count."""

import json

import numpy as np
import pytest

import tetherlyap as tl


def test_a_real_log_equals_the_cli(cli, ulog_dir):
    path = ulog_dir / "sample_log_small.ulg"
    j = cli("flightlog", path, "--phase", "a=1:5", "--json")
    log = tl.read_flight_log(path)
    assert len(log.t) == j["samples"] and log.dt == pytest.approx(j["dt"], rel=1e-15)
    assert log.time_origin == pytest.approx(j["time_origin"]) and log.damage is None
    r = tl.flightlog(log, phases={"a": (1, 5)})
    for key, c in j["phases"][0]["channels"].items():
        got = r.phases[0].channels[key]
        assert got.std == pytest.approx(c["std"], rel=1e-12), key
        if c["lyapunov"] is None:
            assert got.lyapunov is None
        else:
            assert got.lyapunov == pytest.approx(c["lyapunov"], rel=1e-12), key
        assert got.reliable == c["reliable"]


def test_detect_phases_reports_why_none_are_found(cli, ulog_dir):
    path = ulog_dir / "quadrotor_local.ulg"
    j = cli("flightlog", path, "--detect-phases", "--json")
    r = tl.flightlog(path, detect_phases=True)
    assert [p.name for p in r.phases] == [p["name"] for p in j["phases"]]
    assert r.phase_detection_failed == j["phase_detection_failed"]


def test_a_damaged_log_names_the_offset_and_can_be_read_up_to_it(ulog_dir, tmp_path):
    data = (ulog_dir / "sample_log_small.ulg").read_bytes()
    cut = tmp_path / "cut.ulg"
    cut.write_bytes(data[: len(data) // 2 + 3])
    with pytest.raises(tl.LogError, match="allow_truncated") as e:
        tl.read_flight_log(cut)
    assert isinstance(e.value.offset, int) and 0 < e.value.offset <= len(data) // 2 + 3
    log = tl.read_flight_log(cut, allow_truncated=True)
    assert log.damage.offset == e.value.offset and log.t[-1] > 1.0
    notulog = tmp_path / "x.ulg"
    notulog.write_bytes(b"ULog")
    with pytest.raises(tl.LogError, match="x.ulg"):
        tl.read_flight_log(notulog)
    with pytest.raises(tl.LogError, match="cannot read"):
        tl.read_flight_log(tmp_path / "missing.ulg")


def test_a_dataflash_log_equals_the_cli_whatever_its_name(cli, ulog_dir, tmp_path):
    src = ulog_dir.parent / "dataflash" / "test.BIN"
    j = cli("flightlog", src, "--json")
    named = tmp_path / "flight.log"
    named.write_bytes(src.read_bytes())
    for path in [src, named]:
        log = tl.read_flight_log(path)
        assert len(log.t) == j["samples"] and log.dt == pytest.approx(j["dt"], rel=1e-15)
        assert log.damage is None and log.skipped == []
    # Garbage in the middle is skipped as pymavlink skips it, and listed.
    data = bytearray(src.read_bytes())
    data[40000:40000] = b"\x00garbage\xa3"
    dirty = tmp_path / "dirty.bin"
    dirty.write_bytes(bytes(data))
    log = tl.read_flight_log(dirty)
    assert len(log.skipped) >= 1 and abs(len(log.t) - j["samples"]) <= 1
    assert log.flight == 1 and len(log.flights) == 1 == len(j["flights"])
    with pytest.raises(tl.SettingsError, match="holds 1 flight"):
        tl.read_flight_log(src, flight=2)


def test_a_csv_log_and_its_edges(tmp_path):
    t = np.arange(0, 60, 0.02)
    z = 10 + 0.1 * np.sin(0.9 * t) + 0.05 * np.sin(2.3 * t)
    cols = {"t": t, "x": 0.2 * np.sin(0.7 * t), "y": 0.1 * np.cos(1.1 * t), "z": z,
            "phi": 0.01 * np.sin(3 * t), "theta": 0.01 * np.cos(2.5 * t), "psi": 0.0 * t + 0.3}
    p = tmp_path / "log.csv"
    np.savetxt(p, np.column_stack(list(cols.values())), delimiter=",", header=",".join(cols), comments="")
    log = tl.read_flight_log(p)
    np.testing.assert_allclose(log.z, z, rtol=1e-12)
    r = tl.flightlog(log, phases=[("hover", 10, 50)])
    assert r.phases[0].name == "hover" and r.phases[0].channels["psi"].lyapunov is None
    with pytest.raises(tl.SettingsError, match="at least 10"):
        tl.flightlog(log, phases=[("tiny", 10, 10.1)])
    bad = tmp_path / "bad.csv"
    text = p.read_text().splitlines()
    text[100] = ",".join(["nan"] + text[100].split(",")[1:])
    bad.write_text("\n".join(text))
    with pytest.raises(tl.LogError, match="line 101, column `t`: `nan` is not a finite number"):
        tl.read_flight_log(bad)
    # The same reader as the CLI's: the row left out on request, and counted.
    dropped = tl.read_flight_log(bad, drop_non_finite=True, dt=0.02)
    assert dropped.non_finite_dropped == 1
    with pytest.raises(tl.LogError, match="no column `zz`"):
        tl.read_flight_log(p, columns=["x", "y", "zz", "phi", "theta", "psi"])


SWEEP = """[base]
system = "logistic"
compute = "lyap"
set = { "lyap.time" = 2000, "lyap.transient" = 100 }

[[axis]]
key = "r"
linspace = { start = 3.5, stop = 4.0, n = 21 }
"""


def test_a_sweep_equals_the_cli_s_on_any_thread_count(cli, tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(SWEEP)
    cli("sweep", f, "--out", tmp_path / "o", "--quiet", "--json")
    j = json.loads((tmp_path / "o" / "results.json").read_text())
    one = tl.sweep(f, threads=1)
    two = tl.sweep(SWEEP, threads=2)
    np.testing.assert_array_equal(one.quantities, two.quantities)
    assert one.columns == j["columns"] and one.axes == ["r"]
    got = {r.index: r for r in one.rows}
    for row in j["rows"]:
        assert got[row["index"]]["values"][0] == row["r"]
        assert got[row["index"]]["quantities"][0] == row["lambda1"]
    # r = 4: λ = ln 2.
    assert one.quantities[-1, 0] == pytest.approx(np.log(2), abs=0.02)
    pd = pytest.importorskip("pandas")
    df = one.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df["r"])[0] == 3.5


def test_a_sweep_folder_is_the_cli_s_both_ways(cli, tmp_path):
    # Python writes the folder as `tetherlyap sweep --out` does; the CLI merges it, and
    # Python reads a folder the CLI wrote: the same rows, bit for bit.
    f = tmp_path / "s.toml"
    f.write_text(SWEEP)
    mine = tl.sweep(f, threads=2, out=tmp_path / "py")
    # Merged at the end, by the library's merge (the CLI's, byte for byte).
    ours = (tmp_path / "py" / "results.csv").read_bytes()
    cli("sweep", "merge", tmp_path / "py", "--json")
    assert (tmp_path / "py" / "results.csv").read_bytes() == ours
    merged = json.loads((tmp_path / "py" / "results.json").read_text())
    assert merged["complete"] and merged["finished"] == len(mine.rows) == 21
    by_index = {r["index"]: r for r in merged["rows"]}
    for r in mine.rows:
        assert by_index[r.index]["lambda1"] == r.quantities[0]
    # Resuming computes nothing again and returns the same rows.
    again = tl.sweep(f, out=tmp_path / "py")
    np.testing.assert_array_equal(again.quantities, mine.quantities)
    # Another sweep in the folder is refused unless restarting.
    other = tmp_path / "other.toml"
    other.write_text(SWEEP.replace("n = 21", "n = 5"))
    with pytest.raises(tl.SweepError, match="another sweep.*restart=True"):
        tl.sweep(other, out=tmp_path / "py")
    # The CLI's folder, read from Python.
    cli("sweep", f, "--out", tmp_path / "cli", "--quiet", "--json")
    theirs = tl.read_sweep_folder(tmp_path / "cli")
    np.testing.assert_array_equal(theirs.quantities, mine.quantities)
    assert theirs.axes == ["r"] and theirs.invalid_rows == []


def test_sweep_errors_name_the_key(tmp_path):
    with pytest.raises(tl.SweepError, match="no parameter `q`"):
        tl.sweep(SWEEP.replace('key = "r"', 'key = "q"'))
    with pytest.raises(tl.SweepError, match="toml"):
        tl.sweep("[base\n" + SWEEP)
    with pytest.raises(tl.SweepError, match="cannot read"):
        tl.sweep(str(tmp_path / "none.toml"))
    with pytest.raises(tl.SettingsError, match="threads"):
        tl.sweep(SWEEP, threads=0)


def test_ctrl_c_stops_a_sweep_between_batches():
    import _thread
    import threading

    # Each point about 0.5 s: a batch (two points per thread) ends within about a second.
    long = SWEEP.replace('"lyap.time" = 2000', '"lyap.time" = 1500000').replace("n = 21", "n = 400")
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            tl.sweep(long, threads=2)  # about 100 s of work without the interrupt
    finally:
        timer.cancel()


def test_item_4_a_sweep_records_the_step_it_ran_and_warns():
    text = (
        '[base]\nsystem = "lorenz"\ncompute = "lyap"\nset = { "lyap.time" = 100.0, "lyap.transient" = 10.0 }\n'
        '[[axis]]\nkey = "lyap.dt"\nvalues = [0.5, 0.03, 0.01]\n'
    )
    with pytest.warns(UserWarning, match="lyap.dt = 0.5 runs at 0.1"):
        m = tl.sweep(text, threads=1)
    dt = m.quantities[:, m.columns.index("dt")]
    np.testing.assert_array_equal(dt, [0.1, 0.025, 0.01])
    assert any("0.03 runs at 0.025" in w for w in m.warnings)
    assert "lambda1_stderr" in m.columns and "sum_stderr" in m.columns
