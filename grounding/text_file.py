"""Reading a text file a person named (a frame, a dialogue script): whatever is wrong with it is
one error of the caller's kind that says what was expected, never an OSError's traceback.
"""

from __future__ import annotations

from pathlib import Path


def read_text_file(
    path: Path,
    *,
    what: str,
    expected: str,
    error: type[Exception],
    max_bytes: int | None = None,
) -> str:
    """The UTF-8 text of `path`; `what` names the file in messages ("frame"), `expected` says
    what it should be ("a JSON frame"), `error` is the error raised with the message."""
    if path.is_dir():
        raise error(f"{what} {path}: is a directory; give the path of {expected} file")
    try:
        if max_bytes is not None and path.stat().st_size > max_bytes:
            raise error(f"{what} {path}: larger than {max_bytes} bytes; is it {expected}?")
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"{what} {path}: no such file; give the path of {expected} file") from None
    except UnicodeDecodeError:
        raise error(f"{what} {path}: not UTF-8 text; expected {expected}, saved as UTF-8") from None
    except OSError as failure:
        raise error(f"{what} {path}: cannot be read ({failure.strerror})") from None
