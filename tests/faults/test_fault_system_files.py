"""Bad system files (SSP, FMU) and bad wiring: refused before any FMU is instantiated, exit
code 2 from ``deburr simulate`` (3 from ``deburr validate``), a message naming the file or
component and the reason, nothing extracted outside its folder, no results written."""
from __future__ import annotations

import copy
import struct
import uuid
import zipfile
from pathlib import Path

import pytest
from fault_helpers import write_scenario, write_system
from faulty_fmus import MODES

from orchestration.ssp import archive as A
from orchestration.ssp import ssd as S


def simulate_refused(cli, tmp_path, ssp, fmi_calls=None, code=2):
    """``deburr simulate`` of a scenario naming ``ssp``: the exit code and the message;
    asserts that no result file was written and (with ``fmi_calls``) nothing instantiated."""
    sc = write_scenario(tmp_path / "case.toml", system=ssp, stop_time=1.0)
    out = tmp_path / "out"
    rc, _, err = cli("simulate", sc, "--out", out, "--quiet")
    assert rc == code, err
    assert err.startswith("deburr: error: "), err
    assert not list(out.glob("*.csv")) and not list(out.glob("*.json"))
    if fmi_calls is not None:
        assert not [c for c in fmi_calls if c[2] == "fmi2Instantiate"]
    return err


def rezip(src: Path, dst: Path, drop=(), add=(), links=()):
    """Copy a zip archive leaving out ``drop``, adding ``(name, bytes)`` entries and
    symbolic-link entries ``(name, target)``."""
    with zipfile.ZipFile(src) as zi, zipfile.ZipFile(dst, "w") as zo:
        for i in zi.infolist():
            if i.filename not in drop:
                zo.writestr(i, zi.read(i.filename))
        for name, data in add:
            zo.writestr(zipfile.ZipInfo(name), data)
        for name, target in links:
            info = zipfile.ZipInfo(name)
            info.external_attr = (0o120777 << 16)
            info.create_system = 3
            zo.writestr(info, target)
    return dst


def forge_size(archive: Path, entry: str, size: int) -> None:
    """Make the central directory claim that ``entry`` unpacks to ``size`` bytes."""
    data = bytearray(archive.read_bytes())
    name = entry.encode()
    pos = 0
    while True:
        pos = data.index(b"PK\x01\x02", pos)
        n = struct.unpack_from("<H", data, pos + 28)[0]
        if bytes(data[pos + 46:pos + 46 + n]) == name:
            struct.pack_into("<I", data, pos + 24, size)
            break
        pos += 4
    archive.write_bytes(bytes(data))


@pytest.fixture
def good_ssp(chain):
    return chain("good")


# ---------------------------------------------------------------- the SSP archive
def test_system_file_missing(tmp_path, cli):
    err = simulate_refused(cli, tmp_path, tmp_path / "nope.ssp")
    assert f"system file {tmp_path / 'nope.ssp'} not found" in err


def test_ssp_that_is_not_a_zip(tmp_path, cli, fmi_calls):
    bad = tmp_path / "text.ssp"
    bad.write_text("<SystemStructureDescription/>")
    err = simulate_refused(cli, tmp_path, bad, fmi_calls)
    assert err == f"deburr: error: {bad}: not a valid SSP (not a zip archive)\n"


def test_ssp_without_system_structure(tmp_path, cli, good_ssp):
    bad = rezip(good_ssp, tmp_path / "nossd.ssp", drop=["SystemStructure.ssd"])
    err = simulate_refused(cli, tmp_path, bad)
    assert f"{bad}: no SystemStructure.ssd in the archive" in err


def test_ssd_that_is_not_xml(tmp_path, cli, good_ssp):
    bad = rezip(good_ssp, tmp_path / "badxml.ssp", drop=["SystemStructure.ssd"],
                add=[("SystemStructure.ssd", b"<ssd:System unclosed")])
    err = simulate_refused(cli, tmp_path, bad)
    assert "SystemStructure.ssd: not valid XML" in err


def test_ssd_with_a_malformed_number(tmp_path, cli, good_ssp):
    with zipfile.ZipFile(good_ssp) as z:
        ssd = z.read("SystemStructure.ssd").replace(b'stopTime="1.0"', b'stopTime="one"')
    bad = rezip(good_ssp, tmp_path / "badnum.ssp", drop=["SystemStructure.ssd"],
                add=[("SystemStructure.ssd", ssd)])
    err = simulate_refused(cli, tmp_path, bad)
    assert "SystemStructure.ssd: malformed: ValueError" in err and "'one'" in err


