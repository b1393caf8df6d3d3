"""Output files: checked before any work, written atomically, several as one set.

`check_output` refuses, before a command starts its work, a path that cannot be written: empty,
a directory, a format the writer does not know, a directory that cannot be created or written.
`OutputSet` hands each writer a temporary file in the final file's directory (same extension, so
writers that choose the format by extension still do) and renames them all into place once every
one is complete: an interrupted or failed command leaves no partial file and the previous files
at those paths untouched (all replaced, or none).
"""

from __future__ import annotations

import json
import os
import signal
import tempfile
import threading
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from locoman.errors import InvalidInput

JSON_FORMATS = (".json",)

VIDEO_FORMATS = (".mp4",)
"""What `locoman.viz.video.VideoRecorder` writes (OpenCV's ``mp4v``)."""


COMMON_PLOT_FORMATS = (".png", ".pdf", ".svg")
"""Listed first in messages."""


def plot_formats() -> tuple[str, ...]:
    """The extensions matplotlib's ``savefig`` writes, the common ones first (imports
    matplotlib)."""
    from matplotlib.backend_bases import FigureCanvasBase

    names = sorted(f".{name}" for name in FigureCanvasBase.get_supported_filetypes())
    return tuple(sorted(names, key=lambda name: name not in COMMON_PLOT_FORMATS))


def check_output(path: str | Path, *, option: str, formats: Sequence[str]) -> Path:
    """``path`` as a `Path` once it is known to be writable as a file of one of ``formats``
    (extensions with their dot, lower case); missing directories are created when it is
    written (`OutputSet`).

    Raises:
        InvalidInput: one line naming ``option`` (e.g. ``--json``), what is wrong and the fix.
    """
    text = str(path)
    allowed = ", ".join(formats)
    if not text.strip():
        raise InvalidInput(f"{option} needs a file name ({allowed}), got an empty string")
    out = Path(text)
    named = f"{option} {_short(text)}"
    if out.is_dir() or text.endswith(os.sep):
        raise InvalidInput(f"{named} is a directory; give a file name in it ({allowed})")
    if out.suffix.lower() not in formats:
        shown = f"'{out.suffix}'" if out.suffix else "no extension"
        raise InvalidInput(f"{named}: {shown} is not a supported format; use {allowed}")
    check_output_dir(out.parent, option=f"{named}:")
    return out


def _short(text: str, limit: int = 40) -> str:
    """A path shown in at most ``limit`` characters (its start elided)."""
    return text if len(text) <= limit else "..." + text[-(limit - 3) :]


def check_output_dir(directory: str | Path, *, option: str) -> Path:
    """``directory`` checked writable, or creatable if missing (its nearest existing ancestor
    is a writable directory); nothing is left behind (a probe file is made and removed).

    Raises:
        InvalidInput: one line starting with ``option`` naming the directory and the reason.
    """
    where = Path(directory)
    existing = where
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        raise InvalidInput(f"{option} {_short(str(existing))} is a file, not a directory")
    try:
        fd, probe = tempfile.mkstemp(dir=existing, prefix=".locoman-probe-")
        os.close(fd)
        os.unlink(probe)
    except OSError as e:
        reason = e.strerror or type(e).__name__
        raise InvalidInput(
            f"{option} cannot write in the directory {_short(str(existing))} ({reason.lower()})"
        ) from None
    return where


class OutputSet:
    """Files written as one set: `path` gives a writer the temporary file to write for a final
    path; `commit` renames every temporary file into place; leaving the ``with`` block without
    `commit` (an error, Ctrl-C) removes them, leaving the previous files untouched.

    Args:
        paths: the final paths of the set (None entries are skipped: an option not given).
    """

    def __init__(self, paths: Sequence[Path | None]):
        self.final = [p for p in paths if p is not None]
        self.written: list[Path] = []
        self._staged: dict[Path, Path] = {}

    def path(self, final: Path) -> Path:
        """The temporary file to write in place of ``final`` (created empty, same directory and
        extension; the directory is created if missing)."""
        if final not in self.final:
            raise KeyError(f"{final} is not a path of this set")
        if final not in self._staged:
            final.parent.mkdir(parents=True, exist_ok=True)
            fd, name = tempfile.mkstemp(
                dir=final.parent, prefix=f".{final.stem}.", suffix=final.suffix
            )
            os.close(fd)
            self._staged[final] = Path(name)
        return self._staged[final]

    def write_json(self, final: Path, payload: Mapping[str, Any]) -> None:
        """Write ``payload`` as indented JSON into the temporary file of ``final``."""
        self.path(final).write_text(json.dumps(payload, indent=2) + "\n")

    def commit(self) -> list[Path]:
        """Rename every written temporary file into place (Ctrl-C held off meanwhile, so the set
        is not left half replaced); returns the final paths written."""
        with _sigint_held():
            for final, staged in self._staged.items():
                staged.replace(final)
                self.written.append(final)
            self._staged.clear()
        return self.written

    def discard(self) -> None:
        """Remove the temporary files not yet committed."""
        for staged in self._staged.values():
            staged.unlink(missing_ok=True)
        self._staged.clear()

    def __enter__(self) -> OutputSet:
        return self

    def __exit__(self, *exc: object) -> None:
        self.discard()


def write_json(path: str | Path, payload: Mapping[str, Any]) -> Path:
    """Write ``payload`` as indented JSON to ``path`` atomically (a temporary file renamed)."""
    final = Path(path)
    with OutputSet([final]) as outputs:
        outputs.write_json(final, payload)
        outputs.commit()
    return final


@contextmanager
def _sigint_held() -> Iterator[None]:
    """Block SIGINT in the main thread for the block's duration (delivered after it)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)
