"""A cache of compiled MuJoCo models (MJB files) keyed by a hash of everything they come from."""

from __future__ import annotations

import hashlib
import os
import tempfile
import warnings
from collections.abc import Callable, Iterable
from pathlib import Path

import mujoco


def default_cache_dir() -> Path:
    """``$XDG_CACHE_HOME/locoman/mujoco``, by default ``~/.cache/locoman/mujoco``."""
    root = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(root) / "locoman" / "mujoco"


def cache_key(parts: Iterable[bytes | str]) -> str:
    """SHA-256 (hex) of the parts, each length-prefixed so that no two lists collide."""
    digest = hashlib.sha256()
    for part in parts:
        data = part.encode() if isinstance(part, str) else part
        digest.update(len(data).to_bytes(8, "little"))
        digest.update(data)
    return digest.hexdigest()


class ModelCache:
    """Compiled models stored as ``<directory>/<key>.mjb``.

    Args:
        directory: where to keep them (created on first store).
    """

    def __init__(self, directory: Path):
        self.directory = Path(directory)

    def path(self, key: str) -> Path:
        """File of the model with this key."""
        return self.directory / f"{key}.mjb"

    def load_or_build(
        self, key: str, build: Callable[[], mujoco.MjModel]
    ) -> tuple[mujoco.MjModel, bool]:
        """The cached model for ``key``, or ``build()`` stored under it; also whether it was
        built now. An unreadable cache file is rebuilt."""
        path = self.path(key)
        if path.is_file():
            try:
                return mujoco.MjModel.from_binary_path(str(path)), False
            except ValueError:
                pass  # truncated or from another MuJoCo: rebuild below
        model = build()
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=self.directory, suffix=".mjb.tmp")
            os.close(fd)
            mujoco.mj_saveModel(model, tmp, None)
            os.replace(tmp, path)  # atomic: concurrent builders never see a partial file
        except OSError as e:
            warnings.warn(f"model cache not written to {path}: {e}", stacklevel=2)
        return model, True
