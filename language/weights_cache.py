"""Trained weights kept between runs, so that a new process need not train them again.

Training the linear intent model takes about a second, and building the neighbours' vectors
about as long again; loading either takes milliseconds. They are kept in the user's cache
directory (`$SCENECHAT_CACHE_DIR`, else
`$XDG_CACHE_HOME/scenechat`, else `~/.cache/scenechat`), one file per key: a hash of
everything they were trained from (the examples, the features, the trainer's settings), so a
changed language or trainer never meets old weights. A file is written to a temporary name and
renamed, so a crash leaves the old file or none; one that cannot be read or written only means
training again. Nothing here is needed for a correct answer, only for a quick first one.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

FORMAT = "scenechat-linear-1"
SHIPPED = Path(__file__).resolve().parent / "trained"
"""The trained files the package ships (`python -m scenechat.language train` writes them):
looked in first, so that no user's machine trains at run time; the user's cache only holds
what a changed language or trainer needed built again."""


def cache_dir() -> Path:
    """Where cached weights live (the directory need not exist yet)."""
    explicit = os.environ.get("SCENECHAT_CACHE_DIR")
    if explicit:
        return Path(explicit)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "scenechat"


@contextmanager
def kept_in(folder: Path | str) -> Iterator[None]:
    """Everything built inside the block is kept in (and looked for in) `folder`: the
    shipped folder for `train`, a throw-away one for the evaluation's folds."""
    before = os.environ.get("SCENECHAT_CACHE_DIR")
    os.environ["SCENECHAT_CACHE_DIR"] = str(folder)
    try:
        yield
    finally:
        if before is None:
            del os.environ["SCENECHAT_CACHE_DIR"]
        else:
            os.environ["SCENECHAT_CACHE_DIR"] = before


def key_of(parts: Iterable[str]) -> str:
    """A short hash of the strings the weights were trained from, in order."""
    digest = hashlib.sha256(FORMAT.encode())
    for part in parts:
        digest.update(part.encode("utf-8", "surrogatepass"))
        digest.update(b"\x00")
    return digest.hexdigest()[:24]


def load(key: str) -> dict[str, npt.NDArray[np.float32]] | None:
    """The weights saved under `key`, or None when there are none or they cannot be read."""
    saved = load_arrays("intent-weights", key)
    if saved is None:
        return None
    try:
        return {name: np.asarray(array, dtype=np.float32) for name, array in saved.items()}
    except ValueError:
        return None


def save(key: str, *, weights: npt.NDArray[np.float32], bias: npt.NDArray[np.float32]) -> None:
    """Keep the weights under `key`; quietly nothing when the cache cannot be written."""
    save_arrays("intent-weights", key, {"weights": weights, "bias": bias})


def load_arrays(kind: str, key: str) -> dict[str, npt.NDArray[Any]] | None:
    """The arrays of `kind` saved under `key` as they were saved (numbers and strings, never
    pickled objects), or None when there are none or they cannot be read."""
    for folder in (SHIPPED, cache_dir()):
        try:
            with np.load(folder / f"{kind}-{key}.npz", allow_pickle=False) as saved:
                return {name: saved[name] for name in saved.files}
        except (OSError, ValueError, KeyError, EOFError):
            continue
    return None


def save_arrays(kind: str, key: str, arrays: Mapping[str, npt.NDArray[Any]]) -> None:
    """Keep `arrays` under `key`: written to a temporary name and renamed; quietly nothing
    when the cache cannot be written."""
    folder = cache_dir()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=folder, suffix=".tmp")
        with os.fdopen(handle, "wb") as out:
            if folder == SHIPPED and kind in COMPRESSED_KINDS:
                np.savez_compressed(out, allow_pickle=False, **arrays)
            else:
                np.savez(out, allow_pickle=False, **arrays)
        os.replace(temporary, folder / f"{kind}-{key}.npz")
        _prune(folder, kind)
    except (OSError, ValueError):
        return


COMPRESSED_KINDS = frozenset({"slot-templates", "intent-weights"})
"""Shipped kinds kept compressed: the templates' strings are mostly padding (47 MB raw, 1 MB
compressed); the neighbours' vectors load faster as they are (decompressing them took a
sixth of the first answer)."""
KEPT_PER_KIND = 3
"""How many files of a kind stay (the newest): a new language or version makes a new file,
and the old ones would otherwise pile up (the neighbours' vectors are about 12 MB)."""


def _prune(folder: Path, kind: str) -> None:
    """Remove all but the newest `KEPT_PER_KIND` files of `kind` (another process that still
    wanted one builds it again)."""
    files = sorted(folder.glob(f"{kind}-*.npz"), key=lambda p: p.stat().st_mtime, reverse=True)
    for old in files[KEPT_PER_KIND:]:
        old.unlink(missing_ok=True)
