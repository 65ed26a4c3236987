"""tetherlyap: tethered-quadrotor simulation and Lyapunov-exponent stability analysis.

The same Rust crates as the ``tetherlyap`` command line, from Python: numpy arrays in,
results as plain objects (attribute access and ``to_dict()``, series as float64 arrays)
out. Computations release the GIL; Ctrl-C stops a long run with ``KeyboardInterrupt``;
errors are :mod:`tetherlyap.errors` exceptions with the CLI's messages.

- Time series: :func:`lyap_series` (Rosenstein, Kantz, Eckmann with automatic settings),
  and :mod:`tetherlyap.nolds`, a drop-in for nolds 0.6's ``lyap_r`` and ``lyap_e`` (also
  here as :func:`lyap_r` and :func:`lyap_e`).
- Systems: :func:`lyapunov_spectrum` and :func:`max_exponent` for the built-ins
  (``lorenz``, ``rossler``, ``henon``, ``logistic``) and TOML system files or text.
- The tethered model: :class:`Scenario`, :func:`simulate`, :func:`analyze`, :func:`trim`.
- Flight logs: :func:`read_flight_log`, :func:`flightlog`.
- Stability maps: :func:`sweep`; stability envelopes (the boundary found adaptively):
  :func:`envelope`.
"""

from ._api import *  # noqa: F401,F403 - the public names, listed in _api.__all__
from ._api import __all__, __version__  # noqa: F401
from . import errors, nolds  # noqa: F401
