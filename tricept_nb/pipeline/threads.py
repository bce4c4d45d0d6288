"""One BLAS thread for a block of code, without finding the loaded libraries again at every call.

``threadpoolctl.threadpool_limits`` finds the BLAS libraries anew each time it is entered: 2.5 ms
here, which a fit of a small network (chapter 4 grows about 700, the unit tests hundreds) paid
two or three times. :func:`one_blas_thread` limits the libraries of a
``threadpoolctl.ThreadpoolController`` kept for as long as no module has been imported since it
was made (an extension module imported later may load another BLAS): 20 µs.
"""

from __future__ import annotations

import sys

from threadpoolctl import ThreadpoolController

__all__ = ["one_blas_thread"]

# [number of modules imported when it was made, the controller]
_CONTROLLER: list = []


def one_blas_thread():
    """``threadpool_limits(limits=1, user_api="blas")``: a context manager that runs its block
    with every loaded BLAS library on one thread and restores their thread counts after it."""
    loaded = len(sys.modules)
    if not _CONTROLLER or _CONTROLLER[0] != loaded:
        _CONTROLLER[:] = [loaded, ThreadpoolController()]
    return _CONTROLLER[1].limit(limits=1, user_api="blas")
