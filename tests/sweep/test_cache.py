"""The extraction cache: each archive's content extracted once under the cache folder,
reused by every later user of that folder (another process, another study)."""
from __future__ import annotations

import zipfile

from orchestration.ssp.archive import CachedUnpacked, content_hash


def _zip(path, text):
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("modelDescription.xml", text)
    return path


def test_one_extraction_per_content(tmp_path):
    a = _zip(tmp_path / "a.fmu", "<a/>")
    copy = _zip(tmp_path / "copy.fmu", "<a/>")       # same content, another file
    b = _zip(tmp_path / "b.fmu", "<b/>")
    root = tmp_path / "cache"
    first = CachedUnpacked(root).folder(a, "FMU", "Plant")
    assert first.name == f"Plant-{content_hash(a)[:20]}"
    stamp = (first / "modelDescription.xml").stat().st_mtime_ns
    again = CachedUnpacked(root)                       # another process, later
    assert again.folder(copy, "FMU", "Plant") == first
    assert (first / "modelDescription.xml").stat().st_mtime_ns == stamp   # not extracted again
    other = again.folder(b, "FMU", "Plant")
    assert other != first and (other / "modelDescription.xml").read_text() == "<b/>"
    assert sorted(p.name for p in root.iterdir()) == sorted([first.name, other.name])
