"""One BLAS thread by default, set where locoman's own loops start, never at import.

Every matrix here is small (at most a few hundred rows). Multi-threaded OpenBLAS on such
matrices costs more in thread hand-offs than it gains; on a 2-core machine with other work
running, a 100-variable hierarchy took 35 to 420 ms with the default threads and a steady 16 ms
with one (`locoman bench hqp`). So the objects that own locoman's loops (`FootstepPlanner`,
`WholeBodyController`, the benchmarks) call `limit_blas_threads_once` when they are built:
`threadpoolctl` limits the BLAS libraries then loaded (numpy's, scipy's), once per process.
Importing `locoman` changes neither the threads nor ``os.environ``. ``LOCOMAN_BLAS_THREADS``
sets the limit; 0 leaves the threads alone.
"""

from __future__ import annotations

import functools
import os

from locoman.errors import InvalidInput

ENV = "LOCOMAN_BLAS_THREADS"


def limit_blas_threads() -> int:
    """Apply the limit of ``LOCOMAN_BLAS_THREADS`` (default 1); returns it (0: no limit)."""
    value = os.environ.get(ENV, "1")
    try:
        limit = int(value)
    except ValueError:
        limit = -1
    if limit < 0:
        raise InvalidInput(f"{ENV} must be a whole number >= 0 (0: no limit), got {value!r}")
    if limit == 0:
        return 0
    import numpy  # noqa: F401  (load the BLAS libraries the limit applies to)
    import scipy.linalg  # noqa: F401
    from threadpoolctl import threadpool_limits

    threadpool_limits(limit, user_api="blas")
    return limit


@functools.cache
def limit_blas_threads_once() -> int:
    """`limit_blas_threads` on the first call in this process; its result after."""
    return limit_blas_threads()
