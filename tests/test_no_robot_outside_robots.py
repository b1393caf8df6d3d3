"""Nothing outside ``locoman.robots`` names a robot or a dimension of one: the sources are read
as Python tokens (code only: comments and docstrings may say where a number was measured), and
a robot's name, or a dimension of a built-in profile written out, fails the test."""

import io
import re
import tokenize
from pathlib import Path

import pytest

import locoman
from locoman.robots import BUILTIN, load_description

SOURCES = Path(locoman.__file__).parent
NAMES = re.compile(r"\b(jvrc|jvrc-?1|jvrc1|talos|g1|unitree|hrp-?2)\b", re.IGNORECASE)
IDENTIFIERS = re.compile(r"(jvrc|talos|unitree|hrp2)", re.IGNORECASE)  # g1 is also a variable
ALLOWED_NUMBERS = {
    # perception/synthetic.py draws grey scene colours (RGB fractions, not lengths)
    ("perception/synthetic.py", "0.78"),
    ("perception/synthetic.py", "0.66"),
}


def _dimensions() -> set[str]:
    """Distinctive numbers of the built-in profiles as they would be typed [m]: the walking
    heights, and sole sizes and frame offsets of three decimals or more, from 0.02 m (0.252,
    not 0.03 nor 0.008)."""
    numbers = set()
    for name in BUILTIN:
        d = load_description(name)
        numbers.add(repr(d.walking.com_height))
        values = [d.sole.length, d.sole.width]
        values += [v for f in d.frames.values() for v in f.translation]
        for v in values:
            text = repr(round(abs(v), 6))
            if len(text.split(".")[-1]) >= 3 and abs(v) >= 0.02:
                numbers.add(text)
    return numbers


def _code_tokens(path: Path):
    """(kind, text, line) of every token but comments and docstrings."""
    previous = tokenize.NEWLINE
    for tok in tokenize.generate_tokens(io.StringIO(path.read_text()).readline):
        docstring = tok.type == tokenize.STRING and previous in (
            tokenize.NEWLINE,
            tokenize.INDENT,
            tokenize.DEDENT,
            tokenize.NL,
        )
        if tok.type not in (tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE) and not docstring:
            yield tok.type, tok.string, tok.start[0]
        if tok.type not in (tokenize.COMMENT, tokenize.NL):
            previous = tok.type


def _outside_robots() -> list[Path]:
    return [
        p for p in sorted(SOURCES.rglob("*.py")) if "robots" not in p.relative_to(SOURCES).parts
    ]


@pytest.mark.parametrize("path", _outside_robots(), ids=lambda p: str(p.relative_to(SOURCES)))
def test_no_robot_name_or_dimension_in_code_outside_robots(path):
    dims = _dimensions()
    where = str(path.relative_to(SOURCES))
    found = []
    for kind, text, line in _code_tokens(path):
        if (kind == tokenize.STRING and NAMES.search(text)) or (
            kind == tokenize.NAME and IDENTIFIERS.search(text)
        ):
            found.append(f"{where}:{line}: robot name in {text!r}")
        if kind == tokenize.NUMBER and text in dims and (where, text) not in ALLOWED_NUMBERS:
            found.append(f"{where}:{line}: robot dimension {text}")
    assert found == []


def test_the_scan_catches_a_name_and_a_dimension(tmp_path):
    """The scan is not blind: a planted default robot and sole length are found, a docstring
    mentioning them is not."""
    planted = tmp_path / "planted.py"
    length = repr(load_description("jvrc1").sole.length)
    planted.write_text(f'"""Measured on JVRC-1: {length} m."""\nROBOT = "jvrc1"\nL = {length}\n')
    tokens = list(_code_tokens(planted))
    assert any(NAMES.search(t) for k, t, _ in tokens if k == tokenize.STRING)
    assert any(t in _dimensions() for k, t, _ in tokens if k == tokenize.NUMBER)
    assert not any("Measured" in t for _, t, _ in tokens)
