"""SSP and FMU files as zip archives: the one check that an archive is safe to open, its
safe extraction, :class:`Unpacked`, which extracts each archive of a run once, and
:class:`CachedUnpacked`, which extracts each archive once per content for many runs."""
from __future__ import annotations

import hashlib
import os
import posixpath
import shutil
import tempfile
import zipfile
from pathlib import Path

from ..errors import InputError

#: refuse SSP/FMU archives that would unpack to more than this (zip bombs)
MAX_UNPACKED = 2 * 1024 ** 3


class SystemFileError(InputError):
    """An SSP/FMU file that cannot be used; the message names the file and the reason."""


def unsafe_entries(archive: Path) -> list[str]:
    """What makes a zip archive unsafe to extract, without extracting it: entries that
    would be written outside the extraction folder (``../``, absolute paths, drive letters,
    backslash forms of these), symbolic links, and more than :data:`MAX_UNPACKED` bytes
    when unpacked (declared sizes; Python's zipfile never writes more than declared)."""
    problems = []
    with zipfile.ZipFile(archive) as z:
        total = 0
        for info in z.infolist():
            name = info.filename
            flat = name.replace("\\", "/")
            norm = posixpath.normpath(flat)
            if flat.startswith("/") or norm == ".." or norm.startswith("../") or \
                    ":" in flat.split("/")[0] or "\0" in name:
                problems.append(f"{archive}: entry {name!r} would be written outside the "
                                "extraction folder")
            elif (info.external_attr >> 16) & 0o170000 == 0o120000:
                problems.append(f"{archive}: entry {name!r} is a symbolic link")
            total += info.file_size
        if total > MAX_UNPACKED:
            problems.append(f"{archive}: unpacks to {total} bytes, more than the limit of "
                            f"{MAX_UNPACKED} bytes")
    return problems


def zip_problems(archive: Path, what: str, member: str | None = None) -> list[str]:
    """Why ``archive`` (an SSP or FMU, named ``what`` in the messages) cannot be opened:
    missing, not a zip archive, unsafe entries (:func:`unsafe_entries`), or without the
    entry ``member``. Empty: fit to read and extract."""
    if not archive.exists():
        return [f"{archive}: no such file"]
    if not zipfile.is_zipfile(archive):
        return [f"{archive}: not a valid {what} (not a zip archive)"]
    try:
        problems = unsafe_entries(archive)
        if member is not None:
            with zipfile.ZipFile(archive) as z:
                if member not in z.namelist():
                    problems.append(f"{archive}: no {member} in the {what}")
    except (zipfile.BadZipFile, zipfile.LargeZipFile, NotImplementedError, EOFError) as exc:
        return [f"{archive}: not a valid {what}: {exc}"]
    return problems


def check_zip(archive: Path, what: str, member: str | None = None) -> None:
    """Raise SystemFileError with the first of :func:`zip_problems`."""
    problems = zip_problems(archive, what, member)
    if problems:
        raise SystemFileError(problems[0])


def safe_extract(archive: Path, dest: Path, what: str = "archive") -> None:
    """Extract a zip archive, refusing entries outside ``dest``, links and zip bombs."""
    check_zip(archive, what)
    try:
        with zipfile.ZipFile(archive) as z:
            z.extractall(dest)
    except (zipfile.BadZipFile, zipfile.LargeZipFile, NotImplementedError, EOFError) as exc:
        raise SystemFileError(f"{archive}: not a valid {what}: {exc}") from None
    except OSError as exc:
        raise SystemFileError(f"{archive}: cannot be extracted: {exc.strerror or exc}") from None


class Unpacked:
    """Archives extracted into folders under ``root``, each archive once: the runs of one
    ``deburr simulate`` (a scenario and its ablations) share the SSP's and the FMUs'
    folders, so each pythonfmu binary is loaded from one path (and mapped once)."""

    def __init__(self, root: Path):
        self.root = Path(root)
        self._folders: dict[Path, Path] = {}

    def folder(self, archive: Path, what: str, name: str) -> Path:
        """The folder holding ``archive`` extracted (``root/name``, or ``root/name_<k>``
        if another archive has that name already)."""
        key = Path(archive).resolve()
        dest = self._folders.get(key)
        if dest is None:
            taken = set(self._folders.values())
            dest, k = self.root / name, 1
            while dest in taken:
                dest, k = self.root / f"{name}_{k}", k + 1
            safe_extract(archive, dest, what)
            self._folders[key] = dest
        return dest


def content_hash(path: Path) -> str:
    """SHA-256 of a file's bytes (hex)."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


class CachedUnpacked(Unpacked):
    """Archives extracted into ``root/<name>-<content hash>``, each content once for every
    run and every process sharing ``root``: the runs of a study load each FMU from one path,
    so each pythonfmu binary is mapped once per process however many runs it makes. An
    archive is extracted into a temporary sibling and renamed, so that a process never sees
    another's half-extracted folder. ``scratch``: where that temporary folder is made (on
    the file system of ``root``; default ``root``)."""

    def __init__(self, root: Path, scratch: Path | None = None):
        super().__init__(root)
        self.scratch = Path(scratch) if scratch is not None else self.root

    def folder(self, archive: Path, what: str, name: str) -> Path:
        key = Path(archive).resolve()
        dest = self._folders.get(key)
        if dest is None:
            dest = self.root / f"{name}-{content_hash(archive)[:20]}"
            if not dest.is_dir():
                self.root.mkdir(parents=True, exist_ok=True)
                tmp = Path(tempfile.mkdtemp(prefix=f".{dest.name}.", dir=self.scratch))
                try:
                    safe_extract(archive, tmp, what)
                    os.rename(tmp, dest)
                except OSError:
                    if not dest.is_dir():   # not another process's extraction first
                        raise
                finally:
                    shutil.rmtree(tmp, ignore_errors=True)
            self._folders[key] = dest
        return dest
