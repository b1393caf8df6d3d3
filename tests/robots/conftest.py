"""Drafts of every built-in robot's URDF, made once per session (mesh loading is the cost)."""

import pytest

from locoman.robots import BUILTIN, load_description
from locoman.robots.draft import Draft, draft_profile


@pytest.fixture(scope="session")
def drafts() -> dict[str, Draft]:
    return {
        name: draft_profile(load_description(name).resolve_urdf(), name=name) for name in BUILTIN
    }