@pytest.mark.parametrize("entry", ["../deburr_escape_{}.txt", "/tmp/deburr_escape_{}.txt",
                                   "resources/../../deburr_escape_{}.txt", "C:/deburr_escape_{}.txt",
                                   "..\\deburr_escape_{}.txt"],
                         ids=["dotdot", "absolute", "nested_dotdot", "drive_letter", "backslash"])
def test_ssp_entry_outside_the_extraction_folder(tmp_path, cli, good_ssp, entry):
    entry = entry.format(uuid.uuid4().hex)
    bad = rezip(good_ssp, tmp_path / "escape.ssp", add=[(entry, b"pwned")])
    err = simulate_refused(cli, tmp_path, bad)
    assert f"entry {entry!r} would be written outside the extraction folder" in err
    name = entry.replace("\\", "/").rsplit("/", 1)[-1]
    import tempfile
    for where in (Path(tempfile.gettempdir()), Path("/tmp"), Path.cwd(), tmp_path):
        assert not (where / name).exists()


def test_ssp_with_a_symbolic_link(tmp_path, cli, good_ssp):
    bad = rezip(good_ssp, tmp_path / "link.ssp", links=[("resources/passwd", "/etc/passwd")])
    err = simulate_refused(cli, tmp_path, bad)
    assert "entry 'resources/passwd' is a symbolic link" in err


def test_ssp_huge_when_unpacked(tmp_path, cli, good_ssp):
    bad = rezip(good_ssp, tmp_path / "bomb.ssp", add=[("resources/big.bin", b"0" * 16)])
    forge_size(bad, "resources/big.bin", 3 * 1024 ** 3)
    err = simulate_refused(cli, tmp_path, bad)
    assert f"{bad}: unpacks to " in err and f"more than the limit of {A.MAX_UNPACKED} bytes" in err


def test_ssp_zip_bomb_of_real_data(tmp_path, cli, good_ssp, monkeypatch):
    """A genuinely compressible bomb (8 MB of zeros in a few kB), with the limit lowered."""
    monkeypatch.setattr(A, "MAX_UNPACKED", 4 * 1024 ** 2)
    bad = tmp_path / "zeros.ssp"
    with zipfile.ZipFile(good_ssp) as zi, zipfile.ZipFile(bad, "w", zipfile.ZIP_DEFLATED) as zo:
        for i in zi.infolist():
            zo.writestr(i, zi.read(i.filename))
        zo.writestr("resources/zeros.bin", bytes(8 * 1024 ** 2))
    assert bad.stat().st_size < 1024 ** 2
    err = simulate_refused(cli, tmp_path, bad)
    assert "more than the limit of 4194304 bytes" in err


def test_component_source_outside_the_archive(tmp_path, cli, good_ssp):
    with zipfile.ZipFile(good_ssp) as z:
        ssd = z.read("SystemStructure.ssd").replace(b'source="resources/Sink.fmu"',
                                                   b'source="../../etc/Sink.fmu"')
    bad = rezip(good_ssp, tmp_path / "outside.ssp", drop=["SystemStructure.ssd"],
                add=[("SystemStructure.ssd", ssd)])
    err = simulate_refused(cli, tmp_path, bad)
    assert f"{bad}: component Sink source '../../etc/Sink.fmu' lies outside the archive" in err


def test_component_source_missing_from_the_archive(tmp_path, cli, good_ssp):
    bad = rezip(good_ssp, tmp_path / "nofmu.ssp", drop=["resources/Sink.fmu"])
    err = simulate_refused(cli, tmp_path, bad)
    assert "component Sink: resources/Sink.fmu is not in the archive" in err


# ---------------------------------------------------------------- FMUs inside the SSP
def _with_fmu(tmp_path, fault_fmus, bad_fmu: Path) -> Path:
    fmus = dict(fault_fmus, Sink=bad_fmu)
    return write_system(tmp_path / "withbad.ssp", fmus, {"Src": {"u": 1.0}, "Sink": {}},
                        [("Src", "y", "Sink", "u")])


def test_fmu_that_is_not_a_zip(tmp_path, cli, fault_fmus, fmi_calls):
    bad = tmp_path / "Sink.fmu"
    bad.write_text("MZ this is not an FMU")
    err = simulate_refused(cli, tmp_path, _with_fmu(tmp_path, fault_fmus, bad), fmi_calls)
    assert "component Sink: resources/Sink.fmu: not a valid FMU (not a zip archive)" in err


def test_fmu_without_model_description(tmp_path, cli, fault_fmus, fmi_calls):
    bad = rezip(fault_fmus["Sink"], tmp_path / "Sink.fmu", drop=["modelDescription.xml"])
    err = simulate_refused(cli, tmp_path, _with_fmu(tmp_path, fault_fmus, bad), fmi_calls)
    assert "component Sink: resources/Sink.fmu: no modelDescription.xml in the FMU" in err


