"""One BLAS thread by default: every matrix here is small (at most a few hundred rows).

Multi-threaded OpenBLAS on such matrices costs more in thread hand-offs than it gains; on a
2-core machine with other work running, a 100-variable hierarchy took 35 to 420 ms with the
default threads and a steady 16 ms with one (`locoman bench hqp`). So `limit_blas_threads` runs
when `locoman` is imported: ``OPENBLAS_NUM_THREADS`` (and its siblings) default to the limit for
BLAS libraries loaded later, and `threadpoolctl` limits those already loaded (numpy's, scipy's).
``LOCOMAN_BLAS_THREADS`` sets the limit; 0 leaves the threads alone.
"""

from __future__ import annotations

import os

ENV = "LOCOMAN_BLAS_THREADS"
_VARIABLES = ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "OMP_NUM_THREADS")


def limit_blas_threads() -> int:
    """Apply the limit of ``LOCOMAN_BLAS_THREADS`` (default 1); returns it (0: no limit)."""
    value = os.environ.get(ENV, "1")
    try:
        limit = int(value)
    except ValueError:
        limit = -1
    if limit < 0:
        from locoman.errors import InvalidInput

        raise InvalidInput(f"{ENV} must be a whole number >= 0 (0: no limit), got {value!r}")
    if limit == 0:
        return 0
    for name in _VARIABLES:
        os.environ.setdefault(name, str(limit))
    import numpy  # noqa: F401  (load the BLAS libraries the limit applies to)
    import scipy.linalg  # noqa: F401
    from threadpoolctl import threadpool_limits

    threadpool_limits(limit, user_api="blas")
    return limit
