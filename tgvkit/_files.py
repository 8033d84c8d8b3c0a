"""Folder checks shared by the sweeps and the command line (each words its own error)."""

from __future__ import annotations

import tempfile
from pathlib import Path


def unwritable(path: Path) -> OSError | None:
    """Make ``path`` (with its parents) and put a scratch file in it: None when that works, else the OSError
    that refused it (``os.access`` misses read-only file systems and ACLs)."""
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as exc:
        return exc
    return None
