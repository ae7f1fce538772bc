"""Finite-element solutions kept on disk: a shape solved once is not solved again.

A torsion solve takes seconds and depends on nothing but its input (a polygon) and the solver
(its code and `sectionproperties`). `solution` answers from a folder of small JSON files when
it holds the answer — written by any process, the workers of a window or an earlier run — and
solves and keeps it otherwise. A file's name hashes the input with the solver's identity, so a
changed solver solves again; a file that cannot be read is solved again, and a folder that
cannot be written only costs the solve.

The folder is ``ENDMILL_STUDIO_FE_CACHE`` if it is set (empty: keep nothing), else the user's
cache folder (``platformdirs.user_cache_dir``) ``/torsion``.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable
from pathlib import Path

from ..model.files import atomic_write_text

FOLDER_ENV = "ENDMILL_STUDIO_FE_CACHE"


def folder() -> Path | None:
    """The folder solutions are kept in, or ``None`` (``ENDMILL_STUDIO_FE_CACHE`` empty)."""
    given = os.environ.get(FOLDER_ENV)
    if given is not None:
        return Path(given) if given else None
    import platformdirs

    return Path(platformdirs.user_cache_dir("endmill-studio")) / "torsion"


def solution(key: bytes, solver: str, solve: Callable[[], list[float]]) -> list[float]:
    """``solve()`` of input ``key`` by ``solver`` (its identity), kept or solved and kept.

    ``solve`` returns a list of floats (NaN allowed); the kept list is the same, bit for bit.
    """
    place = folder()
    if place is None:
        return solve()
    name = hashlib.sha256(solver.encode() + key).hexdigest()  # solver: a fixed-length hash
    path = place / f"{name}.json"
    try:
        values = json.loads(path.read_text(encoding="utf-8"))
        if isinstance(values, list) and all(isinstance(v, float) for v in values):
            return values
    except (OSError, ValueError):
        pass
    values = [float(v) for v in solve()]
    try:
        atomic_write_text(path, json.dumps(values))
    except OSError:
        pass
    return values


def identity(*parts: str | Path) -> str:
    """A solver's identity: the hash of ``parts``, each a file (its bytes) or a string."""
    digest = hashlib.sha256()
    for part in parts:
        digest.update(part.read_bytes() if isinstance(part, Path) else part.encode())
        digest.update(b"\0")
    return digest.hexdigest()
