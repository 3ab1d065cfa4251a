"""Reproducible archives: the same sources give the same bytes.

* One epoch stamps every zip entry and an FMU's ``generationDateAndTime``:
  ``SOURCE_DATE_EPOCH`` if set (https://reproducible-builds.org/specs/source-date-epoch/),
  else the time of the last commit of the source tree (git), else :data:`FALLBACK_EPOCH`.
* Entries are written sorted by name, as regular files with mode 0644, deflated.
* An FMU's guid is a fingerprint of what it holds (:func:`fmu_guid`): FMI 2.0 has the guid
  identify the model description and the binaries and sources that go with it.
"""
from __future__ import annotations

import datetime
import hashlib
import os
import re
import subprocess
import time
import uuid
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: 1980-01-01T00:00:00Z, the earliest time a zip entry can hold
FALLBACK_EPOCH = 315532800

#: the root element's guid attribute in a modelDescription.xml
_GUID = re.compile(rb'(<fmiModelDescription\b[^>]*?\bguid=")([^"]*)(")')


def source_epoch(root: Path = ROOT) -> int:
    """Seconds since 1970 (UTC) that stand for the sources' time (see the module docstring)."""
    env = os.environ.get("SOURCE_DATE_EPOCH")
    if env:
        return max(int(env), FALLBACK_EPOCH)
    try:
        p = subprocess.run(["git", "-C", str(root), "log", "-1", "--format=%ct"],
                           capture_output=True, text=True, timeout=30)
        if p.returncode == 0 and p.stdout.strip().isdigit():
            return max(int(p.stdout.strip()), FALLBACK_EPOCH)
    except (OSError, subprocess.SubprocessError):
        pass
    return FALLBACK_EPOCH


def iso_time(epoch: int) -> str:
    """``epoch`` as ISO 8601 UTC (the form of ``generationDateAndTime``)."""
    return datetime.datetime.fromtimestamp(epoch, datetime.timezone.utc).isoformat(
        timespec="seconds")


def write_zip(path: Path, entries: dict[str, bytes], epoch: int | None = None) -> Path:
    """Write ``entries`` (archive name -> bytes) into the zip file ``path``, reproducibly
    (see the module docstring); ``epoch`` defaults to :func:`source_epoch`."""
    stamp = time.gmtime(source_epoch() if epoch is None else epoch)[:6]
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with zipfile.ZipFile(tmp, "w") as z:
        for name in sorted(entries):
            info = zipfile.ZipInfo(name, date_time=stamp)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.create_system = 3                    # unix: the mode below is meaningful
            info.external_attr = 0o100644 << 16       # a regular file, rw-r--r--
            z.writestr(info, entries[name])
    tmp.replace(path)
    return path


def blank_guid(model_description: bytes) -> bytes:
    """The modelDescription with an empty guid attribute."""
    text, n = _GUID.subn(rb"\g<1>\g<3>", model_description, count=1)
    if n != 1:
        raise ValueError("modelDescription.xml has no guid attribute")
    return text


def fmu_guid(entries: dict[str, bytes]) -> str:
    """The guid of an FMU's ``entries``: a UUID (version 8, RFC 9562) made of the SHA-256 of
    its modelDescription with the guid blank, then of each other entry's name and SHA-256,
    in name order."""
    h = hashlib.sha256(blank_guid(entries["modelDescription.xml"]))
    for name in sorted(entries):
        if name != "modelDescription.xml":
            h.update(name.encode() + b"\0" + hashlib.sha256(entries[name]).digest())
    b = bytearray(h.digest()[:16])
    b[6] = (b[6] & 0x0F) | 0x80                       # version 8
    b[8] = (b[8] & 0x3F) | 0x80                       # RFC 9562 variant
    return "{" + str(uuid.UUID(bytes=bytes(b))) + "}"


def set_guid(model_description: bytes, guid: str) -> bytes:
    """The modelDescription with ``guid`` as its guid attribute."""
    return _GUID.sub(lambda m: m.group(1) + guid.encode() + m.group(3),
                     blank_guid(model_description), count=1)
