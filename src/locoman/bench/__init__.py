"""The timing harnesses of ``locoman bench`` (above the library: nothing below imports them).

Each benchmark is a module with ``run_benchmark(**options) -> dict`` (JSON-ready) and
``format_table(result) -> str``, registered in `locoman.cli.bench`; the problems that tests
also need stay in the library (`locoman.hqp.problems`).
"""
