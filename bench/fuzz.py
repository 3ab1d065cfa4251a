"""The long run of the FMI 2.0 call-sequence fuzzer on every co-simulation FMU we ship.

    python -m bench.fuzz [--dist dist] [--sequences 1000] [--length 60] [--timeout 10]
                         [--fmus NAME ...] [--known-crashes] [--cases DIR]

Needs the FMUs built (``deburr build``). Runs ``--sequences`` seeded sequences (seeds 0..N-1,
the test suite runs the first few) on each FMU of ``dist/fmus`` and on
``dist/DeburringSystem.fmu``, each sequence in a fresh process (``tests/fuzz/fmi2fuzz.py``),
minimizes the first failing sequence of each kind into a case file (replay it with
``python tests/fuzz/fmi2fuzz.py replay FMU CASE``), prints the table of findings per FMU,
and writes ``bench/fuzz_results.json``. ``--known-crashes``: the pythonfmu FMUs also get the
calls that crash pythonfmu's C++ layer before the slave is called (counted apart, as known).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "fuzz"))

import fmi2fuzz  # noqa: E402 - after the path above

#: the co-simulation FMUs deburr build ships (dist/fmus, and the system FMU)
SHIPPED = ("Plant", "Process", "Trajectory", "Controller", "Sensors", "PlantNative",
           "ProcessNative", "TrajectoryNative", "ControllerNative", "SensorsNative",
           "DeburringSystem")


def shipped(dist: Path, names=None) -> list[Path]:
    """The FMU files of ``names`` (default :data:`SHIPPED`) that exist in ``dist``."""
    out = []
    for n in names or SHIPPED:
        for p in (dist / "fmus" / f"{n}.fmu", dist / f"{n}.fmu"):
            if p.exists():
                out.append(p)
                break
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m bench.fuzz", description=__doc__.split("\n\n")[0])
    p.add_argument("--dist", type=Path, default=ROOT / "dist", help="where the FMUs were built")
    p.add_argument("--sequences", type=int, default=1000, help="sequences per FMU")
    p.add_argument("--system-sequences", type=int, default=None,
                   help="sequences for DeburringSystem.fmu (default: a tenth of --sequences)")
    p.add_argument("--length", type=int, default=60, help="calls per sequence")
    p.add_argument("--timeout", type=float, default=10.0,
                   help="seconds a call may take before it counts as a hang")
    p.add_argument("--fmus", nargs="*", help="the FMUs to fuzz, by model name (default: all shipped)")
    p.add_argument("--known-crashes", action="store_true",
                   help="give the pythonfmu FMUs the calls known to crash pythonfmu's C++ layer too")
    p.add_argument("--cases", type=Path, default=None,
                   help="where the minimized failing sequences go (default: a temporary folder)")
    args = p.parse_args(argv)
    cases = args.cases or Path(tempfile.mkdtemp(prefix="deburr_fuzz_cases_"))
    where = Path(tempfile.mkdtemp(prefix="deburr_fuzz_"))
    reports = []
    for fmu in shipped(args.dist, args.fmus):
        n = args.sequences if fmu.stem != "DeburringSystem" else \
            (args.system_sequences or max(args.sequences // 10, 1))
        rep = fmi2fuzz.fuzz(fmi2fuzz.Target.open(fmu, where), range(n), args.length,
                            args.timeout, cases, known_crashes=True if args.known_crashes else None)
        reports.append(rep)
        print(f"{rep.fmu}: {rep.sequences} sequences, {rep.calls} calls in {rep.seconds:.1f} s",
              flush=True)
        for f, case in rep.cases:
            print(f"    {f.kind} in {f.function}: {f.detail}\n        replay: {case}")
        for k, v in sorted(rep.known.items()):
            print(f"    known (pythonfmu's C++ layer): {k}: {v}")
    print(fmi2fuzz.table(reports))
    out = ROOT / "bench" / "fuzz_results.json"
    out.write_text(json.dumps([dataclasses.asdict(r) | {"cases": [
        [dataclasses.asdict(f), str(c)] for f, c in r.cases]} for r in reports], indent=1,
        allow_nan=True))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