def test_fmu_entry_outside_the_extraction_folder(tmp_path, cli, fault_fmus, fmi_calls):
    name = f"../../deburr_escape_{uuid.uuid4().hex}.so"
    bad = rezip(fault_fmus["Sink"], tmp_path / "Sink.fmu", add=[(name, b"\x7fELF")])
    err = simulate_refused(cli, tmp_path, _with_fmu(tmp_path, fault_fmus, bad), fmi_calls)
    assert f"component Sink: resources/Sink.fmu: entry {name!r} would be written outside" in err


def test_fmu_huge_when_unpacked(tmp_path, cli, fault_fmus, fmi_calls):
    bad = rezip(fault_fmus["Sink"], tmp_path / "Sink.fmu", add=[("resources/big.bin", b"0" * 16)])
    forge_size(bad, "resources/big.bin", 4 * 1024 ** 3 - 1)
    err = simulate_refused(cli, tmp_path, _with_fmu(tmp_path, fault_fmus, bad), fmi_calls)
    assert "component Sink: resources/Sink.fmu: unpacks to" in err


def test_fmu_with_a_symbolic_link(tmp_path, cli, fault_fmus, fmi_calls):
    bad = rezip(fault_fmus["Sink"], tmp_path / "Sink.fmu", links=[("resources/x.py", "/etc/hostname")])
    err = simulate_refused(cli, tmp_path, _with_fmu(tmp_path, fault_fmus, bad), fmi_calls)
    assert "entry 'resources/x.py' is a symbolic link" in err


def test_validate_reports_every_problem_of_a_bad_fmu(tmp_path, cli, fault_fmus):
    bad = rezip(fault_fmus["Sink"], tmp_path / "Sink.fmu", add=[("../evil", b"x")],
                links=[("resources/l", "/etc/passwd")])
    notzip = tmp_path / "not.fmu"
    notzip.write_text("text")
    code, out, _ = cli("validate", bad, notzip)
    assert code == 3
    assert "entry '../evil' would be written outside the extraction folder" in out
    assert "entry 'resources/l' is a symbolic link" in out
    assert f"{notzip}: not a valid FMU (not a zip archive)" in out
    assert "problem(s) found" in out


def test_validate_reports_a_bad_ssp(tmp_path, cli):
    bad = tmp_path / "bad.ssp"
    bad.write_bytes(b"PK\x03\x04 truncated")
    code, out, _ = cli("validate", bad)
    assert code == 3 and f"{bad}: not a valid SSP (not a zip archive)" in out


# ---------------------------------------------------------------- wiring
WIRING = [
    ("output_to_output", [("Src", "y", "Sink", "u"), ("Src", "y", "Sink", "y")], {"u": 1.0},
     "connection Src.y -> Sink.y: end Sink.y is an output, not an input"),
    ("input_as_start", [("Src", "y", "Sink", "u"), ("Sink", "u", "Src", "u")], {},
     "connection Sink.u -> Src.u: start Sink.u is an input, not an output"),
    ("missing_variable", [("Src", "y", "Sink", "u"), ("Src", "nope", "Sink", "u")], {"u": 1.0},
     "connection Src.nope -> Sink.u: Src has no variable 'nope'"),
    ("unknown_component", [("Src", "y", "Sink", "u"), ("Robot", "y", "Sink", "u")], {"u": 1.0},
     "connection Robot.y -> Sink.u: unknown component 'Robot'"),
    ("type_mismatch", [("Src", "count", "Sink", "u")], {"u": 1.0},
     "connection Src.count -> Sink.u: types differ (Integer -> Real)"),
    ("input_connected_twice", [("Src", "y", "Sink", "u"), ("Src", "y", "Sink", "u")], {"u": 1.0},
     "input Sink.u is connected twice"),
    ("unconnected_input", [("Src", "y", "Sink", "u")], {},
     "component Src: input 'u' is neither connected nor given a value"),
    ("binding_of_an_output", [("Src", "y", "Sink", "u")], {"u": 1.0, "y": 2.0},
     "component Src: parameter binding 'y': it is an output, not a parameter"),
    ("binding_of_nothing", [("Src", "y", "Sink", "u")], {"u": 1.0, "gain": 2.0},
     "component Src: parameter binding 'gain': no such variable"),
]


