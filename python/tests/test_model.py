"""The tethered model from Python against the CLI on the same scenario: simulate, analyze,
trim; scenarios from presets, files and text, overrides checked at once; failures with
time, state and what was finished."""

import csv
import io

import numpy as np
import pytest

import tetherlyap as tl


def short(duration=20.0):
    return tl.Scenario.paper().set("sim.duration", duration)


def test_simulate_equals_the_cli_s_trajectory(cli, tmp_path):
    out = tmp_path / "traj.csv"
    cli("simulate", "--set", "sim.duration=20", "--set", "wind.steady=[2,1,0]", "--out", out, "--json")
    sim = tl.simulate(short().set("wind.steady", [2, 1, 0]))
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    assert len(rows) == len(sim["t"])
    for name in rows[0]:
        col = np.array([float(r[name]) for r in rows])
        np.testing.assert_allclose(sim[name], col, rtol=1e-12, atol=1e-12, err_msg=name)
    assert sim.summary.never_lifted_off is False
    assert [e["event"] for e in sim.events] == ["lift-off"]


def test_simulation_columns_are_float64_arrays_and_a_frame():
    sim = tl.simulate(short(16.0))
    z = sim["z"]
    assert isinstance(z, np.ndarray) and z.dtype == np.float64 and z.flags.c_contiguous
    assert sim["on_ground"].dtype == np.bool_
    # Up from the ground: it rests until lift-off, then climbs.
    assert z[0] == 0.0 and z[-1] > 0.0
    pd = pytest.importorskip("pandas")
    df = tl.simulate(short(16.0), as_frame=True)
    assert isinstance(df, pd.DataFrame) and df.index.name == "t" and "tension" in df


def test_analyze_equals_the_cli(cli):
    j = cli("analyze", "--set", "sim.duration=20", "--json")
    a = tl.analyze(short())
    np.testing.assert_allclose(a.spectrum, j["spectrum"], rtol=1e-12, atol=1e-14)
    for k, v in j["channels"].items():
        assert a.channels[k] == pytest.approx(v, rel=1e-12, abs=1e-14)
    assert a.airborne.end_reason == j["airborne"]["end_reason"]
    # Sum of exponents = mean trace of the Jacobian along the flight.
    assert a.sum == pytest.approx(a.mean_trace, abs=1e-6)
    assert isinstance(a.trajectory, tl.Simulation)


def test_fewer_exponents_are_the_full_analysis_leading_channels(cli):
    j = cli("analyze", "--set", "sim.duration=20", "--exponents", "3", "--json")
    a = tl.analyze(short(), exponents=3)
    full = tl.analyze(short())
    np.testing.assert_allclose(a.spectrum, j["spectrum"], rtol=1e-12, atol=1e-14)
    assert sorted(a.channels) == ["x", "y", "z"] and j["tangents"] == "directional"
    np.testing.assert_allclose(a.channels_all, full.channels_all[:3], rtol=1e-9, atol=1e-12)
    # Directional tangents never form the Jacobian: no trace, no residual.
    assert a.mean_trace is None and a.residual is None
    assert "3 of 12 exponents, directional tangents" in a.note
    jac = tl.analyze(short(), exponents=3, tangents="jacobian")
    assert jac.mean_trace is not None and jac.residual is None
    with pytest.raises(tl.SettingsError, match="exponents"):
        tl.analyze(short(), exponents=0)
    with pytest.raises(tl.SettingsError, match="auto, jacobian or directional"):
        tl.analyze(short(), tangents="sparse")
    with pytest.raises(tl.SettingsError, match="between 1 and 12, got 13"):
        tl.analyze(short(), exponents=13)


def test_trim_equals_the_cli(cli):
    j = cli("trim", "--altitude", "20", "--json")
    p = tl.trim("paper", altitude=20)
    for k in ("rpm", "thrust", "tension", "cable_length", "tether_pull"):
        assert p[k] == pytest.approx(j[k], rel=1e-14), k
    back = tl.trim("paper", rpm=p.rpm)
    assert back.altitude == pytest.approx(20.0, rel=1e-6)
    with pytest.raises(tl.SettingsError, match="exactly one"):
        tl.trim("paper")
    with pytest.raises(tl.TrimError, match="outside the rotor limits"):
        tl.trim("paper", rpm=1e6)


