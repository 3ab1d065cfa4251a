"""Two builds of the same sources give the same bytes, and each guid fingerprints its FMU.

The whole build (the Python FMUs, the native FMUs with their binaries for every platform, the
SSPs and the system FMU) runs twice into two folders; every artifact must be byte-identical.
zig keeps what it compiled in its cache and would hand the second build the first one's
objects: the second build compiles every native FMU's C files anew (a cache folder of its
own, ZIG_LOCAL_CACHE_DIR; zig's C libraries stay in its global cache). The guid of each pythonfmu FMU is
recomputed here from the FMU's entries (the definition in orchestration/reproducible.py),
and every stamp (zip entries, generationDateAndTime) is the last commit's time.
"""
from __future__ import annotations

import datetime
import hashlib
import subprocess
import time
import uuid
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest

from orchestration.build import fmus as build
from orchestration.build import native
from orchestration.build import systemfiles as system
from orchestration.reproducible import FALLBACK_EPOCH, source_epoch, write_zip

ROOT = Path(__file__).resolve().parents[2]
ARTIFACTS = ("fmus/Plant.fmu", "fmus/Process.fmu", "fmus/Trajectory.fmu", "fmus/Controller.fmu",
             "fmus/ProcessNative.fmu", "DeburringSystem.ssp", "DeburringSystemNative.ssp",
             "DeburringSystem.fmu", "fmi3/PlantNative.fmu", "fmi3/ControllerNative.fmu",
             "fmus/PlantNativeME.fmu", "fmi3/PlantNativeME.fmu", "fmi3/DeburringSystemNative.ssp",
             "fmus/SensorsNative.fmu", "fmi3/SensorsNative.fmu", "DeburringSystemSensedNative.ssp")
PYTHON_FMUS = ("fmus/Plant.fmu", "fmus/Process.fmu", "fmus/Trajectory.fmu",
               "fmus/Controller.fmu", "DeburringSystem.fmu")


@pytest.fixture(scope="module")
def two_builds(tmp_path_factory):
    if native.find_c_compiler() is None:
        pytest.skip("no C compiler: ProcessNative.fmu and DeburringSystemNative.ssp not built")
    out = []
    for tag in ("first", "second"):
        d = tmp_path_factory.mktemp(tag)
        with pytest.MonkeyPatch.context() as mp:
            if tag == "second":
                mp.setenv("ZIG_LOCAL_CACHE_DIR", str(tmp_path_factory.mktemp("zig_cache")))
            build.build_all(d)
            system.build_system(d)
        out.append(d)
    return out


@pytest.mark.parametrize("artifact", ARTIFACTS)
def test_two_builds_give_byte_identical_artifacts(two_builds, artifact):
    a, b = (d / artifact for d in two_builds)
    assert a.read_bytes() == b.read_bytes(), f"{artifact} differs between two builds"


def test_two_builds_give_the_same_files(two_builds):
    a, b = ({f.relative_to(d): f.read_bytes() for f in d.rglob("*") if f.is_file()}
            for d in two_builds)
    assert sorted(a) == sorted(b)
    assert [f for f in a if a[f] != b[f]] == []


def _fingerprint(entries: dict[str, bytes], guid: str) -> str:
    md = entries["modelDescription.xml"]
    assert md.count(f'guid="{guid}"'.encode()) == 1
    h = hashlib.sha256(md.replace(f'guid="{guid}"'.encode(), b'guid=""'))
    for name in sorted(entries):
        if name != "modelDescription.xml":
            h.update(name.encode() + b"\0" + hashlib.sha256(entries[name]).digest())
    b = bytearray(h.digest()[:16])
    b[6] = (b[6] & 0x0F) | 0x80
    b[8] = (b[8] & 0x3F) | 0x80
    return "{" + str(uuid.UUID(bytes=bytes(b))) + "}"


def _git_epoch() -> int | None:
    p = subprocess.run(["git", "-C", str(ROOT), "log", "-1", "--format=%ct"],
                       capture_output=True, text=True)
    return int(p.stdout) if p.returncode == 0 and p.stdout.strip() else None


@pytest.mark.parametrize("artifact", PYTHON_FMUS)
def test_the_guid_is_the_fingerprint_of_the_fmu(two_builds, artifact, monkeypatch):
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    with zipfile.ZipFile(two_builds[0] / artifact) as z:
        entries = {n: z.read(n) for n in z.namelist()}
        infos = z.infolist()
    root = ET.fromstring(entries["modelDescription.xml"])
    guid = root.get("guid")
    assert guid == _fingerprint(entries, guid)
    epoch = _git_epoch() or FALLBACK_EPOCH
    assert root.get("generationDateAndTime") == datetime.datetime.fromtimestamp(
        epoch, datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%S+00:00")
    stamp = time.gmtime(epoch)[:6]
    assert {i.date_time for i in infos} == {stamp[:5] + (stamp[5] // 2 * 2,)}  # zip: 2 s steps
    assert [i.filename for i in infos] == sorted(entries)
    assert {i.external_attr >> 16 for i in infos} == {0o100644}


def test_the_guid_changes_with_any_entry(two_builds):
    with zipfile.ZipFile(two_builds[0] / "fmus/Plant.fmu") as z:
        entries = {n: z.read(n) for n in z.namelist()}
    guid = ET.fromstring(entries["modelDescription.xml"]).get("guid")
    entries["resources/_deburr_plant/plant/model.py"] += b"\n"
    assert _fingerprint(entries, guid) != guid


def test_source_date_epoch_sets_the_stamp(tmp_path, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    assert source_epoch() == 1700000000
    write_zip(tmp_path / "a.zip", {"b": b"2", "a": b"1"})
    with zipfile.ZipFile(tmp_path / "a.zip") as z:
        assert [(i.filename, i.date_time) for i in z.infolist()] == [
            ("a", (2023, 11, 14, 22, 13, 20)), ("b", (2023, 11, 14, 22, 13, 20))]
