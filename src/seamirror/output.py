"""Writing files and folders atomically: a temporary name in the same folder, then a rename.

Nothing is ever half-written: a failure leaves the old file or folder (or none) in place.
Temporaries are named ``.seamirror-tmp-<pid>-...`` so that a run killed part-way (which cannot
clean up after itself) leaves something recognisable: the next write into the same folder
removes every such entry whose process is gone. Files get the mode ``open()`` would give a new
file (0666 minus the umask), also when they replace an old one.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import errno
import fnmatch
import os
import re
import shutil
import tempfile
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

import numpy as np

from .errors import SeamirrorError

TMP_PREFIX = ".seamirror-tmp-"
_TMP_PID = re.compile(re.escape(TMP_PREFIX) + r"(\d+)-")


def _umask() -> int:
    try:  # Linux: read it without changing it (no race with other threads)
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    old = os.umask(0o022)
    os.umask(old)
    return old


def new_file_mode() -> int:
    """The mode ``open(path, "w")`` gives a new file: 0666 minus the umask."""
    return 0o666 & ~_umask()


def new_folder_mode() -> int:
    """The mode ``os.mkdir(path)`` gives a new folder: 0777 minus the umask."""
    return 0o777 & ~_umask()


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # alive, someone else's
        return True
    return True


def clean_stale(folder: str | os.PathLike) -> list[Path]:
    """Remove the temporaries of seamirror runs that died in ``folder``; return what went.

    Only entries named by :data:`TMP_PREFIX` whose process id is no longer running are touched
    (on a folder shared between machines over a network a live process elsewhere could match:
    such folders are not supported).
    """
    removed: list[Path] = []
    try:
        entries = list(os.scandir(os.fspath(folder)))
    except OSError:
        return removed
    for entry in entries:
        m = _TMP_PID.match(entry.name)
        if not m or int(m.group(1)) == os.getpid() or _pid_alive(int(m.group(1))):
            continue
        try:
            if entry.is_dir(follow_symlinks=False):
                shutil.rmtree(entry.path)
            else:
                os.unlink(entry.path)
            removed.append(Path(entry.path))
        except OSError:
            pass  # not ours to force: leave it
    return removed


def _folder_of(target: Path) -> Path:
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise SeamirrorError(f"output folder does not exist: {str(folder)!r}")
    return folder


def _io_error(target: Path, exc: OSError) -> SeamirrorError:
    reason = exc.strerror or str(exc)
    return SeamirrorError(f"cannot write {str(target)!r}: {reason}")


def make_temporary(target: Path, folder: bool = False) -> Path:
    """A new private temporary file (or folder) beside ``target``, named so that the next run
    writing there removes it if this process dies (:func:`clean_stale` runs first)."""
    parent = _folder_of(target)
    clean_stale(parent)
    prefix = f"{TMP_PREFIX}{os.getpid()}-{_safe(target.stem)}."
    try:  # the suffix stays last: writers pick the format by it
        if folder:
            return Path(tempfile.mkdtemp(prefix=prefix, dir=parent))
        fd, tmp = tempfile.mkstemp(prefix=prefix, suffix=_safe(target.suffix), dir=parent)
    except OSError as exc:
        raise _io_error(target, exc) from None
    os.close(fd)
    return Path(tmp)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it over ``path`` only on success.

    An OSError inside (a full disk, a read-only folder) becomes a one-line SeamirrorError; the
    temporary is removed whatever happens.
    """
    target = Path(path)
    if target.is_dir():
        raise SeamirrorError(f"output {str(target)!r} is a folder, not a file")
    tmp_path = make_temporary(target)
    try:
        try:
            yield tmp_path
            os.chmod(tmp_path, new_file_mode())
            os.replace(tmp_path, target)
        except OSError as exc:
            raise _io_error(target, exc) from None
    finally:
        with contextlib.suppress(OSError):
            tmp_path.unlink()


