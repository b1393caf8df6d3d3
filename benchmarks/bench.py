"""Run one of locoman's benchmarks and print its table: the same as ``locoman bench``.

Usage: ``python benchmarks/bench.py hqp|plan|replan|control|perception [--trials N] [--json FILE]``.
"""

import sys

from locoman.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", *sys.argv[1:]]))
