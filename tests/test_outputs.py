"""Output files: checked before any work, written as a set (all replaced or none)."""

import json

import pytest

from locoman.errors import InvalidInput
from locoman.outputs import OutputSet, check_output, write_json


def test_a_set_replaces_every_file_at_commit_and_none_before(tmp_path):
    a, b = tmp_path / "a.json", tmp_path / "sub" / "b.png"
    a.write_text("old a")
    with OutputSet([a, b, None]) as outputs:
        outputs.write_json(a, {"new": 1})
        outputs.path(b).write_bytes(b"new b")
        assert a.read_text() == "old a" and not b.exists()  # nothing replaced yet
        assert outputs.commit() == [a, b]
    assert json.loads(a.read_text()) == {"new": 1} and b.read_bytes() == b"new b"
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["a.json", "b.png", "sub"]


def test_a_set_left_by_an_error_replaces_nothing_and_leaves_no_temporary_file(tmp_path):
    a, b = tmp_path / "a.json", tmp_path / "b.mp4"
    a.write_text("old a")
    b.write_text("old b")
    with pytest.raises(KeyboardInterrupt), OutputSet([a, b]) as outputs:
        outputs.write_json(a, {"new": 1})
        outputs.path(b).write_text("half a video")
        raise KeyboardInterrupt
    assert (a.read_text(), b.read_text()) == ("old a", "old b")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.json", "b.mp4"]


def test_write_json_is_one_atomic_file(tmp_path):
    path = write_json(tmp_path / "x.json", {"k": [1, 2]})
    assert json.loads(path.read_text()) == {"k": [1, 2]}
    assert [p.name for p in tmp_path.iterdir()] == ["x.json"]


@pytest.mark.parametrize(
    ("path", "message"),
    [
        ("", "--json needs a file name (.json), got an empty string"),
        ("{tmp}", "is a directory; give a file name in it (.json)"),
        ("{tmp}/x.txt", "'.txt' is not a supported format; use .json"),
        ("{tmp}/x", "no extension is not a supported format; use .json"),
        ("/proc/x.json", "cannot write in the directory /proc"),
    ],
)
def test_check_output_refuses_with_one_line(path, message, tmp_path):
    with pytest.raises(InvalidInput) as caught:
        check_output(path.replace("{tmp}", str(tmp_path)), option="--json", formats=(".json",))
    assert message in str(caught.value) and "\n" not in str(caught.value)


def test_check_output_creates_nothing(tmp_path):
    out = check_output(tmp_path / "new" / "deeper" / "x.json", option="--json", formats=(".json",))
    assert out.name == "x.json" and list(tmp_path.iterdir()) == []