def _safe(name: str) -> str:
    """``name`` in ASCII letters, digits and ``._-``: a temporary's name must reach libraries
    that take UTF-8 only (OpenImageIO), whatever bytes the target's name holds."""
    return re.sub(r"[^A-Za-z0-9._-]", "_", name)


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths in one step (Linux renameat2 RENAME_EXCHANGE); False where unsupported."""
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    rc = fn(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange)
    if rc == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP):
        return False
    raise OSError(err, os.strerror(err), str(b))


def _link_or_copy(src: str, dst: str) -> None:
    try:
        os.link(src, dst, follow_symlinks=False)
    except OSError:
        shutil.copy2(src, dst, follow_symlinks=False)


@contextlib.contextmanager
def atomic_folder(path: str | os.PathLike, replaces: Iterable[str] = ()) -> Iterator[Path]:
    """Yield an empty temporary folder beside ``path``; on success it becomes ``path`` whole.

    If ``path`` already is a folder, the files of the old set (names matching the glob patterns
    ``replaces``, e.g. ``("height_*.exr", "waves.json")``) are dropped and every other entry is
    carried over (hard-linked, or copied), then the new folder takes the old one's place in one
    rename (an atomic exchange on Linux): readers see the old set or the new, never a mix, and
    unrelated files in the folder survive. On failure the old folder is untouched and the
    temporary removed; a killed run's temporary is cleaned by the next write there.
    """
    target = Path(path)
    if target.is_symlink():
        target = target.resolve()
    parent = _folder_of(target)
    if target.exists() and not target.is_dir():
        raise SeamirrorError(f"output must be a folder, not the file {str(path)!r}")
    clean_stale(parent)
    try:
        tmp = Path(tempfile.mkdtemp(prefix=f"{TMP_PREFIX}{os.getpid()}-{_safe(target.name)}.",
                                    dir=parent))
    except OSError as exc:
        raise _io_error(target, exc) from None
    patterns = tuple(replaces)
    try:
        try:
            yield tmp
            if target.is_dir():
                os.chmod(tmp, target.stat().st_mode & 0o7777)
                for entry in os.scandir(target):
                    dst = tmp / entry.name
                    if dst.exists() or any(fnmatch.fnmatchcase(entry.name, p) for p in patterns):
                        continue
                    if entry.is_dir(follow_symlinks=False):
                        shutil.copytree(entry.path, dst, symlinks=True,
                                        copy_function=_link_or_copy)
                    else:
                        _link_or_copy(entry.path, str(dst))
                if not _exchange(tmp, target):  # tmp now holds the old folder
                    old = Path(tempfile.mkdtemp(prefix=f"{TMP_PREFIX}{os.getpid()}-old.",
                                                dir=parent))
                    os.replace(target, old / "x")
                    os.replace(tmp, target)
                    os.replace(old, tmp)
            else:
                os.chmod(tmp, 0o777 & ~_umask())
                os.replace(tmp, target)
        except OSError as exc:
            raise _io_error(target, exc) from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def write_atomic(path: str | os.PathLike, writer: Callable[[Path], object]) -> Path:
    """Call ``writer(tmp_path)`` (its return value is ignored) and move the result to
    ``path``."""
    with atomic_path(path) as tmp:
        writer(tmp)
    return Path(path)


def write_png(path: str | os.PathLike, image: np.ndarray) -> Path:
    """Write an (H, W, 3|4) or (H, W) uint8 array as PNG, row 0 at the top."""
    from PIL import Image

    if image.dtype != np.uint8:
        raise TypeError(f"PNG data must be uint8, not {image.dtype}")
    return write_atomic(path, lambda tmp: Image.fromarray(np.ascontiguousarray(image)).save(
        tmp, format="PNG"))


# OpenImageIO stamps files with the time they were written; a fixed value keeps the bytes a
# function of the inputs alone (the EXR header keeps the attribute, with no information).
EXR_DATETIME = "1970:01:01 00:00:00"


def write_exr(path: str | os.PathLike, image: np.ndarray,
              channels: tuple[str, ...] | None = None,
              attributes: dict[str, str] | None = None) -> Path:
    """Write a float array (H, W[, C]) as a linear float EXR through OpenImageIO, with optional
    string metadata ``attributes``. The same array gives the same bytes."""
    import OpenImageIO as oiio

    data = np.ascontiguousarray(image, dtype=np.float32)
    if data.ndim == 2:
        data = data[:, :, None]
    h, w, c = data.shape
    spec = oiio.ImageSpec(w, h, c, "float")
    if channels is not None:
        spec.channelnames = tuple(channels)
    for name, value in (attributes or {}).items():
        spec.attribute(name, value)
    spec.attribute("DateTime", EXR_DATETIME)

    def writer(tmp: Path) -> None:
        out = oiio.ImageOutput.create(str(tmp))
        if out is None or not out.open(str(tmp), spec):
            raise SeamirrorError(f"cannot write EXR {str(path)!r}: {_first_line(oiio.geterror())}")
        ok = out.write_image(data)
        ok = out.close() and ok
        if not ok:
            raise SeamirrorError(f"cannot write EXR {str(path)!r}: {_first_line(out.geterror())}")

    return write_atomic(path, writer)


def _first_line(text: str) -> str:
    lines = [s for s in str(text).strip().splitlines() if s.strip()]
    return lines[0] if lines else "unknown error"
