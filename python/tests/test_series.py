"""tetherlyap.lyap_series against the CLI's lyap-series on the same data, published values,
results as plain objects, bad settings, and the GIL released during the work."""

import threading

import numpy as np
import pytest

import tetherlyap as tl
from conftest import logistic, lorenz_x


@pytest.fixture(scope="module")
def lorenz_csv(tmp_path_factory, lorenz3000):
    p = tmp_path_factory.mktemp("series") / "lorenz.csv"
    t = np.arange(len(lorenz3000)) * 0.01
    np.savetxt(p, np.column_stack([t, lorenz3000]), delimiter=",", header="t,x", comments="", fmt="%.17g")
    return p


@pytest.mark.parametrize(
    "method,flags,kw",
    [
        ("rosenstein", [], {}),
        ("kantz", [], {}),
        ("rosenstein", ["--emb-dim", "4", "--lag", "8", "--theiler", "100", "--fit-range", "5:40"],
         {"emb_dim": 4, "lag": 8, "theiler": 100, "fit_range": (5, 40)}),
        ("eckmann", [], {}),
        ("eckmann", ["--emb-dim", "7", "--matrix-dim", "4", "--nolds"], {"emb_dim": 7, "matrix_dim": 4, "nolds": True}),
        ("rosenstein", ["--dim-method", "cao", "--lag-method", "ami"], {"dim_method": "cao", "lag_method": "ami"}),
    ],
)
def test_the_cli_s_numbers(cli, lorenz_csv, lorenz3000, method, flags, kw):
    j = cli("lyap-series", lorenz_csv, "--column", "x", "--method", method, *flags, "--json")
    r = tl.lyap_series(lorenz3000, dt=0.01, method=method, **kw)
    assert r.method == method
    np.testing.assert_allclose(r.exponents, j.get("exponents", [j["lyapunov"]]), rtol=1e-12)
    assert r.lyapunov == pytest.approx(j["lyapunov"], rel=1e-12)
    for k in ("emb_dim", "theiler", "samples"):
        assert r[k] == j[k], k
    if method != "eckmann":
        assert r.lag == j["lag"] and r.fit_range == tuple(j["fit_range"])
        np.testing.assert_allclose(r.curve, j["curve"], rtol=1e-12)
    else:
        assert r.step == j["step"] and r.matrix_dim == j["matrix_dim"]


def test_published_values():
    # Logistic map at r = 4: λ = ln 2 per iteration.
    r = tl.lyap_series(logistic(5000), dt=1.0)
    assert r.lyapunov == pytest.approx(np.log(2), rel=0.05)
    # Lorenz: λ1 = 0.906 (Sprott), from x alone within 10 %.
    r = tl.lyap_series(lorenz_x(20000), dt=0.01)
    assert r.lyapunov == pytest.approx(0.906, rel=0.1)


def test_results_are_plain_objects(lorenz3000):
    r = tl.lyap_series(lorenz3000, dt=0.01)
    assert isinstance(r.curve, np.ndarray) and r.curve.dtype == np.float64 and r.curve.flags.c_contiguous
    assert isinstance(r.lyapunov, float) and isinstance(r.emb_dim, int)
    d = r.to_dict()
    assert d["lyapunov"] == r.lyapunov and "curve" in d and "lyapunov" in repr(r)
    with pytest.raises(AttributeError, match="no field 'nope'"):
        r.nope


def test_bad_settings_name_the_setting(lorenz3000):
    with pytest.raises(tl.SettingsError, match="method"):
        tl.lyap_series(lorenz3000, method="wolf")
    with pytest.raises(tl.SettingsError, match="dim_method"):
        tl.lyap_series(lorenz3000, dim_method="pca")
    with pytest.raises(tl.SeriesError, match="dt = 0"):
        tl.lyap_series(lorenz3000, dt=0.0)
    with pytest.raises(tl.SeriesError, match="theiler"):
        tl.lyap_series(lorenz3000, theiler=2000)
    with pytest.raises(tl.SettingsError, match="trajectory_len"):
        tl.lyap_series(lorenz3000, trajectory_len=1)
    with pytest.raises(tl.SeriesError, match="radius"):
        tl.lyap_series(lorenz3000, method="kantz", eps=-1.0)
    with pytest.raises(tl.SeriesError, match="emb_dim"):
        tl.lyap_series(lorenz3000, method="eckmann", nolds=True)
    with pytest.raises(tl.SeriesError, match="constant"):
        tl.lyap_series(np.zeros(1000))
    with pytest.raises(tl.SeriesError, match="empty"):
        tl.lyap_series([])
    with pytest.raises(tl.SettingsError, match="emb_dim = 'four'"):
        tl.lyap_series(lorenz3000, emb_dim="four")
    with pytest.raises(tl.SettingsError, match=r"fit_range\[1\] = 1"):
        tl.lyap_series(lorenz3000, fit_range=(0, 1))


def test_a_periodic_series_is_flagged():
    x = np.sin(2 * np.pi * np.arange(5000) / 50.0)
    assert tl.lyap_series(x, dt=0.01).periodic


def test_the_gil_is_released_during_the_work():
    # Another Python thread runs while the estimate computes: with the GIL held it could
    # not count at all.
    x = lorenz_x(20000)
    count = [0]
    done = threading.Event()

    def spin():
        while not done.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    try:
        before = count[0]
        for _ in range(3):
            tl.lyap_series(x, dt=0.01, emb_dim=5, lag=10, theiler=100, trajectory_len=300)
        during = count[0] - before
    finally:
        done.set()
        t.join()
    assert during > 1000, during


@pytest.mark.parametrize("call", ["lyap_r", "lyap_series"])
def test_item_6_ctrl_c_stops_an_estimate_on_a_million_noise_samples(call):
    import _thread
    import time

    import tetherlyap.nolds as tn

    noise = np.random.default_rng(3).random(1_000_000)
    run = {
        # The bounded search: about 4 s of work without the interrupt.
        "lyap_r": lambda: tn.lyap_r(noise, emb_dim=10, lag=1, min_tsep=10, trajectory_len=20, fit="poly"),
        # False neighbours up to m = 9, then Rosenstein: about 20 s.
        "lyap_series": lambda: tl.lyap_series(noise, dt=0.01),
    }[call]
    timer = threading.Timer(0.5, _thread.interrupt_main)
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            run()
    finally:
        timer.cancel()
    # Reported, not asserted (no wall-clock asserts): how long the stop took.
    print(f"{call}: stopped {time.perf_counter() - start - 0.5:.3f} s after Ctrl-C")
