"""tetherlyap.clv: shapes, the flow direction on Lorenz, and agreement with lyapynov 1.0.1
(PyPI) on the Hénon map, where Ginelli's method is exact along the same iterates."""
import numpy as np
import pytest

import tetherlyap as tl


def test_lorenz_vectors_have_the_documented_shapes_and_carry_the_flow():
    c = tl.clv("lorenz", time=20, transient=40, tau=0.01, dt=0.001)
    n_rows = 2001
    assert c.t.shape == (n_rows,)
    assert c.states.shape == (n_rows, 3)
    assert c.vectors.shape == (n_rows, 3, 3)
    assert np.allclose(np.linalg.norm(c.vectors, axis=1), 1.0, atol=1e-14)
    x, y, z = c.states.T
    f = np.stack([10 * (y - x), x * (28 - z) - y, x * y - 8 / 3 * z], axis=1)
    f /= np.linalg.norm(f, axis=1)[:, None]
    cos = np.abs(np.einsum("ij,ij->i", f, c.vectors[:, :, 1]))
    assert np.all(1 - cos < 1e-11)
    assert c.convergence["worst"] < 1e-8
    assert c.angles["split"] == 2


def test_bad_settings_raise_library_errors():
    with pytest.raises(tl.Error):
        tl.clv("lorenz", time=10, forward=500)
    with pytest.raises(tl.Error):
        tl.clv("henon", time=100, exponents=3)


def test_henon_clvs_agree_with_lyapynov_along_the_same_iterates():
    lyapynov = pytest.importorskip("lyapynov")
    a, b = 1.4, 0.3

    def f(x, t):
        # Our built-in's operations in the same order, so the iterates are the same doubles.
        return np.array([-(x[0] * x[0]) * a + x[1] + 1.0, x[0] * b])

    def jac(x, t):
        return np.array([[-2.0 * a * x[0], 1.0], [b, 0.0]])

    transient, window = 100, 1000
    ours = tl.clv("henon", time=window, transient=transient)
    # Ours: the frame starts at half the transient, the backward span is as long.
    system = lyapynov.DiscreteDS(np.array([0.1, 0.1]), 0, f, jac)
    np.random.seed(3)
    theirs = lyapynov.CLV(system, 2, transient // 2, transient // 2, window, transient // 2, traj=False)
    assert len(theirs) == window + 1
    # Away from both edges, where each start is forgotten, the directions agree to rounding
    # (scaled by the vectors' angle, which amplifies it near tangencies).
    worst = 0.0
    for row in range(100, window - 100):
        v = ours.vectors[row]
        w = theirs[row]
        apart = np.arccos(min(1.0, abs(v[:, 0] @ v[:, 1])))
        for i in range(2):
            u, q = v[:, i], w[:, i] / np.linalg.norm(w[:, i])
            sign = 1.0 if u @ q >= 0 else -1.0
            angle = 2 * np.arcsin(min(1.0, np.linalg.norm(u - sign * q) / 2))
            worst = max(worst, angle * min(apart, 1.0))
    assert worst < 1e-9, worst


def test_scenario_analyze_with_clv_gives_shares_that_partition_each_vector():
    a = tl.Scenario.paper().analyze(clv=True)
    c = a["clv"]
    assert list(c["groups"]) == ["x", "y", "z", "phi", "theta", "psi"]
    for w in [c["flight"]] + [p for p in c["phases"] if p is not None]:
        shares = np.asarray(w["shares"])
        assert shares.shape == (12, 6)
        assert np.allclose(shares.sum(axis=1), 1.0, atol=1e-12)
        assert np.allclose(np.asarray(w["scaled"]).sum(axis=1), 1.0, atol=1e-12)
        assert w["leading_channel"] in c["groups"]
    assert "clv" not in tl.analyze("paper")
    with pytest.raises(tl.Error):
        tl.Scenario.paper().analyze(clv=True, clv_span=1e3)
