"""A drop-in for nolds 0.6's Lyapunov estimators: ``import tetherlyap.nolds as nolds``.

``lyap_r`` and ``lyap_e`` take nolds 0.6.2's arguments with its defaults and give its
numbers (to 1e-9 where nolds is deterministic), computed in Rust: the automatic ``lag``
(autocorrelation below 1 − 1/e) and ``min_tsep`` (mean period of the power spectrum) are
nolds's own rules, and nolds's warnings are raised as the same ``RuntimeWarning``.

``fit="RANSAC"`` (nolds's default) is random in nolds: it fits the divergence curve with
scikit-learn's ``RANSACRegressor``. Here the curve is computed in Rust and the fit is done
exactly as nolds does it: by scikit-learn's RANSAC when scikit-learn is installed (so the
same ``numpy.random`` seed gives nolds's number), and otherwise by least squares with
nolds's warning, as nolds itself falls back. ``fit="poly"`` is least squares and
deterministic.

Differences: a series that is constant, contains NaN or infinities, or is empty raises
:class:`tetherlyap.errors.SeriesError` (a ``ValueError``) instead of returning NaN or
failing inside numpy; a divergence curve with a step at which every pair has distance 0
raises instead of being left out of the fit.

nolds's other measures (``sampen``, ``dfa``, ``hurst_rs``, ``corr_dim``, …) are nolds's own,
looked up in nolds when it is installed.
"""

import warnings
from typing import Any, Optional, Tuple, Union

import numpy as np

from . import _core
from ._input import as_series, count

__all__ = ["lyap_r", "lyap_e", "lyap_r_len", "lyap_e_len"]


def lyap_r_len(**kwargs: Any) -> int:
    """Minimum length of a series for ``lyap_r`` (nolds's ``lyap_r_len``; needs emb_dim,
    lag, trajectory_len and min_tsep)."""
    min_len = (kwargs["emb_dim"] - 1) * kwargs["lag"] + 1
    min_len += kwargs["trajectory_len"] - 1
    min_len += kwargs["min_tsep"] * 2 + 1
    return min_len


def lyap_e_len(**kwargs: Any) -> int:
    """Minimum length of a series for ``lyap_e`` (nolds's ``lyap_e_len``; needs emb_dim,
    matrix_dim, min_nb and min_tsep)."""
    m = (kwargs["emb_dim"] - 1) // (kwargs["matrix_dim"] - 1)
    return kwargs["emb_dim"] + m + kwargs["min_tsep"] * 2 + kwargs["min_nb"]


def _fit(ks: np.ndarray, ys: np.ndarray, fit: str, least_squares: Tuple[float, float]) -> np.ndarray:
    """nolds's ``poly_fit(ks, ys, 1, fit)``; the least-squares line is computed in Rust."""
    if fit == "RANSAC":
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ImportWarning)
                import sklearn.linear_model as sklin
                import sklearn.preprocessing as skpre
        except ImportError:
            warnings.warn(
                "fitting mode 'RANSAC' requires the package sklearn, using 'poly' instead",
                RuntimeWarning,
                stacklevel=3,
            )
            fit = "poly"
    if fit == "poly":
        return np.array(least_squares)
    if fit == "RANSAC":
        model = sklin.RANSACRegressor(sklin.LinearRegression(fit_intercept=False))
        polydat = skpre.PolynomialFeatures(1).fit_transform(np.asarray(ks).reshape(-1, 1))
        try:
            model.fit(polydat, ys)
            return model.estimator_.coef_[::-1]
        except ValueError:
            warnings.warn(
                "RANSAC did not reach consensus, using numpy's polyfit",
                RuntimeWarning,
                stacklevel=3,
            )
            return np.array(least_squares)
    raise ValueError(f"invalid fitting mode ({fit})")


def lyap_r(
    data: Any,
    emb_dim: int = 10,
    lag: Optional[int] = None,
    min_tsep: Optional[int] = None,
    tau: float = 1,
    min_neighbors: int = 20,
    trajectory_len: int = 20,
    fit: str = "RANSAC",
    debug_plot: bool = False,
    debug_data: bool = False,
    plot_file: Optional[str] = None,
    fit_offset: int = 0,
) -> Union[float, Tuple[float, Tuple[np.ndarray, np.ndarray, np.ndarray]]]:
    """Largest Lyapunov exponent by Rosenstein et al. (1993), as nolds 0.6's ``lyap_r``.

    Args:
      data: the time series (1-D, real).
      emb_dim: embedding dimension.
      lag: delay in samples (None: where the autocorrelation falls below 1 − 1/e).
      min_tsep: Theiler window, the least separation in samples of two neighbours
        (None: the mean period from the power spectrum, at most a quarter of the series).
      tau: sampling interval in seconds; the exponent is divided by it.
      min_neighbors: with ``lag=None``, the lag search stops where fewer vectors remain.
      trajectory_len: length in samples of the divergence curve.
      fit: ``"RANSAC"`` (nolds's default; see the module text) or ``"poly"`` (least squares).
      debug_plot: plot the curve and the fitted line (matplotlib).
      debug_data: also return ``(ks, div_traj, poly)``.
      plot_file: with ``debug_plot``, save the plot here instead of showing it.
      fit_offset: leave out the first ``fit_offset`` steps of the curve from the fit.

    Returns:
      The exponent (per second if ``tau`` is the sampling interval, else per sample), and
      with ``debug_data`` the tuple ``(le, (ks, div_traj, poly))`` as nolds.
    """
    x = as_series(data)
    r = _core.nolds_lyap_r(
        x,
        count("emb_dim", emb_dim, 1),
        count("lag", lag, 1, optional=True),
        count("min_tsep", min_tsep, 0, optional=True),
        count("min_neighbors", min_neighbors, 0),
        count("trajectory_len", trajectory_len, 2),
        count("fit_offset", fit_offset, 0),
    )
    for w in r["warnings"]:
        warnings.warn(w, RuntimeWarning, stacklevel=2)
    d = r["divergence"]
    div_traj = np.asarray(d["curve"], dtype=np.float64)
    ks = np.arange(len(div_traj))
    poly = _fit(ks[fit_offset:], div_traj[fit_offset:], fit, (d["per_sample"], d["intercept"]))
    if debug_plot:
        _plot_reg(ks[fit_offset:], div_traj[fit_offset:], poly, plot_file)
    le = poly[0] / tau
    if debug_data:
        return (le, (ks, div_traj, poly))
    return le


