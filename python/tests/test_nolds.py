"""tetherlyap.nolds against nolds 0.6.2 itself, on Lorenz x, a random walk and the logistic
map: the same numbers (to 1e-9; they agree to rounding), the same warnings, the same
debug data; and bad input refused clearly."""

import sys
import warnings

import numpy as np
import pytest

import tetherlyap
import tetherlyap.nolds as tn
from conftest import logistic, lorenz_x, random_walk

nolds = pytest.importorskip("nolds")


def close(a, b, tol=1e-9):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape
    assert np.all(np.abs(a - b) <= tol * np.maximum(1.0, np.abs(b))), (a, b)


SERIES = {
    "lorenz": lambda: lorenz_x(3000),
    "random_walk": lambda: random_walk(2000),
    "logistic": lambda: logistic(2000),
}


def both(f, g, *args, **kw):
    """Calls nolds and ours, recording each one's warnings."""
    out = []
    for h in (f, g):
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            out.append((h(*args, **kw), sorted(str(x.message) for x in w if x.category is RuntimeWarning)))
    return out


@pytest.mark.parametrize("name", SERIES)
@pytest.mark.parametrize(
    "kw",
    [
        {},
        {"emb_dim": 5, "lag": 3, "min_tsep": 50},
        {"trajectory_len": 30, "fit_offset": 4, "tau": 0.01},
        {"emb_dim": 3, "min_neighbors": 5},
    ],
)
def test_lyap_r_equals_nolds_with_its_defaults(name, kw):
    x = SERIES[name]()
    (a, wa), (b, wb) = both(nolds.lyap_r, tn.lyap_r, x, fit="poly", **kw)
    close(b, a)
    assert wa == wb


@pytest.mark.parametrize("name", SERIES)
def test_lyap_r_debug_data_is_nolds_s(name):
    x = SERIES[name]()
    a = nolds.lyap_r(x, fit="poly", debug_data=True, fit_offset=2)
    b = tn.lyap_r(x, fit="poly", debug_data=True, fit_offset=2)
    close(b[0], a[0])
    for u, v in zip(b[1], a[1]):
        close(u, v)


def test_ransac_is_nolds_s_for_the_same_seed():
    pytest.importorskip("sklearn")
    x = lorenz_x(3000)
    np.random.seed(3)
    a = nolds.lyap_r(x)
    np.random.seed(3)
    b = tn.lyap_r(x)
    close(b, a)


def test_ransac_without_sklearn_falls_back_as_nolds_does(monkeypatch):
    x = logistic(1500)
    monkeypatch.setitem(sys.modules, "sklearn", None)
    monkeypatch.setitem(sys.modules, "sklearn.linear_model", None)
    monkeypatch.setitem(sys.modules, "sklearn.preprocessing", None)
    (a, wa), (b, wb) = both(nolds.lyap_r, tn.lyap_r, x)
    close(b, a)
    assert any("requires the package sklearn" in w for w in wb) and wa == wb
    with pytest.raises(ValueError, match="invalid fitting mode"):
        tn.lyap_r(x, fit="bogus")


@pytest.mark.parametrize("name", SERIES)
@pytest.mark.parametrize(
    "kw",
    [{}, {"emb_dim": 7, "matrix_dim": 4}, {"emb_dim": 5, "matrix_dim": 3, "min_tsep": 10, "tau": 0.5}, {"emb_dim": 4, "matrix_dim": 2, "min_nb": 6}],
)
def test_lyap_e_equals_nolds(name, kw):
    x = SERIES[name]()[:1500]
    (a, wa), (b, wb) = both(nolds.lyap_e, tn.lyap_e, x, **kw)
    if name == "logistic" and kw.get("matrix_dim", 4) > 2:
        # A one-dimensional map in 3 or 4 delay coordinates: every local fit is nearly
        # singular, and the spurious exponents (of the near-null directions) depend on how
        # the least squares are solved (numpy's SVD, our Gram–Schmidt) from the 6th digit on.
        close(b[0], a[0])
        close(b, a, tol=1e-3)
    else:
        close(b, a)
    assert wa == wb
    assert isinstance(b, np.ndarray) and b.dtype == np.float64


def test_lyap_e_settings_errors_as_nolds():
    x = logistic(500)
    with pytest.raises(ValueError, match="divisible"):
        tn.lyap_e(x, emb_dim=6, matrix_dim=4)
    with pytest.raises(NotImplementedError, match="debug_data"):
        tn.lyap_e(x, debug_data=True)


def test_debug_plot_writes_the_file(tmp_path):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    f = tmp_path / "fit.png"
    tn.lyap_r(logistic(1000), fit="poly", debug_plot=True, plot_file=str(f))
    assert f.stat().st_size > 1000


def test_lyap_r_len_is_nolds_s():
    kw = dict(emb_dim=10, lag=3, trajectory_len=20, min_tsep=7)
    assert tn.lyap_r_len(**kw) == nolds.lyap_r_len(**kw)
    kw = dict(emb_dim=10, matrix_dim=4, min_nb=8, min_tsep=3)
    assert tn.lyap_e_len(**kw) == nolds.lyap_e_len(**kw)


@pytest.mark.parametrize("f", [tn.lyap_r, tn.lyap_e])
def test_bad_input_is_refused_clearly(f):
    with pytest.raises(TypeError, match="dtype"):
        f(np.array(["a", "b"] * 100))
    with pytest.raises(TypeError, match="complex"):
        f(np.ones(300) * 1j)
    with pytest.raises(tetherlyap.SeriesError, match=r"1-D.*shape \(300, 2\)"):
        f(np.ones((300, 2)))
    x = logistic(1000)
    x[17] = np.nan
    with pytest.raises(tetherlyap.SeriesError, match="sample 17 is NaN"):
        f(x)
    with pytest.raises(ValueError, match="empty"):
        f(np.array([]))
    with pytest.raises(tetherlyap.SeriesError, match="constant"):
        f(np.full(500, 2.5))
    with pytest.raises(ValueError):
        f(logistic(12))
    # A list works as nolds's does, and is not changed.
    lst = list(logistic(800))
    f(lst)
    assert lst[0] == logistic(1)[0]


def test_too_short_for_a_curve_raises_value_error_as_nolds():
    x = logistic(60)
    with pytest.raises(ValueError):
        nolds.lyap_r(x, emb_dim=10, lag=1, min_tsep=20, fit="poly")
    with pytest.raises(ValueError):
        tn.lyap_r(x, emb_dim=10, lag=1, min_tsep=20, fit="poly")


def test_nolds_s_other_measures_come_from_nolds():
    assert tn.sampen is nolds.sampen and tn.dfa is nolds.dfa
    with pytest.raises(AttributeError):
        tn.not_a_measure_anywhere


def test_bad_settings_are_named():
    x = logistic(800)
    with pytest.raises(tetherlyap.SettingsError, match="emb_dim = -1"):
        tn.lyap_r(x, emb_dim=-1)
    with pytest.raises(tetherlyap.SettingsError, match="lag = 2.5"):
        tn.lyap_r(x, lag=2.5)
    with pytest.raises(tetherlyap.SettingsError, match="trajectory_len = 0"):
        tn.lyap_r(x, trajectory_len=0)
    with pytest.raises(ValueError, match="matrix_dim = 1"):
        tn.lyap_e(x, emb_dim=1, matrix_dim=1)
