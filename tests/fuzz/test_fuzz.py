"""Every co-simulation FMU we ship (the Python FMUs, the native twins, the system FMU) under
the FMI 2.0 call-sequence fuzzer (fmi2fuzz.py): seeded sequences of legal and illegal
calls over the whole co-simulation API, each in a fresh process, judged against the
standard's state table (fmi2table.py). Not one finding: no crash, no hang, no illegal call
or bad argument accepted, no error without a message, no NaN output with fmi2OK, no step
taken from an input that is not finite, no allowed call refused. A failure shows the
minimized call list and the command that replays it.

A bounded number of sequences per FMU here (a pythonfmu FMU's sequence costs more than a
native one's); ``python -m bench.fuzz`` runs a thousand per FMU. The known answers of
pythonfmu's own C++ layer (fmi2table.PYTHONFMU_OWN) are counted apart and listed in
docs/pythonfmu.md."""
from __future__ import annotations

import json
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
#: sequences per FMU: a native FMU's take milliseconds, a pythonfmu FMU's a tenth of a
#: second or more, the system FMU's (its master and four FMUs) a second or more
SEQUENCES = {"native": 40, "python": 8, "system": 2}


def co_simulation_fmus(dist: Path) -> list[Path]:
    """The co-simulation FMUs in ``dist/fmus`` and the system FMU (Model Exchange only
    FMUs left out: the fuzzer drives the co-simulation API)."""
    out = []
    for fmu in sorted((dist / "fmus").glob("*.fmu")) + [dist / "DeburringSystem.fmu"]:
        if fmu.exists():
            with zipfile.ZipFile(fmu) as z:
                if ET.fromstring(z.read("modelDescription.xml")).find("CoSimulation") is not None:
                    out.append(fmu)
    return out


def kind(fmu: Path) -> str:
    if fmu.stem == "DeburringSystem":
        return "system"
    with zipfile.ZipFile(fmu) as z:
        tool = ET.fromstring(z.read("modelDescription.xml")).get("generationTool", "")
    return "python" if tool.startswith("PythonFMU") else "native"


def fuzz(fmu: Path, seeds: int, out: Path, env=None, timeout: float = 10.0) -> dict:
    """Run the fuzzer on ``fmu`` (a file or an extracted folder) in a process of its own;
    its report (fmi2fuzz.Report as a dict)."""
    js = out / f"{fmu.stem}.json"
    cmd = [sys.executable, str(HERE / "fmi2fuzz.py"), "run", str(fmu), "--seeds", f"0:{seeds}",
           "--timeout", repr(timeout), "--cases", str(out / "cases"), "--json", str(js)]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=900)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-4000:]
    return json.loads(js.read_text())[0]


def explain(report: dict, fmu: Path) -> str:
    """The findings of a report with the minimized call list of each and its replay
    command."""
    lines = [f"{report['fmu']}: {report['findings']}"]
    for finding, case in report["cases"]:
        calls = json.loads(Path(case).read_text())["calls"]
        lines.append(f"{finding['kind']} in {finding['function']}: {finding['detail']}")
        lines += [f"    {json.dumps(c)}" for c in calls]
        lines.append(f"    replay: python tests/fuzz/fmi2fuzz.py replay {fmu} {case}")
    return "\n".join(lines)


@pytest.fixture(scope="session")
def shipped(dist_system) -> list[Path]:
    return co_simulation_fmus(dist_system)


#: one test per co-simulation FMU the build ships (one not built yet is skipped)
NAMES = ["Plant", "Process", "Trajectory", "Controller", "Sensors", "PlantNative",
         "ProcessNative", "TrajectoryNative", "ControllerNative", "SensorsNative",
         "DeburringSystem"]


@pytest.mark.parametrize("name", NAMES)
def test_no_call_sequence_breaks_the_fmu(shipped, name, tmp_path):
    fmu = next((f for f in shipped if f.stem == name), None)
    if fmu is None:
        pytest.skip(f"{name}.fmu was not built")
    report = fuzz(fmu, SEQUENCES[kind(fmu)], tmp_path)
    assert report["sequences"] == SEQUENCES[kind(fmu)] and report["calls"] > 0
    assert not report["findings"], explain(report, fmu)


def test_every_shipped_fmu_is_fuzzed(shipped):
    """Every co-simulation FMU the build makes is in :data:`NAMES` (a new one is fuzzed
    once it is added there)."""
    assert {f.stem for f in shipped} <= set(NAMES)
