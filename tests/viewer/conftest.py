"""Fixtures of the viewer's tests: one headless Chromium per module (Debian's ``chromium``
driven by Playwright, no browser download)."""

from __future__ import annotations

import importlib
import os
import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"


def _missing(message: str) -> None:
    """Skip for want of the browser, but fail under CI (``CI`` true, 1 or yes), where the
    browser tests must run."""
    if os.environ.get("CI", "").strip().lower() in ("true", "1", "yes"):
        pytest.fail(f"{message} (CI is set: the browser tests must run)", pytrace=False)
    pytest.skip(message)


@pytest.fixture(scope="module")
def browser() -> Iterator[object]:
    """Headless Chromium (software WebGL), closed after the module."""
    try:
        playwright = importlib.import_module("playwright.sync_api")
    except ImportError:
        _missing("no playwright (the dev extra installs it)")
    if not Path(CHROMIUM).exists():
        _missing("no chromium (make system-deps installs it)")
    with playwright.sync_playwright() as p:
        b = p.chromium.launch(
            executable_path=CHROMIUM,
            args=["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox"],
        )
        yield b
        b.close()