def test_scenarios_from_files_and_text_round_trip(tmp_path):
    s = short().set("wind.steady", np.array([1.0, 0.0, 0.0])).set("tether.model", "paper-catenary")
    text = s.to_toml()
    p = tmp_path / "s.toml"
    p.write_text(text)
    a, b = tl.simulate(s), tl.simulate(tl.Scenario.from_toml(p))
    c = tl.simulate(tl.Scenario.from_toml(text))
    np.testing.assert_array_equal(a["x"], b["x"])
    np.testing.assert_array_equal(a["x"], c["x"])
    assert tl.Scenario.from_toml(p).source == str(p)
    assert ("wind.steady", [1.0, 0.0, 0.0]) in s.overrides


def test_bad_overrides_name_the_key_and_leave_the_scenario_unchanged():
    s = tl.Scenario.paper()
    with pytest.raises(tl.ScenarioError) as e:
        s.set("wind.stedy", [1, 0, 0])
    assert "wind.stedy" in str(e.value) and e.value.key
    with pytest.raises(tl.ScenarioError, match="sim.duration"):
        s.set("sim.duration", -5)
    with pytest.raises(tl.ScenarioError, match="sim.duration"):
        s.set("sim.duration", {"a": 1})
    with pytest.raises(tl.ScenarioError, match="type object"):
        s.set("sim.duration", object())
    assert s.overrides == []
    with pytest.raises(tl.ScenarioError, match="unknown preset"):
        tl.Scenario.preset("papr")
    with pytest.raises(tl.ScenarioError, match=r"toml|line"):
        tl.Scenario.from_toml("[sim\nduration = 1\n")
    with pytest.raises(tl.ScenarioError, match="cannot read"):
        tl.Scenario.from_toml("no/such/file.toml")


def test_a_failing_flight_keeps_what_finished():
    # A pitch flip: the rear pair far faster than the front (the CLI's test of the same).
    s = tl.Scenario.paper().set(
        "rotors.schedule", [[0, 0, 0, 0, 0], [5, 11000, 11000, 11000, 11000], [8, 11500, 11500, 10500, 10500]]
    ).set("sim.duration", 30).set("phase", [])
    with pytest.raises(tl.NumericalError, match="Euler angles singular") as e:
        tl.simulate(s)
    assert e.value.t > 5 and len(e.value.state) >= 12
    part = e.value.partial
    assert isinstance(part, tl.Simulation) and 0 < len(part["t"]) and part["t"][-1] <= e.value.t
    with pytest.raises(tl.NumericalError) as e:
        tl.analyze(s)
    assert e.value.partial is not None and len(e.value.partial.spectrum) == 12


def test_a_flight_that_never_lifts_off():
    s = short(5.0).set("rotors.schedule", [[0, 1000, 1000, 1000, 1000]])
    sim = tl.simulate(s)
    assert sim.summary.never_lifted_off and np.all(sim["z"] == 0)
    with pytest.raises(tl.AnalysisError, match="never leaves the ground"):
        tl.analyze(s)


def test_ctrl_c_stops_a_long_simulation():
    import _thread
    import threading

    s = tl.Scenario.paper().set("sim.duration", 20000.0).set("phase", [])
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            tl.simulate(s)  # about a minute without the interrupt
    finally:
        timer.cancel()


def test_item_1_fewer_than_six_exponents_give_that_many_channels_and_no_panic():
    for k in (1, 2, 3, 5):
        a = tl.analyze(short(), exponents=k)
        assert len(a.spectrum) == k and len(a.channels) == k
        assert sorted(a.channels) == sorted(["x", "y", "z", "phi", "theta"][:k])
        assert a.frame == "random (seed 1)"
        for d in a.delta_gamma:
            assert len(d.channels_percent) == k and len(d.spectrum_percent) == k


