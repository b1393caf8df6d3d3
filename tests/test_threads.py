"""The BLAS thread limit applied when locoman is imported."""

import pytest
from threadpoolctl import threadpool_info

import locoman  # noqa: F401  (applies the limit)
from locoman.errors import InvalidInput
from locoman.threads import ENV, limit_blas_threads


def test_importing_locoman_leaves_one_blas_thread():
    blas = [lib for lib in threadpool_info() if lib["user_api"] == "blas"]
    assert blas, "numpy's BLAS is loaded"
    assert all(lib["num_threads"] == 1 for lib in blas)


def test_zero_leaves_the_threads_alone(monkeypatch):
    monkeypatch.setenv(ENV, "0")
    assert limit_blas_threads() == 0


@pytest.mark.parametrize("value", ["-1", "two", "1.5"])
def test_a_bad_limit_names_the_variable(monkeypatch, value):
    monkeypatch.setenv(ENV, value)
    with pytest.raises(InvalidInput, match=f"{ENV} must be a whole number >= 0"):
        limit_blas_threads()
