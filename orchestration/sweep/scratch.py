"""A case runner's scratch folder: where its cases write their temporary files (the CSV a
case records, an FMU archive being extracted), so that none outlives its case, however the
runner ends.

The folder is ``<cache>/scratch/runner-XXXX/``, with a lock file beside it,
``runner-XXXX.lock``, held (``fcntl.flock``) by the worker that made it and by its runner
process, which inherits the descriptor. The worker removes the folder when its runner ends
(a case timeout, a crash, a kill, a replacement); the runner removes it at the end of its
input and when its worker is gone. A folder whose lock no process holds any more (a worker
and its runner killed together) is removed by the next :class:`Scratch` made on the
machine.
"""
from __future__ import annotations

import fcntl
import os
import shutil
import tempfile
from pathlib import Path

_NEW = ".new-"


def remove(folder: Path) -> None:
    """Remove a scratch folder and its lock file (whatever is left of them)."""
    folder = Path(folder)
    shutil.rmtree(folder, ignore_errors=True)
    try:
        folder.with_name(folder.name + ".lock").unlink()
    except FileNotFoundError:
        pass


def remove_stale(root: Path) -> None:
    """Remove the scratch folders under ``root`` whose lock no process holds."""
    for lock in Path(root).glob("runner-*.lock"):
        try:
            fd = os.open(lock, os.O_RDWR)
        except OSError:
            continue
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            # still the file of that name (not removed and its name taken again meanwhile)
            if os.fstat(fd).st_ino == os.stat(lock).st_ino:
                remove(lock.with_suffix(""))
        except OSError:           # held by a live worker or runner; or gone meanwhile
            pass
        finally:
            os.close(fd)


class Scratch:
    """A new scratch folder under ``cache/scratch`` (``folder``), its lock held through
    ``fd`` (to be inherited by the runner process)."""

    def __init__(self, cache: Path):
        root = Path(cache) / "scratch"
        root.mkdir(parents=True, exist_ok=True)
        remove_stale(root)
        fd, tmp = tempfile.mkstemp(prefix=_NEW, dir=root)
        self.folder = root / f"runner-{Path(tmp).name[len(_NEW):]}"
        try:
            # locked before it has the name remove_stale looks for
            fcntl.flock(fd, fcntl.LOCK_EX)
            os.rename(tmp, self.folder.with_name(self.folder.name + ".lock"))
            self.folder.mkdir()
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            remove(self.folder)
            os.close(fd)
            raise
        self.fd = fd

    def remove(self) -> None:
        """Remove the folder and its lock file, and release the lock."""
        if self.fd is None:
            return
        remove(self.folder)
        os.close(self.fd)
        self.fd = None
