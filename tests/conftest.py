"""Test-session settings: one OpenMP thread per worker.

ProxQP (the reference of the HQP tests) is built with OpenMP; with two xdist workers on two
cores, spinning OpenMP threads starve each other (one reference solve took 630 s instead of
0.1 s). libgomp reads the variable when it is loaded, so it is set before any test imports it.
"""

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
