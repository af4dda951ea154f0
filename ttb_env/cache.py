"""A disk cache for expensive, deterministic build stages (contact tables, modal bases).

Entries are ``.npz`` files (read with ``allow_pickle=False``: nothing in them is
executed) under :func:`cache_dir`, one folder per kind, named by a SHA-256 of
everything that determines them: the input arrays and settings, and the source text of
the modules that compute them (an edit of the algorithm is a new key). Deleting the
folder is always safe; a damaged entry is rebuilt.

The folder is ``$TTB_CACHE_DIR`` when set (``off`` disables the cache), else
``$XDG_CACHE_HOME/ttb`` or ``~/.cache/ttb``.
"""
from __future__ import annotations

import hashlib
import os
import tempfile
import zipfile
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np


def cache_dir() -> Path | None:
    """The cache folder, or None when ``TTB_CACHE_DIR=off``."""
    env = os.environ.get("TTB_CACHE_DIR")
    if env is not None:
        return None if env.strip().lower() in ("off", "0", "") else Path(env)
    base = os.environ.get("XDG_CACHE_HOME")
    if not base:
        try:
            base = Path.home() / ".cache"
        except RuntimeError:                       # no home directory: no cache
            return None
    return Path(base) / "ttb"


def digest(parts: Iterable, sources: Iterable[str] = ()) -> str:
    """SHA-256 of arrays (shape, dtype and bytes), scalars and strings, and of the
    source files of the modules named in ``sources``."""
    h = hashlib.sha256()
    for p in parts:
        if isinstance(p, np.ndarray) or hasattr(p, "__array__") and not isinstance(p, (str, bytes)):
            a = np.ascontiguousarray(np.asarray(p))
            h.update(f"{a.dtype.str}{a.shape}".encode())
            h.update(a.tobytes())
        else:
            h.update(repr(p).encode())
        h.update(b"|")
    for mod in sources:
        import importlib

        h.update(Path(importlib.import_module(mod).__file__).read_bytes())
    return h.hexdigest()[:32]


def cached(kind: str, key: str, build: Callable[[], dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """The arrays stored under ``kind/key``, built (and stored) when absent."""
    root = cache_dir()
    if root is None:
        return build()
    path = root / kind / f"{key}.npz"
    if path.exists():
        try:
            with np.load(path, allow_pickle=False) as f:
                return {k: f[k] for k in f.files}
        except (OSError, ValueError, EOFError, zipfile.BadZipFile):
            pass                                   # damaged: rebuild below
    out = build()
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **out)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)              # as any file the user writes
        os.replace(tmp, path)                      # atomic: readers never see half a file
        tmp = None
    except OSError:
        pass                                       # a read-only home: run without the cache
    finally:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)
    return out
