"""The README's snippets run as written: its Python blocks execute, its shell commands parse."""

import re
import shlex
from pathlib import Path

import numpy as np
import pytest

from locoman.cli import build_parser

README = (Path(__file__).resolve().parent.parent / "README.md").read_text()
PYTHON = re.findall(r"```python\n(.*?)```", README, flags=re.S)
SHELL = re.findall(r"```sh\n(.*?)```", README, flags=re.S)


def _commands(block: str) -> list[list[str]]:
    """The ``locoman ...`` command lines of a shell block (continuations joined)."""
    joined = block.replace("\\\n", " ")
    lines = [line.split("#")[0].strip() for line in joined.splitlines()]
    return [shlex.split(line)[1:] for line in lines if line.startswith("locoman ")]


def test_the_readme_has_snippets():
    assert len(PYTHON) >= 2 and any(_commands(block) for block in SHELL)


@pytest.mark.parametrize("index", range(len(PYTHON)))
def test_python_snippet_runs(index, capsys):
    scope: dict = {}
    exec(compile(PYTHON[index], f"README.md python block {index}", "exec"), scope)
    if "sol" in scope:  # the HQP one: the goal projected onto the budget's half plane
        np.testing.assert_allclose(scope["sol"].x, [1.0, 0.0], atol=1e-6)
    if "plan" in scope:
        assert scope["plan"].status == "reached", capsys.readouterr().out


@pytest.mark.parametrize("argv", [c for block in SHELL for c in _commands(block)], ids=str)
def test_shell_command_parses(argv):
    args = build_parser().parse_args(argv)
    assert args.command == argv[0]
