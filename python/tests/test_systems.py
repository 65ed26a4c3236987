"""Spectra of systems: published values and invariants, the CLI's numbers, TOML systems
as files and text, the two-trajectory check, errors with time and state, and Ctrl-C."""

import _thread
import threading

import numpy as np
import pytest

import tetherlyap as tl
from conftest import ROOT


def test_lorenz_published_spectrum_and_the_trace_invariant():
    s = tl.lyapunov_spectrum("lorenz", time=2000)
    # Sprott: 0.9056, 0, −14.5723; the sum is the trace −(σ + 1 + β) = −13.6667.
    assert s.exponents[0] == pytest.approx(0.9056, abs=0.05)
    assert abs(s.exponents[1]) < 0.02
    assert s.sum == pytest.approx(-(10 + 1 + 8 / 3), abs=1e-3)
    # The invariant to RK4's step error at dt = 0.01.
    assert s.sum == pytest.approx(s.mean_trace, abs=5e-4)
    assert s.history.values.shape[1] == 3 and len(s.history.t) == s.history.values.shape[0]


def test_henon_published_spectrum():
    s = tl.lyapunov_spectrum("henon", time=100000)
    # λ1 = 0.41922 (Sprott), λ1 + λ2 = ln 0.3 exactly (the Jacobian's determinant is −b).
    assert s.exponents[0] == pytest.approx(0.41922, abs=0.005)
    assert s.exponents.sum() == pytest.approx(np.log(0.3), abs=1e-9)


def test_the_cli_s_numbers(cli):
    j = cli("lyap", "lorenz", "--time", "300", "--set", "rho=35", "--json")
    s = tl.lyapunov_spectrum("lorenz", {"rho": 35}, time=300)
    np.testing.assert_array_equal(s.exponents, j["exponents"])
    np.testing.assert_array_equal(s.stderr, j["stderr"])


@pytest.mark.parametrize("integrator", ["rk4", "sdirk2", "dopri5"])
def test_one_run_plan_for_every_integrator(cli, integrator):
    # The same request gives the CLI's numbers bit for bit: the step, the largest step of
    # dopri5 and the QR interval are planned once, in the library.
    args = dict(time=40, transient=2, tau=0.35, dt=0.013)
    j = cli("lyap", "rossler", "--time", "40", "--transient", "2", "--tau", "0.35", "--dt",
            "0.013", "--integrator", integrator, "--json")
    s = tl.lyapunov_spectrum("rossler", integrator=integrator, **args)
    np.testing.assert_array_equal(s.exponents, j["exponents"])
    np.testing.assert_array_equal(s.stderr, j["stderr"])


def test_a_system_file_as_path_and_as_text_equals_the_built_in():
    path = ROOT / "examples" / "lorenz.toml"
    a = tl.lyapunov_spectrum(path, time=200)
    b = tl.lyapunov_spectrum(path.read_text(), time=200)
    c = tl.lyapunov_spectrum("lorenz", time=200)
    np.testing.assert_allclose(a.exponents, c.exponents, rtol=1e-9)
    np.testing.assert_array_equal(a.exponents, b.exponents)


def test_two_trajectories_agree_with_the_spectrum():
    s = tl.lyapunov_spectrum("rossler", time=20000)
    m = tl.max_exponent("rossler", time=20000)
    assert m.value == pytest.approx(s.exponents[0], abs=0.01)
    assert m.value == pytest.approx(0.0714, abs=0.01)  # Sprott


def test_errors_name_what_is_wrong():
    with pytest.raises(tl.SystemFileError, match="neither a built-in system"):
        tl.lyapunov_spectrum("lorentz")
    with pytest.raises(tl.SystemFileError, match="no parameter `r`"):
        tl.lyapunov_spectrum("lorenz", {"r": 1})
    with pytest.raises(tl.SystemFileError, match=r"<string>:\d+:\d+"):
        tl.lyapunov_spectrum('kind = "flow"\nvars = ["x"]\nx0 = [1.0]\n[rhs]\nx = "x +* 2"\n')
    with pytest.raises(tl.SettingsError, match="initial state has 2 values"):
        tl.lyapunov_spectrum("lorenz", x0=[1, 2])
    with pytest.raises(tl.SettingsError, match="integrator"):
        tl.lyapunov_spectrum("lorenz", integrator="euler")
    with pytest.raises(tl.SettingsError, match="map"):
        tl.lyapunov_spectrum("henon", integrator="dopri5")


def test_a_blow_up_is_an_error_with_time_state_and_the_finished_part():
    blowup = 'kind = "flow"\nvars = ["x"]\nx0 = [1.0]\n[rhs]\nx = "x^2"\n'
    with pytest.raises(tl.NumericalError) as e:
        tl.lyapunov_spectrum(blowup, transient=0, time=5, tau=0.1)
    # x(t) = 1/(1 − t): past the escape radius within a step of t = 1.
    assert 0.8 < e.value.t <= 1.05 and len(e.value.state) >= 1
    assert e.value.partial is not None and e.value.partial["time"] > 0.5
    assert isinstance(e.value, ArithmeticError) and "t = " in str(e.value)


def test_ctrl_c_interrupts_a_long_run():
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            # About a minute of work: only the interrupt ends it early.
            tl.lyapunov_spectrum("lorenz", time=3e6)
    finally:
        timer.cancel()