def test_item_1_a_panic_arrives_as_an_internal_error_that_except_exception_catches():
    from tetherlyap import _core

    with pytest.raises(tl.InternalError, match="deliberate panic"):
        _core.panic_through_the_guard()
    try:
        _core.panic_through_the_guard()
    except Exception as e:  # noqa: BLE001 - the point: Exception catches it
        assert isinstance(e, tl.errors.Error)


def test_item_2_a_partial_spectrum_gives_the_largest_exponents_and_says_which_frame(cli):
    # A system whose largest exponent sits in its last coordinate.
    text = 'name = "decoupled"\nkind = "flow"\nvars = ["a", "b"]\nx0 = [1.0, 1.0]\n[rhs]\na = "-a"\nb = "0.5 * b"\n'

    one = tl.lyapunov_spectrum(text, time=40.0, transient=10.0, tau=0.5, exponents=1)
    assert one.frame == "random (seed 1)"
    assert one.exponents[0] == pytest.approx(0.5, abs=1e-6)
    first = tl.lyapunov_spectrum(text, time=40.0, transient=10.0, tau=0.5, exponents=1, frame="identity")
    assert first.frame == "identity" and first.exponents[0] == pytest.approx(-1.0, abs=1e-6)
    j = cli("lyap", "lorenz", "--exponents", "1", "--time", "1000", "--json")
    py = tl.lyapunov_spectrum("lorenz", time=1000.0, exponents=1)
    assert j["frame"] == py.frame == "random (seed 1)"
    assert py.exponents[0] == pytest.approx(j["exponents"][0], rel=1e-12)
    with pytest.raises(tl.SettingsError, match="frame"):
        tl.lyapunov_spectrum("lorenz", exponents=1, frame="diagonal")


def test_item_7_scenarios_are_values():
    base = tl.Scenario.paper().set("sim.duration", 20.0)
    calm = base.set("wind.steady", [0, 0, 0])
    windy = base.set("wind.steady", [6, 6, 0])
    assert calm is not windy and calm != windy
    # The base is unchanged: it has only its own override.
    assert [k for k, _ in base.overrides] == ["sim.duration"]
    assert dict(windy.overrides)["wind.steady"] == [6, 6, 0]
    # Two spectra: the variants differ, and each equals a scenario built afresh.
    a_calm, a_windy = tl.analyze(calm, exponents=1), tl.analyze(windy, exponents=1)
    assert a_calm.spectrum[0] != a_windy.spectrum[0]
    fresh = tl.Scenario.paper().set("wind.steady", [6, 6, 0]).set("sim.duration", 20.0)
    assert fresh == windy and hash(fresh) == hash(windy)
    assert tl.analyze(fresh, exponents=1).spectrum == a_windy.spectrum


def test_item_7_copy_deepcopy_and_pickle_give_the_same_scenario():
    import copy
    import pickle

    s = tl.Scenario.preset("paper-flight").set("wind.steady[0]", 3.5)
    s = s.set({"tether.model": "constant-tension", "tether.tension": 17.0})
    for other in (s.copy(), copy.copy(s), copy.deepcopy(s), pickle.loads(pickle.dumps(s))):
        assert other == s and other.overrides == s.overrides and other.source == s.source
        assert other.to_toml() == s.to_toml()
    text = tl.Scenario.from_toml(s.to_toml()).set("sim.duration", 30.0)
    back = pickle.loads(pickle.dumps(text))
    assert back == text and back.overrides == [("sim.duration", 30.0)]


def test_item_7_a_key_set_again_keeps_one_entry_and_sets_cost_the_same():
    import time

    s = tl.Scenario.paper()
    first = time.perf_counter()
    for i in range(500):
        s = s.set("wind.steady[0]", float(i % 7))
    early = time.perf_counter() - first
    for i in range(500):
        s = s.set("wind.steady[0]", float(i % 5)).set("sim.duration", 30.0 + i % 3)
    assert [k for k, _ in s.overrides] == ["wind.steady[0]", "sim.duration"]
    later = time.perf_counter()
    for i in range(500):
        s = s.set("wind.steady[0]", float(i % 7))
    late = time.perf_counter() - later
    # Reported, not asserted: 500 sets cost the same after 1,500 more.
    print(f"500 sets: {early * 1e3:.0f} ms first, {late * 1e3:.0f} ms after 1,500 more")
    assert s.to_toml() == tl.Scenario.paper().set("sim.duration", 31.0).set("wind.steady[0]", 2.0).to_toml()


