"""Our FMUs in a user's own loop of ``fmpy.simulate_fmu`` calls (a parameter sweep in one
process). pythonfmu's binary is never unloaded, so each call on the .fmu file, which
extracts it afresh, keeps one more copy mapped: the slave says so once, through the FMI
logger and as a Python warning, with the way around. Extracted once and simulated from its
folder, the FMU keeps the process flat (docs/pythonfmu.md: many runs in one process).

Each loop runs in a subprocess of its own (a fresh process, nothing loaded before), with
short runs (0.01 s of simulated time) to keep the test short: 60 calls, not 1,000 (a fresh
extraction per call grows the maps by about 8 and the RSS by about 0.3 MiB per call, far past
the 10 % allowed between the 10th and the 60th call)."""
from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

from fmus.copies import MANY_COPIES

ROOT = Path(__file__).resolve().parents[2]

LOOP = textwrap.dedent("""
    import json, sys, warnings
    import fmpy
    from fmpy import simulate_fmu

    fmu, calls, reuse = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "reuse"
    target = fmpy.extract(fmu) if reuse else fmu      # the folder, or the file each time
    messages, caught, rows = [], [], []

    def logger(env, instance, status, category, message):
        messages.append([len(rows) + 1, status, message.decode()])

    def maps():
        with open("/proc/self/maps") as f:
            return sum(1 for _ in f)

    def rss_kib():
        with open("/proc/self/status") as f:
            return next(int(l.split()[1]) for l in f if l.startswith("VmRSS:"))

    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        for i in range(calls):
            simulate_fmu(target, stop_time=0.01, output_interval=0.005, logger=logger,
                         debug_logging=True)
            rows.append([maps(), rss_kib()])
        caught = [str(x.message) for x in w if issubclass(x.category, RuntimeWarning)]
    print(json.dumps({"rows": rows, "messages": messages, "warnings": caught}))
""")


def _loop(dist, calls: int, how: str) -> dict:
    p = subprocess.run([sys.executable, "-c", LOOP, str(dist / "fmus" / "Plant.fmu"), str(calls),
                        how], capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr[-2000:]
    return json.loads(p.stdout.strip().splitlines()[-1])


def test_fresh_extractions_are_reported_once_with_the_way_around(dist):
    out = _loop(dist, MANY_COPIES + 3, "file")
    maps = [m for m, _ in out["rows"]]
    # each call keeps its copy of the binary mapped: the process grows call by call
    assert all(b > a for a, b in zip(maps[1:], maps[2:])), maps
    warned = [(call, msg) for call, status, msg in out["messages"] if status == 1]
    assert len(warned) == 1, warned
    call, msg = warned[0]
    assert call == MANY_COPIES                 # the instantiation that holds that many copies
    assert f"{MANY_COPIES} copies of Plant.so are loaded in this process" in msg
    assert "fmpy.simulate_fmu(fmpy.extract('Plant.fmu'), ...)" in msg
    assert len(out["warnings"]) == 1 and out["warnings"][0] in msg


def test_one_extraction_reused_keeps_the_process_flat(dist):
    out = _loop(dist, 60, "reuse")
    (maps_10, rss_10), (maps_60, rss_60) = out["rows"][9], out["rows"][59]
    assert maps_60 <= maps_10 * 1.10, (maps_10, maps_60)
    assert rss_60 <= rss_10 * 1.10, (rss_10, rss_60)
    assert not [m for _, status, m in out["messages"] if status >= 1]
    assert out["warnings"] == []


SYSTEM_LOOP = textwrap.dedent("""
    import json, sys
    from fmpy import simulate_fmu
    from fmus.copies import loaded_copies

    copies = []
    for i in range(int(sys.argv[2])):
        simulate_fmu(sys.argv[1], stop_time=0.01, output_interval=0.005)
        copies.append([loaded_copies(m) for m in ("Plant", "Process", "Trajectory", "Controller")])
    print(json.dumps(copies))
""")


def test_the_system_fmu_loads_its_inner_fmus_once(dist_system):
    p = subprocess.run([sys.executable, "-c", SYSTEM_LOOP, str(dist_system / "DeburringSystem.fmu"),
                        "4"], capture_output=True, text=True, timeout=900, cwd=ROOT)
    assert p.returncode == 0, p.stderr[-2000:]
    assert json.loads(p.stdout.strip().splitlines()[-1]) == [[1, 1, 1, 1]] * 4
