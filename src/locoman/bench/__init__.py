"""The timing harnesses of ``locoman bench`` (above the library: nothing below imports them).

Each benchmark is a module with ``run_benchmark(**options) -> dict`` (JSON-ready) and
``format_table(result) -> str``; the problems that tests also need stay in the library
(`locoman.hqp.problems`).
"""

BENCHMARKS = {
    "control": "locoman.bench.control",
    "hqp": "locoman.bench.hqp",
    "perception": "locoman.bench.perception",
    "plan": "locoman.bench.plan",
    "replan": "locoman.bench.replan",
    "scenarios": "locoman.bench.scenarios",
}
"""Benchmark name -> module with ``run_benchmark(**options) -> dict`` and ``format_table``."""