@pytest.mark.parametrize("connections,src,expect", [w[1:] for w in WIRING], ids=[w[0] for w in WIRING])
def test_bad_wiring_is_refused(tmp_path, cli, fault_fmus, fmi_calls, connections, src, expect):
    ssp = write_system(tmp_path / "wiring.ssp", fault_fmus, {"Src": src, "Sink": {}}, connections)
    err = simulate_refused(cli, tmp_path, ssp, fmi_calls)
    assert "the system is not fit to run:" in err and expect in err, err


def test_algebraic_loop_is_refused(tmp_path, cli, fault_fmus, fmi_calls):
    ssp = write_system(tmp_path / "loop.ssp", fault_fmus, {"Echo": {}, "Echo2": {}},
                       [("Echo", "z", "Echo2", "u"), ("Echo2", "z", "Echo", "u")])
    err = simulate_refused(cli, tmp_path, ssp, fmi_calls)
    assert "algebraic loop among direct-feedthrough outputs: " in err
    loop = err.split("outputs: ")[1].strip()
    assert loop.split(" -> ")[0] == loop.split(" -> ")[-1]          # a cycle
    assert {"Echo.z", "Echo2.u", "Echo2.z", "Echo.u"} <= set(loop.split(" -> "))


def test_unit_mismatch_in_the_real_system(tmp_path, cli, dist_system, fmi_calls):
    spec = S.read_ssp(dist_system / "DeburringSystem.ssp", tmp_path / "x")
    s = copy.deepcopy(spec)
    s.connections = [c for c in s.connections if c[2:] != ("Trajectory", "r_t")]
    s.connections.append(("Process", "lambda", "Trajectory", "r_t"))
    bad = S.write_ssp(s, {c.name: spec.path / c.source for c in spec.components}, tmp_path / "units.ssp")
    err = simulate_refused(cli, tmp_path, bad, fmi_calls)
    assert "connection Process.lambda -> Trajectory.r_t: units differ (N -> m)" in err


def test_scenario_parameters_of_a_component_the_system_lacks(tmp_path, cli, good_ssp):
    sc = write_scenario(tmp_path / "c.toml", "[Controller]\nlambda_d = 2.0", system=good_ssp)
    code, _, err = cli("simulate", sc, "--out", tmp_path / "o", "--quiet")
    assert code == 2 and "scenario sets parameters of unknown component 'Controller'" in err


# ---------------------------------------------------------------- Python module collisions
def test_two_fmus_whose_modules_collide_are_refused(tmp_path, cli, fault_fmus, fmi_calls):
    ssp = write_system(tmp_path / "clash.ssp", fault_fmus, {"ClashA": {"u": 1.0}, "ClashB": {}},
                       [("ClashA", "y", "ClashB", "u")])
    err = simulate_refused(cli, tmp_path, ssp, fmi_calls)
    assert ("components ClashA (ClashA.fmu) and ClashB (ClashB.fmu) both bring a Python module "
            "named 'clash' with different code: in one process the second would run the first's "
            "code") in err


def test_a_module_colliding_with_one_loaded_earlier_is_refused(tmp_path, cli, fault_fmus, chain):
    """In one process (a test run, the system FMU, a notebook), an FMU whose module
    name is taken by a different module an earlier FMU loaded is refused too."""
    a = write_system(tmp_path / "a.ssp", fault_fmus, {"ClashA": {"u": 1.0}, "Sink": {}},
                     [("ClashA", "y", "Sink", "u")])
    sc = write_scenario(tmp_path / "a.toml", system=a, stop_time=0.2)
    code, _, err = cli("simulate", sc, "--out", tmp_path / "oa", "--quiet")
    assert code == 0, err
    b = write_system(tmp_path / "b.ssp", fault_fmus, {"ClashB": {"u": 1.0}, "Sink": {}},
                     [("ClashB", "y", "Sink", "u")])
    err = simulate_refused(cli, tmp_path, b)
    assert ("component ClashB (ClashB.fmu) brings a Python module named 'clash' that differs "
            "from the one ClashA (ClashA.fmu) already loaded into this process") in err


def test_the_same_fmu_twice_is_not_a_collision(tmp_path, cli, fault_fmus):
    fmus = dict(fault_fmus, Sink2=fault_fmus["Sink"])
    ssp = write_system(tmp_path / "twice.ssp", fmus, {"Src": {"u": 1.0}, "Sink": {}, "Sink2": {}},
                       [("Src", "y", "Sink", "u"), ("Sink", "y", "Sink2", "u")])
    sc = write_scenario(tmp_path / "t.toml", system=ssp, stop_time=0.3)
    code, out, err = cli("simulate", sc, "--out", tmp_path / "o", "--quiet")
    assert code == 0, err
    assert "4 rows to t = 0.30000000000000004 s" in out or "4 rows" in out