def test_item_8_bad_inputs_raise_the_library_s_errors_with_keywords():
    with pytest.raises(tl.SettingsError, match=r"params\['rho'\] = '45': expected a real number"):
        tl.lyapunov_spectrum("lorenz", {"rho": "45"}, time=10.0)
    with pytest.raises(tl.SettingsError, match=r"params\['rho'\] = 'abc'"):
        tl.lyapunov_spectrum("lorenz", {"rho": "abc"}, time=10.0)
    with pytest.raises(tl.LogError, match="No such file"):
        tl.read_flight_log(b"/nonexistent/flight.ulg")
    with pytest.raises(tl.ScenarioError, match="neither a scenario file .* nor valid scenario TOML"):
        tl.Scenario.from_toml("this is [not toml")
    with pytest.raises(tl.SettingsError, match="batches must be at least 2"):
        tl.lyapunov_spectrum("lorenz", time=10.0, batches=0)
    masked = np.ma.masked_array(np.random.default_rng(1).random(2000), mask=np.arange(2000) % 7 == 0)
    with pytest.raises(tl.SeriesError, match="masked"):
        tl.lyap_series(masked)
    # A masked array with nothing masked is its data.
    whole = np.ma.masked_array(np.sin(0.1 * np.arange(3000)) + 0.01 * np.arange(3000) % 1, mask=False)
    assert tl.lyap_series(whole, emb_dim=3).lyapunov == tl.lyap_series(np.ma.getdata(whole), emb_dim=3).lyapunov
    with pytest.raises(tl.SeriesError, match="masked"):
        tl.nolds.lyap_r(masked, emb_dim=4, lag=1, min_tsep=10, fit="poly")
    for name in ("np", "os", "Any", "Dict", "Union"):
        assert not hasattr(tl, name), name
    assert set(tl.__all__) <= set(dir(tl))


def test_item_8_messages_name_keywords_not_flags(tmp_path):
    f = tmp_path / "gap.csv"
    rows = ["t,x,y,z,phi,theta,psi"] + [f"{i * 0.01 + (2.0 if i > 100 else 0)},0,0,{i},0,0,0" for i in range(200)]
    f.write_text("\n".join(rows) + "\n")
    with pytest.raises(tl.LogError) as e:
        tl.read_flight_log(f, dt=0.01)
    assert "max_gap" in str(e.value) and "--max-gap" not in str(e.value)
    with pytest.raises(tl.LogError, match=r"\(dt\)"):
        tl.read_flight_log(f)
    with pytest.raises(tl.SettingsError) as e:
        tl.lyapunov_spectrum("lorenz", time=1e12)
    assert "set_limits(max_steps" in str(e.value) and "--max-steps" not in str(e.value)
    before = tl.limits()
    try:
        tl.set_limits(max_steps=1e13)
        assert tl.limits()["max_steps"] == 1e13
        with pytest.raises(tl.SettingsError, match="max_steps"):
            tl.set_limits(max_steps=-1)
    finally:
        tl.set_limits(max_steps=before["max_steps"])


def test_item_9_an_unstable_cable_step_is_refused_in_python_too():
    cable = {"tether.model": "lumped-mass", "tether.nodes": 40, "tether.length": 120.0, "tether.stiffness": 1e5}
    with pytest.raises(tl.ScenarioError) as e:
        tl.Scenario.paper().set(cable)
    msg = str(e.value)
    assert e.value.key == "sim.dt" and "RK4 at sim.dt = 0.002 s is unstable" in msg
    assert 'sim.integrator = "sdirk2"' in msg and "--integrator" not in msg
    ok = tl.Scenario.paper().set({**cable, "sim.integrator": "sdirk2", "sim.duration": 1.0})
    assert tl.simulate(ok).summary.simulated_s == pytest.approx(1.0)