def lyap_e(
    data: Any,
    emb_dim: int = 10,
    matrix_dim: int = 4,
    min_nb: Optional[int] = None,
    min_tsep: int = 0,
    tau: float = 1,
    debug_plot: bool = False,
    debug_data: bool = False,
    plot_file: Optional[str] = None,
) -> np.ndarray:
    """The first ``matrix_dim`` Lyapunov exponents by Eckmann et al. (1986), as nolds 0.6's
    ``lyap_e``.

    Args:
      data: the time series (1-D, real).
      emb_dim: embedding dimension; ``emb_dim − 1`` must be a multiple of ``matrix_dim − 1``.
      matrix_dim: number of exponents (the dimension of the fitted local maps).
      min_nb: least number of neighbours per fit (None: ``min(2·matrix_dim, matrix_dim + 4)``).
      min_tsep: Theiler window in samples.
      tau: sampling interval in seconds; the exponents are divided by it.
      debug_plot, debug_data, plot_file: not supported (nolds's per-point exponents are not
        kept); passing True raises ``NotImplementedError``.

    Returns:
      The exponents, largest first, as a float64 array.
    """
    if debug_plot or debug_data:
        raise NotImplementedError(
            "tetherlyap.nolds.lyap_e does not keep the per-point exponents behind nolds's "
            "debug_plot/debug_data; use tetherlyap.lyap_series(x, dt, method='eckmann', nolds=True)"
        )
    count("emb_dim", emb_dim, 1)
    count("matrix_dim", matrix_dim, 2)
    count("min_nb", min_nb, 1, optional=True)
    count("min_tsep", min_tsep, 0)
    if (emb_dim - 1) % (matrix_dim - 1) != 0:
        raise ValueError("emb_dim - 1 must be divisible by matrix_dim - 1!")
    x = as_series(data)
    if min_nb is None:
        min_nb = min(2 * matrix_dim, matrix_dim + 4)
    need = lyap_e_len(emb_dim=emb_dim, matrix_dim=matrix_dim, min_nb=min_nb, min_tsep=min_tsep)
    if len(x) < need:
        warnings.warn(
            f"{len(x)} data points are not enough! For emb_dim = {emb_dim}, matrix_dim = "
            f"{matrix_dim}, min_tsep = {min_tsep} and min_nb = {min_nb} you need at least "
            f"{need} data points in your time series",
            RuntimeWarning,
            stacklevel=2,
        )
    r = _core.nolds_lyap_e(x, int(emb_dim), int(matrix_dim), int(min_nb), int(min_tsep))
    return np.asarray(r["per_sample"], dtype=np.float64) / tau


def _plot_reg(xvals: np.ndarray, yvals: np.ndarray, poly: np.ndarray, fname: Optional[str]) -> None:
    import matplotlib.pyplot as plt

    plt.plot(xvals, yvals, "bo", label="data")
    plt.plot(xvals, np.polyval(poly, xvals), "r-", label="regression line")
    plt.xlabel("k")
    plt.ylabel("log(d(k))")
    plt.legend(loc="best")
    if fname is None:
        plt.show()
    else:
        plt.savefig(fname)
    plt.close()


def __getattr__(name: str) -> Any:
    """nolds's other measures (``sampen``, ``hurst_rs``, ``dfa``, ``corr_dim``, …) come from
    nolds itself when it is installed, so that ``import tetherlyap.nolds as nolds`` keeps
    such code running."""
    if name.startswith("__"):
        raise AttributeError(name)
    try:
        import nolds as _nolds
    except ImportError:
        raise AttributeError(
            f"tetherlyap.nolds provides lyap_r, lyap_e, lyap_r_len and lyap_e_len; nolds's "
            f"{name!r} needs nolds itself (pip install nolds)"
        ) from None
    return getattr(_nolds, name)
