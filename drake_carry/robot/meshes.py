"""Binary STL -> Wavefront OBJ conversion with an on-disk cache outside the repository.

Drake's Meshcat does not draw TALOS's STL visuals; the same meshes as OBJ render.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numpy as np

from drake_carry.files import atomic_write

_RECORD = np.dtype([("normal", "<f4", 3), ("vertices", "<f4", (3, 3)), ("attribute", "<u2")])


def default_cache_dir() -> Path:
    """`$DRAKE_CARRY_CACHE/meshes`, else `~/.cache/drake_carry/meshes`."""
    root = os.environ.get("DRAKE_CARRY_CACHE") or Path.home() / ".cache" / "drake_carry"
    return Path(root) / "meshes"


def read_binary_stl(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray]:
    """Unique vertices (n, 3) and triangles (m, 3) of a binary STL file."""
    data = Path(path).read_bytes()
    count = int(np.frombuffer(data, "<u4", count=1, offset=80)[0])
    if len(data) < 84 + count * _RECORD.itemsize:
        raise ValueError(f"{path}: not a binary STL (truncated or ASCII)")
    records = np.frombuffer(data, _RECORD, count=count, offset=84)
    corners = records["vertices"].reshape(-1, 3).astype(np.float64)
    vertices, inverse = np.unique(corners.round(7), axis=0, return_inverse=True)
    return vertices, inverse.reshape(-1, 3)


def write_obj(path: str | os.PathLike, vertices: np.ndarray, triangles: np.ndarray) -> None:
    """Write a triangle mesh as OBJ (1-based indices), atomically."""
    lines = [f"v {x:.6g} {y:.6g} {z:.6g}" for x, y, z in vertices]
    lines += [f"f {a} {b} {c}" for a, b, c in triangles + 1]
    with atomic_write(path) as stream:
        stream.write("\n".join(lines) + "\n")


def cached_obj(stl_path: str | os.PathLike, cache_dir: Path | None = None) -> Path:
    """The OBJ twin of `stl_path` in the cache, converting it on first use."""
    source = Path(stl_path).resolve()
    key = hashlib.sha1(f"{source}:{source.stat().st_size}:{source.stat().st_mtime_ns}".encode())
    target = (cache_dir or default_cache_dir()) / f"{source.stem}-{key.hexdigest()[:12]}.obj"
    if not target.exists():
        write_obj(target, *read_binary_stl(source))
    return target
