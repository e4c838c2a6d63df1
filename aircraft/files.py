"""Writing output files whole or not at all, and the one rule for an output that exists already."""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO

from aircraft.errors import InputError
from aircraft.interrupts import sigint_held


def atomic_write(path: str | os.PathLike, write: Callable[[IO], object], binary: bool = False) -> Path:
    """Write ``path`` through ``write(fh)`` into a temporary file beside it, then rename it into
    place: a reader never sees half a file, and a failure leaves no file (and no temporary one).
    The folder is created if needed; the file gets the usual permissions (0666 less the umask)."""
    path = Path(path)
    make_dirs(path.parent)
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as err:
        raise InputError(f"{path}: cannot write in {path.parent}: {_reason(err)}") from None
    try:
        with os.fdopen(fd, "wb") if binary else os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
            write(fh)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _reason(err: OSError) -> str:
    return err.strerror or type(err).__name__


def check_out_dir(out: str | os.PathLike, force: bool, option: str = "--out") -> Path:
    """The one rule of every ``--out``: a folder that does not exist yet, or is empty, is written; one
    that holds files (or a file in its place) is refused, unless ``force``, which replaces a folder
    (never a file, never the working folder or a folder above it). Returns the path."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise InputError(f"{out}: {option} names a file, not a folder")
    if out.is_dir() and any(out.iterdir()):
        if not force:
            raise InputError(f"{out}: already holds files; give another {option}, or --force to replace it")
        if Path.cwd().resolve().is_relative_to(out.resolve()):
            raise InputError(f"{out}: --force would replace the working folder or one above it")
    return out


def check_out_file(path: str | os.PathLike, force: bool, what: str = "--out") -> Path:
    """The rule for a file output: a file that exists is kept unless ``force``; a folder in its
    place is refused. Returns the path."""
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{path}: {what} names a folder, not a file")
    if path.exists() and not force:
        raise InputError(f"{path}: already exists; --force to replace it")
    return path


def make_dirs(folder: str | os.PathLike) -> list[Path]:
    """``mkdir -p folder``; returns the folders it created, outermost first. A folder that cannot be
    made is an InputError naming it and why."""
    folder = Path(folder)
    missing = []
    for f in (folder, *folder.parents):
        if f.is_dir():
            break
        if f.exists():
            raise InputError(f"{folder}: cannot create the folder: {f} is a file")
        missing.append(f)
    missing.reverse()
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        remove_dirs(missing)
        raise InputError(f"{folder}: cannot create the folder: {_reason(err)}") from None
    return missing


def remove_dirs(created: list[Path]) -> None:
    """Remove the folders ``make_dirs`` created (innermost first), if still empty."""
    for f in reversed(created):
        with contextlib.suppress(OSError):
            f.rmdir()


def check_writable(folder: str | os.PathLike, what: str | os.PathLike) -> None:
    """InputError naming ``what`` unless a file can be created in the existing ``folder`` (tried:
    permission bits do not bind root, a read-only mount or a full disk do)."""
    try:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".harv-write-test-")
        os.close(fd)
        os.unlink(tmp)
    except OSError as err:
        raise InputError(f"{what}: cannot write in {folder}: {_reason(err)}") from None


def _mode_dir(path: str | os.PathLike) -> None:
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(path, 0o777 & ~umask)


PARTIAL_MARK = ".partial-"




@contextlib.contextmanager
def staged_dir(out: str | os.PathLike, force: bool = False) -> Iterator[Path]:
    """A folder written whole or not at all: yields a temporary folder beside ``out`` (made now, so
    that an unwritable place fails before any work), which becomes ``out`` when the block ends. With
    ``force`` a folder already at ``out`` is replaced then; on an error or Ctrl-C the temporary folder
    is removed and ``out`` is left as it was."""
    out = check_out_dir(out, force)
    created = make_dirs(out.parent)
    try:
        tmp = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}{PARTIAL_MARK}"))
    except OSError as err:
        remove_dirs(created)
        raise InputError(f"{out}: cannot write in {out.parent}: {_reason(err)}") from None
    try:
        yield tmp
        _mode_dir(tmp)
        check_out_dir(out, force)      # nothing arrived there meanwhile
        with sigint_held():            # a Ctrl-C now lands once the folder is in place
            if out.is_dir() and any(out.iterdir()):
                old = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}.old-"))
                os.replace(out, old / out.name)
                os.replace(tmp, out)
                shutil.rmtree(old, ignore_errors=True)
            else:
                os.replace(tmp, out)        # over an empty folder too
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        remove_dirs(created)
        raise


def remove_partial_dirs(folder: str | os.PathLike) -> None:
    """Remove the temporary folders ``staged_dir`` left in ``folder`` (a process killed inside it)."""
    for path in Path(folder).glob(f".*{PARTIAL_MARK}*"):
        if path.is_dir():
            shutil.rmtree(path, ignore_errors=True)
