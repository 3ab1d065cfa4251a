"""Recording, apart from stepping: rows streamed to a CSV file in fmpy's format, or to a
NumPy ``.npy`` file of the same columns (:class:`NpyRecorder`).

The file has a header ``"time","Plant.q_r[1]",...`` and one row per sample, as
``fmpy.util.write_csv`` lays it out, so ``fmpy.util.read_csv`` reads it back into a
structured array (:meth:`CsvRecorder.result`). Values are written with 17 significant
digits (``%.17g``), which gives back every double exactly (IEEE 754: 17 digits
round-trip); fmpy's writer prints the shortest such text (``repr``), which costs a third
more here (about 32 against 23 us for a row of 67 values), so ``0.1`` is written
``0.10000000000000001`` and ``2.0`` is written ``2``: the same numbers.

Rows go to the operating system every ``flush_every`` samples and on close, so memory
stays flat however long the run, and a run that fails or is killed keeps what it had
computed; they are forced to the disk (fsync) at most every ``sync_every`` seconds of wall
time and on close (an fsync costs about 0.5 ms here: after every flush it was 1-2 % of the
run).
"""
from __future__ import annotations

import errno
import os
import struct
import time
from pathlib import Path

from ..errors import WriteError
from . import compiled


class OutputError(WriteError):
    """The results cannot be written (folder not writable, disk full); exit code 5."""


class CsvRecorder:
    """Rows streamed to ``path``. ``append=True`` continues an existing file with the same
    columns (a resumed run) instead of starting a new one. Write failures (disk full, ...)
    raise :class:`OutputError`; the rows flushed before stay in the file (``rows_flushed``)."""

    def __init__(self, path: Path, columns: list[str], flush_every: int = 200,
                 append: bool = False, sync_every: float = 2.0):
        self.path = Path(path)
        self.columns = list(columns)
        self.rows = 0
        self.rows_flushed = 0
        self.flush_every = flush_every
        self.sync_every = sync_every
        self._synced = time.monotonic()
        self.last_time = None
        self.error: str | None = None
        self.skip = 0              # samples to drop (the first row of a resumed run)
        self._f = self._open(append)

    def _open(self, append: bool):
        """The file, its header written (or, ``append``, checked)."""
        header = ",".join(f'"{c}"' for c in ["time"] + self.columns) + "\n"
        self._fmt = ",".join(["%.17g"] * (1 + len(self.columns))) + "\n"
        if append:
            try:
                with open(self.path) as f:
                    first = f.readline()
            except OSError as exc:
                raise OutputError(f"cannot continue {self.path}: {exc.strerror or exc}") from None
            if first != header:
                raise OutputError(f"cannot continue {self.path}: its columns are not this "
                                  "system's")
        try:
            f = open(self.path, "ab" if append else "wb", buffering=1 << 16)
            if not append:
                f.write(header.encode())
        except OSError as exc:
            raise OutputError(f"cannot write {self.path}: {exc.strerror or exc}") from None
        return f

    def _line(self, t: float, row) -> bytes:
        return (self._fmt % (t, *row)).encode("ascii")

    def _failed(self, exc: OSError):
        self.error = exc.strerror or str(exc)
        try:
            self._f.close()        # flushes again (and fails again), then closes the file
        except OSError:
            pass
        raise OutputError(f"cannot write {self.path}: {self.error} (the first "
                          f"{self.rows_flushed} rows are in the file)") from None

    def sample(self, t: float, row) -> None:
        if len(row) != len(self.columns):
            raise ValueError(f"row of {len(row)} values for {len(self.columns)} columns")
        if self.skip:
            self.skip -= 1
            return
        try:
            self._f.write(self._line(t, row))
        except OSError as exc:
            self._failed(exc)
        self.rows += 1
        self.last_time = t
        if self.rows % self.flush_every == 0:
            self.flush()

    def sample_rows(self, block) -> None:
        """Rows ``[t, columns...]`` at once (a 2-D array of doubles, a row per sample): the
        file and the flushes as :meth:`sample` of each row makes them."""
        if block.shape[1] != 1 + len(self.columns):
            raise ValueError(f"rows of {block.shape[1] - 1} values for {len(self.columns)} "
                             "columns")
        if self.skip:
            n = min(self.skip, len(block))
            self.skip -= n
            block = block[n:]
        while len(block):
            n = min(len(block), self.flush_every - self.rows % self.flush_every)
            try:
                self._f.write(self._lines(block[:n]))
            except OSError as exc:
                self._failed(exc)
            self.rows += n
            self.last_time = float(block[n - 1, 0])
            if self.rows % self.flush_every == 0:
                self.flush()
            block = block[n:]

    def _lines(self, block):
        text = compiled.csv_text(block)
        if text is None:                # the library is not built: the same text in Python
            return "".join(self._fmt % tuple(r) for r in block.tolist()).encode("ascii")
        return text

    def flush(self, sync: bool | None = None) -> None:
        """Rows to the operating system; to the disk too if ``sync``, or (None) if the last
        fsync is ``sync_every`` seconds old."""
        if not self._f.closed:
            try:
                self._f.flush()
                now = time.monotonic()
                if sync or (sync is None and now - self._synced >= self.sync_every):
                    self._synced = now
                    os.fsync(self._f.fileno())
            except OSError as exc:
                if exc.errno not in (errno.EINVAL, errno.ENOTSUP):   # fsync of a pipe, a device
                    self._failed(exc)
            self.rows_flushed = self.rows

    def close(self) -> None:
        if not self._f.closed:
            self.flush(sync=True)
            self._f.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def result(self):
        """The recorded rows as a structured numpy array, the one ``fmpy.util.read_csv``
        gives of this file (scalar columns only), parsed by numpy's C reader."""
        import numpy as np
        self.flush()
        dtype = np.dtype([("time", np.float64)] + [(c, np.float64) for c in self.columns])
        rows = np.loadtxt(self.path, delimiter=",", skiprows=1, dtype=np.float64, ndmin=2)
        return np.ascontiguousarray(rows).view(dtype).reshape(-1)


