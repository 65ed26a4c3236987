"""Shared fixtures: reference series, the CLI binary (for its numbers on the same inputs)
and the repository's files."""

import json
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def lorenz_x(n: int, dt: float = 0.01, skip: int = 2000) -> np.ndarray:
    """x of the Lorenz system (σ = 10, ρ = 28, β = 8/3) by RK4 at step dt, after `skip` steps."""
    def f(s):
        x, y, z = s
        return np.array([10 * (y - x), x * (28 - z) - y, x * y - 8 / 3 * z])

    s = np.array([1.0, 1.0, 1.0])
    out = np.empty(n)
    for i in range(skip + n):
        k1 = f(s)
        k2 = f(s + dt / 2 * k1)
        k3 = f(s + dt / 2 * k2)
        k4 = f(s + dt * k3)
        s = s + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        if i >= skip:
            out[i - skip] = s[0]
    return out


def logistic(n: int, r: float = 4.0, x0: float = 0.3) -> np.ndarray:
    x = np.empty(n)
    v = x0
    for i in range(n):
        v = r * v * (1 - v)
        x[i] = v
    return x


def random_walk(n: int, seed: int = 7) -> np.ndarray:
    return np.cumsum(np.random.default_rng(seed).standard_normal(n))


@pytest.fixture(scope="session")
def lorenz3000() -> np.ndarray:
    return lorenz_x(3000)


def cli_binary():
    b = os.environ.get("TETHERLYAP_BIN")
    if b and os.path.exists(b):
        return b
    for c in (ROOT / "target" / "release" / "tetherlyap", ROOT / "target" / "debug" / "tetherlyap"):
        if c.exists():
            return str(c)
    return shutil.which("tetherlyap")


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI with --json and returns its parsed output (skipped without a binary:
    `cargo build --release` or TETHERLYAP_BIN)."""
    b = cli_binary()
    if b is None:
        if os.environ.get("CI"):
            pytest.fail("no tetherlyap binary for the CLI comparisons (TETHERLYAP_BIN)")
        pytest.skip("no tetherlyap binary (cargo build --release, or set TETHERLYAP_BIN)")

    def run(*args, ok=True):
        p = subprocess.run([b, *map(str, args)], capture_output=True, text=True)
        if ok:
            assert p.returncode == 0, p.stderr
            return json.loads(p.stdout)
        return p

    return run


@pytest.fixture(scope="session")
def ulog_dir() -> pathlib.Path:
    d = ROOT.parent / "shared" / "data" / "ulog"
    if not d.exists():
        if os.environ.get("CI"):
            pytest.fail(f"no flight logs at {d}")
        pytest.skip(f"no flight logs at {d}")
    return d


@pytest.fixture(scope="session")
def repo_root() -> pathlib.Path:
    """The repository's root (examples/ and the like)."""
    return ROOT
