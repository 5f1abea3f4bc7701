"""Packing a dataset folder in the public layout into the compact copy the package ships.

The copy is one zip archive (LZMA) of the files the loader reads, in the public layout
and under the same names, so that `drake_carry.study.data` reads it with the code that reads
a folder. Numbers are rounded on the way: JSON floats to `DECIMALS` decimals (1e-8 m
or rad at most off), the `*_wrt_table.dat` rows to `DAT_DIGITS` significant digits. Pair
keys of the `time_and_vel_*.json` files become `pair_01`, `pair_02`, ... in sorted order
(the public files name participants). Entries carry a fixed date and sorted names, so
packing the same folder twice gives the same bytes.
"""

from __future__ import annotations

import io
import json
import os
import zipfile
from pathlib import Path

import numpy as np

from drake_carry.files import atomic_write
from drake_carry.study.data import DURATION_FILES, MEAN_FILE_PATTERN, Dataset

DECIMALS = 8
DAT_DIGITS = 12
OTHER_JSON_FILES = ("start_and_end.json",)
DAT_FILES = ("subject1_wrt_table.dat", "subject2_wrt_table.dat")
_FIXED_DATE = (1980, 1, 1, 0, 0, 0)


def _rounded(value):
    if isinstance(value, float):
        return round(value, DECIMALS)
    if isinstance(value, list):
        return [_rounded(v) for v in value]
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items()}
    return value


def _pair_names(folder: Path) -> dict[str, str]:
    """Every pair key of the duration files -> `pair_NN`, numbered in sorted order."""
    keys = set()
    for name in DURATION_FILES:
        if (folder / name).exists():
            keys |= set(json.loads((folder / name).read_text()))
    return {key: f"pair_{i:02d}" for i, key in enumerate(sorted(keys), start=1)}


def packed_files(folder: str | os.PathLike) -> dict[str, bytes]:
    """The archive's entries (name -> content) for a folder in the public layout."""
    folder = Path(folder)
    _ = Dataset(folder).frame  # parsed in full: a malformed folder is rejected (BadInput)
    pairs = _pair_names(folder)
    entries = {}
    for path in sorted(folder.iterdir()):
        if MEAN_FILE_PATTERN.match(path.name) or path.name in OTHER_JSON_FILES:
            content = _rounded(json.loads(path.read_text()))
        elif path.name in DURATION_FILES:
            content = {pairs[k]: _rounded(v) for k, v in json.loads(path.read_text()).items()}
        elif path.name in DAT_FILES:
            text = io.StringIO()
            np.savetxt(text, np.loadtxt(path), fmt=f"%.{DAT_DIGITS - 1}e")
            entries[path.name] = text.getvalue().encode()
            continue
        else:
            continue
        entries[path.name] = json.dumps(content, separators=(",", ":")).encode()
    return entries


def pack(folder: str | os.PathLike, archive: str | os.PathLike) -> int:
    """Write the compact copy of `folder` to `archive` (atomically); returns its size in bytes."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as zipped:
        for name, content in packed_files(folder).items():
            info = zipfile.ZipInfo(name, date_time=_FIXED_DATE)
            info.compress_type = zipfile.ZIP_LZMA
            zipped.writestr(info, content)
    with atomic_write(archive, "wb") as stream:
        stream.write(buffer.getvalue())
    return len(buffer.getvalue())
