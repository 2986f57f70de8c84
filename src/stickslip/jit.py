"""Numba, as the package's compiled kernels start it.

Numba sets up its CPU target on the first call of any compiled function, and
that set-up imports ``numba.np.arraymath``, which imports ``scipy.linalg``
only to learn whether a BLAS is there for its ``np.correlate`` and
``np.convolve``. No kernel of this package uses them, and importing
``scipy.linalg`` was 0.2 s of every point job's start: numba's first call
took 0.45 s with it and 0.25 s without (timed in one process, at an hour
when ``python -m stickslip benchmark --job`` read 0.2 s more to the first
interval before this module than after).

So this module imports ``numba.np.arraymath`` with ``scipy.linalg`` hidden for
the length of that import: numba then takes those two functions' own loop
instead of a BLAS, and ``scipy.linalg`` stays importable for everything else
(numba's ``np.dot`` and ``np.linalg`` look for it again when compiled).
The modules with compiled kernels import ``numba`` from here.
"""

import sys

import numba

__all__ = ["numba"]


def _import_arraymath_without_scipy_linalg() -> None:
    if "numba.np.arraymath" in sys.modules or "scipy.linalg" in sys.modules:
        return  # nothing to save: numba has looked already, or scipy.linalg is loaded
    # A None entry makes `import scipy.linalg...` raise ImportError, which
    # numba's BLAS check takes for "no BLAS".
    sys.modules["scipy.linalg"] = None
    try:
        import numba.np.arraymath  # noqa: F401
    finally:
        del sys.modules["scipy.linalg"]


_import_arraymath_without_scipy_linalg()
