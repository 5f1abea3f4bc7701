"""The version of the code a sweep's row was computed by: the package's version and a
digest of its installed files (`drake_carry`'s sources and resources, the diagrams'
and the models' YAML), so that a row computed before an edit is not taken for one of
today's code."""

from __future__ import annotations

import functools
import hashlib
from importlib import resources
from importlib.resources.abc import Traversable

from drake_carry import __version__

CODE_PACKAGES = ("drake_carry", "drake_carry.diagrams", "drake_carry.models")
DIGEST_LENGTH = 12  # hex digits kept


def _files(folder: Traversable, prefix: str) -> list[tuple[str, Traversable]]:
    """Every file under `folder` (compiled caches aside), by its path from the package."""
    found = []
    for entry in folder.iterdir():
        name = f"{prefix}/{entry.name}"
        if entry.is_dir():
            if entry.name != "__pycache__":
                found += _files(entry, name)
        elif not entry.name.endswith(".pyc"):
            found.append((name, entry))
    return found


@functools.cache
def code_version() -> str:
    """`<package version>+<digest>`: the digest (sha256, first `DIGEST_LENGTH` hex
    digits) of the paths and bytes of every file of `CODE_PACKAGES`, in sorted order.
    Computed once per process."""
    digest = hashlib.sha256()
    for package in CODE_PACKAGES:
        for name, entry in sorted(_files(resources.files(package), package)):
            digest.update(name.encode() + b"\0" + entry.read_bytes() + b"\0")
    return f"{__version__}+{digest.hexdigest()[:DIGEST_LENGTH]}"