class NpyRecorder(CsvRecorder):
    """Rows streamed to ``path`` as a NumPy ``.npy`` file: one structured array of doubles
    with the CSV's column names (``time`` first), which ``numpy.load`` reads back bit for
    bit, as :meth:`result` gives it. The rows are the raw little-endian doubles after the
    format's header; every flush writes the header again with the number of rows in the
    file, so a run that fails or is killed keeps a loadable file of the rows flushed
    before (bytes of a row written after the last flush are past the array's end). Flushing
    and syncing, failures and ``append``: as :class:`CsvRecorder`."""

    def _open(self, append: bool):
        names = ["time"] + self.columns
        self._descr = [(n, "<f8") for n in names]
        self._row = struct.Struct(f"<{len(names)}d")
        # the header is written again at every flush: room for any row count keeps its length
        fixed = len(self._dict(0)) + 20 + 1
        self._header_len = -(-(len(_NPY_MAGIC) + 2 + fixed) // 64) * 64 - len(_NPY_MAGIC) - 2
        self._before = self._continue() if append else 0     # rows of a continued file
        try:
            if append:
                f = open(self.path, "r+b", buffering=1 << 16)
                f.seek(self._header_len + len(_NPY_MAGIC) + 2 + self._before * self._row.size)
                f.truncate()           # drops a row half-written by a killed run
            else:
                f = open(self.path, "wb", buffering=1 << 16)
                f.write(self._header(0))
        except OSError as exc:
            raise OutputError(f"cannot write {self.path}: {exc.strerror or exc}") from None
        return f

    def _line(self, t: float, row) -> bytes:
        return self._row.pack(t, *row)

    def _lines(self, block) -> bytes:
        return block.astype("<f8", copy=False).tobytes()

    def _dict(self, n: int) -> str:
        return f"{{'descr': {self._descr!r}, 'fortran_order': False, 'shape': ({n},), }}"

    def _header(self, n: int) -> bytes:
        return (_NPY_MAGIC + struct.pack("<H", self._header_len)
                + self._dict(n).ljust(self._header_len - 1).encode("latin1") + b"\n")

    def _continue(self) -> int:
        """The rows of the file to continue, after checking its columns are these."""
        import numpy as np
        try:
            with open(self.path, "rb") as f:
                np.lib.format.read_magic(f)
                shape, fortran, dtype = np.lib.format.read_array_header_1_0(f)
                start = f.tell()
        except OSError as exc:
            raise OutputError(f"cannot continue {self.path}: {exc.strerror or exc}") from None
        except ValueError:
            raise OutputError(f"cannot continue {self.path}: not a results file of .npy "
                              "format 1.0") from None
        if (dtype.descr != self._descr or fortran or len(shape) != 1
                or start != len(_NPY_MAGIC) + 2 + self._header_len):
            raise OutputError(f"cannot continue {self.path}: its columns are not this "
                              "system's")
        return shape[0]

    def flush(self, sync: bool | None = None) -> None:
        """The rows to the operating system and the header's row count with them; to the
        disk too as :meth:`CsvRecorder.flush`."""
        if not self._f.closed and self.rows != self.rows_flushed:
            try:
                self._f.flush()
                self._f.seek(0)
                self._f.write(self._header(self._before + self.rows))
                self._f.seek(0, os.SEEK_END)
            except OSError as exc:
                self._failed(exc)
        super().flush(sync)

    def result(self):
        """The recorded rows as a structured numpy array (``numpy.load`` of the file)."""
        import numpy as np
        self.flush()
        return np.load(self.path)


#: the .npy format's magic string and version 1.0
_NPY_MAGIC = b"\x93NUMPY\x01\x00"

#: results file formats by name (``[output] format``, ``--format``): the recorder, the suffix
FORMATS = {"csv": (CsvRecorder, ".csv"), "npy": (NpyRecorder, ".npy")}


def recorder_for(path: Path, columns: list[str], append: bool = False):
    """The recorder of ``path``'s format (by its suffix: ``.npy``, else CSV)."""
    cls = NpyRecorder if Path(path).suffix == ".npy" else CsvRecorder
    return cls(path, columns, append=append)


class MemoryRecorder:
    """Rows kept in memory (short runs, tests): ``result()`` gives the structured array."""

    def __init__(self, columns: list[str]):
        self.columns = list(columns)
        self.times, self.rows = [], []

    def sample(self, t, row):
        self.times.append(float(t))
        self.rows.append(tuple(map(float, row)))

    def sample_rows(self, block):
        for r in block.tolist():
            self.times.append(r[0])
            self.rows.append(tuple(r[1:]))

    def result(self):
        import numpy as np
        dtype = [("time", float)] + [(c, float) for c in self.columns]
        return np.array([(t, *r) for t, r in zip(self.times, self.rows)], dtype=dtype)
