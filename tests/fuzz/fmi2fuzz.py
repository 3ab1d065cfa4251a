"""The FMI 2.0 call-sequence fuzzer: seeded sequences (fmi2gen), each run in a fresh process,
judged against the standard (fmi2table), a failing one minimized to a replayable call list.

    python tests/fuzz/fmi2fuzz.py run FMU... [--seeds 0:200] [--length 60] [--timeout 10]
    python tests/fuzz/fmi2fuzz.py replay FMU CASE.json

``run`` prints one line per finding with the minimized calls written to a case file, and a
table per FMU (sequences, crashes, hangs, illegal calls accepted, bad arguments accepted,
errors without a message, ...); ``replay`` runs a case file's calls and prints each call
with its status and messages.

Each sequence runs in a child forked from this process (a fresh FMU binary state: this
process never calls the FMU), which reports every call's record through a pipe before the
next one, so that a crash or a hang is pinned to the call it happened in. The child ends
with ``os._exit``: the process teardown is not what is tested here. A pythonfmu FMU's own
package and numpy, scipy are imported before the fork (a Python host has them loaded), so
that a child spends its time in the calls.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import select
import signal
import sys
import tempfile
import time
import zipfile
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")    # no BLAS threads across fork()
os.environ.setdefault("OMP_NUM_THREADS", "1")

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from fmi2api import Executor  # noqa: E402
from fmi2gen import sequence  # noqa: E402
from fmi2table import KINDS, Finding, Judge, Model  # noqa: E402


@dataclasses.dataclass
class Target:
    """An FMU extracted once for all its sequences."""
    path: Path
    folder: Path
    model: Model

    @classmethod
    def open(cls, fmu: Path, where: Path | None = None) -> "Target":
        """``fmu`` extracted into ``where`` (a folder holding an extracted FMU: itself)."""
        fmu = Path(fmu)
        if fmu.is_dir():
            return cls(fmu, fmu, Model.read(fmu))
        folder = Path(where or tempfile.mkdtemp(prefix="fmi2fuzz_")) / fmu.stem
        if not folder.exists():
            with zipfile.ZipFile(fmu) as z:
                z.extractall(folder)
        return cls(fmu, folder, Model.read(folder))

    @property
    def library(self) -> Path:
        return self.folder / "binaries" / "linux64" / f"{self.model.name}.so"

    def preload(self):
        """What a Python host has loaded before it instantiates a pythonfmu FMU: numpy,
        scipy, and the FMU's own package (imported from its resources, as pythonfmu does)."""
        if not self.model.pythonfmu:
            return
        import importlib

        import numpy  # noqa: F401
        import scipy  # noqa: F401
        resources = self.folder / "resources"
        if str(resources) not in sys.path:
            sys.path.insert(0, str(resources))
        script = (resources / (resources / "slavemodule.txt").read_text().strip()).with_suffix(".py")
        for line in script.read_text().splitlines():
            if line.startswith("from ") and " import " in line:
                importlib.import_module(line.split()[1])     # the slave's module


@dataclasses.dataclass
class Outcome:
    records: list           # one per call run to its end
    end: str                # "ok", "crash: SIGSEGV", "exit 1", "hang"
    stderr: str
    seconds: float


def _child(target: Target, calls: list, fd: int):
    """Run ``calls`` and report each record as a JSON line on ``fd`` (a line "begin" first,
    so that the parent knows which call a crash happened in)."""
    ex = Executor(target.library, target.model.guid, target.folder / "resources",
                  target.model.name)
    out = os.fdopen(fd, "w", buffering=1)
    for name, a in calls:
        out.write("begin\n")
        rec = ex.call(name, a)
        rec["messages"] = ex.messages
        out.write(json.dumps(rec, allow_nan=True) + "\n")
    out.flush()


def run_calls(target: Target, calls: list, timeout: float = 10.0, env: dict | None = None) -> Outcome:
    """``calls`` in a fresh child process; the records of the calls it finished and how it
    ended. ``timeout``: seconds without a finished call before the child is killed (a hang)."""
    r, w = os.pipe()
    err = tempfile.TemporaryFile()
    t0 = time.monotonic()
    pid = os.fork()
    if pid == 0:                                    # the child
        try:
            os.close(r)
            os.dup2(err.fileno(), 2)
            if env:
                os.environ.update(env)
            _child(target, calls, w)
            code = 0
        except BaseException as exc:                # noqa: BLE001 - reported as the exit status
            print(f"fmi2fuzz child: {type(exc).__name__}: {exc}", file=sys.stderr)
            code = 70
        os._exit(code)
    os.close(w)
    records, buf, end = [], b"", "ok"
    deadline = time.monotonic() + timeout
    with os.fdopen(r, "rb", buffering=0) as pipe:
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                os.kill(pid, signal.SIGKILL)
                end = "hang"
                break
            ready, _, _ = select.select([pipe], [], [], left)
            if not ready:
                continue
            chunk = pipe.read(65536)
            if not chunk:
                break
            buf += chunk
            *lines, buf = buf.split(b"\n")
            for line in lines:
                if line == b"begin":
                    continue
                records.append(json.loads(line))
                deadline = time.monotonic() + timeout
    _, status = os.waitpid(pid, 0)
    if end != "hang":
        if os.WIFSIGNALED(status):
            end = f"crash: {signal.Signals(os.WTERMSIG(status)).name}"
        elif os.WEXITSTATUS(status) != 0:
            end = f"crash: exit status {os.WEXITSTATUS(status)}"
    err.seek(0)
    stderr = err.read().decode("utf-8", "replace")
    err.close()
    return Outcome(records, end, stderr, time.monotonic() - t0)


def judge(target: Target, calls: list, outcome: Outcome) -> Judge:
    """The judge of a sequence's outcome (its findings, its calls by category)."""
    j = Judge(target.model)
    for i, (name, a) in enumerate(calls):
        cat = j.classify(name, a)
        if i < len(outcome.records):
            j.step(i, name, a, outcome.records[i], cat)
        else:
            if outcome.end != "ok":
                how = outcome.end
                if "ERROR: AddressSanitizer" in outcome.stderr or "runtime error:" in outcome.stderr:
                    how += " (sanitizer: " + _sanitizer_line(outcome.stderr) + ")"
                j.crashed(i, name, a, how, cat)
            break
    if outcome.end == "ok" and ("ERROR: AddressSanitizer" in outcome.stderr
                                or "runtime error:" in outcome.stderr):
        j.findings.append(Finding("crash", len(calls), "(sanitizer)", _sanitizer_line(outcome.stderr)))
    return j


def _sanitizer_line(text: str) -> str:
    for line in text.splitlines():
        if "ERROR: AddressSanitizer" in line or "runtime error:" in line:
            return line.strip()[:200]
    return ""


def minimize(target: Target, calls: list, signature: tuple, timeout: float,
             budget: int = 80, env: dict | None = None) -> list:
    """The shortest sub-list of ``calls`` found (by removing chunks, then single calls,
    within ``budget`` runs) whose run still gives a finding of ``signature`` (kind,
    function)."""
    def fails(cs):
        j = judge(target, cs, run_calls(target, cs, timeout, env))
        return any(f.signature() == signature for f in j.findings)

    # the calls after the first finding of the signature are not needed
    j = judge(target, calls, run_calls(target, calls, timeout, env))
    first = [f.index for f in j.findings if f.signature() == signature]
    if first:
        calls = calls[:first[0] + 1]
    runs = 1
    chunk = max(len(calls) // 2, 1)
    while chunk >= 1 and runs < budget:
        i, changed = 0, False
        while i < len(calls) and runs < budget:
            trial = calls[:i] + calls[i + chunk:]
            runs += 1
            if trial and fails(trial):
                calls, changed = trial, True
            else:
                i += chunk
        if not changed:
            chunk //= 2
    return calls


@dataclasses.dataclass
class Report:
    """What a run of sequences found on one FMU."""
    fmu: str
    sequences: int = 0
    calls: int = 0
    seconds: float = 0.0
    findings: dict = dataclasses.field(default_factory=dict)      # kind -> count
    known: dict = dataclasses.field(default_factory=dict)         # pythonfmu's own answers
    categories: dict = dataclasses.field(default_factory=dict)
    cases: list = dataclasses.field(default_factory=list)         # (finding, case file)

    def row(self) -> dict:
        out = {"sequences": self.sequences, "calls": self.calls}
        for k in KINDS:
            out[k] = self.findings.get(k, 0)
        return out


def fuzz(target: Target, seeds, length: int = 60, timeout: float = 10.0, cases: Path | None = None,
         minimize_budget: int = 80, env: dict | None = None, max_cases: int = 12,
         known_crashes: bool | None = None) -> Report:
    """Run the sequences of ``seeds`` on ``target``; minimize the first finding of each new
    signature (up to ``max_cases``) into a case file in ``cases``. ``known_crashes``: as
    fmi2gen.sequence."""
    target.preload()
    rep = Report(target.model.name)
    seen: set = set()
    t0 = time.monotonic()
    for seed in seeds:
        calls = sequence(target.model, seed, length, known_crashes=known_crashes)
        out = run_calls(target, calls, timeout, env)
        j = judge(target, calls, out)
        rep.sequences += 1
        rep.calls += len(out.records)
        for k, n in j.counts.items():
            rep.categories[k] = rep.categories.get(k, 0) + n
        for k, n in j.known.items():
            rep.known[k] = rep.known.get(k, 0) + n
        for f in j.findings:
            rep.findings[f.kind] = rep.findings.get(f.kind, 0) + 1
            sig = f.signature()
            if sig in seen or cases is None or len(rep.cases) >= max_cases:
                continue
            seen.add(sig)
            small = minimize(target, calls, sig, timeout, minimize_budget, env)
            case = cases / f"{target.model.name}_{f.kind.replace(' ', '_')}_{f.function}_{seed}.json"
            case.parent.mkdir(parents=True, exist_ok=True)
            case.write_text(json.dumps({"fmu": target.model.name, "seed": seed,
                                        "finding": dataclasses.asdict(f), "calls": small},
                                       allow_nan=True, indent=1))
            rep.cases.append((f, case))
    rep.seconds = time.monotonic() - t0
    return rep


def replay(target: Target, calls: list, timeout: float = 10.0, env: dict | None = None) -> str:
    """The calls with what each returned and logged, and the findings, as text."""
    target.preload()
    out = run_calls(target, calls, timeout, env)
    j = judge(target, calls, out)
    lines = []
    for i, (name, a) in enumerate(calls):
        if i < len(out.records):
            rec = out.records[i]
            lines.append(f"{i:3d} {name}({json.dumps(a, allow_nan=True)}) -> "
                         f"{rec.get('status', rec.get('skipped', rec.get('result')))}")
            lines += [f"      [{s}] {t}" for s, _, t in rec.get("messages", [])]
        else:
            lines.append(f"{i:3d} {name}({json.dumps(a, allow_nan=True)}) -> {out.end}")
            break
    lines += [f"finding: {f.kind} at call {f.index} ({f.function}): {f.detail}" for f in j.findings]
    if out.stderr.strip():
        lines.append("stderr:\n" + out.stderr.strip()[-3000:])
    return "\n".join(lines)


def table(reports: list[Report]) -> str:
    """The reports side by side: a row per kind of finding, a column per FMU."""
    names = [r.fmu for r in reports]
    rows = [("sequences", [r.sequences for r in reports]), ("calls", [r.calls for r in reports])]
    rows += [(k, [r.findings.get(k, 0) for r in reports]) for k in KINDS]
    w = max(len(k) for k, _ in rows)
    cols = [max(len(n), 6) for n in names]
    out = [" " * w + " | " + " | ".join(n.rjust(c) for n, c in zip(names, cols))]
    out.append("-" * len(out[0]))
    for k, vals in rows:
        out.append(k.ljust(w) + " | " + " | ".join(str(v).rjust(c) for v, c in zip(vals, cols)))
    return "\n".join(out)


def _seeds(text: str) -> range:
    a, _, b = text.partition(":")
    return range(int(a), int(b)) if b else range(int(a), int(a) + 1)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python tests/fuzz/fmi2fuzz.py", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run seeded sequences on FMUs and report")
    r.add_argument("fmus", nargs="+", type=Path, help="the FMU files (or extracted FMUs)")
    r.add_argument("--seeds", default="0:100", help="the seeds A:B (B excluded)")
    r.add_argument("--length", type=int, default=60, help="calls per sequence")
    r.add_argument("--timeout", type=float, default=10.0, help="seconds a call may take")
    r.add_argument("--cases", type=Path, default=Path("fuzz_cases"),
                   help="where the minimized failing sequences are written")
    r.add_argument("--json", type=Path, help="write the reports as JSON here")
    q = sub.add_parser("replay", help="run the calls of a case file and print them")
    q.add_argument("fmu", type=Path)
    q.add_argument("case", type=Path)
    q.add_argument("--timeout", type=float, default=10.0, help="seconds a call may take")
    args = p.parse_args(argv)
    where = Path(tempfile.mkdtemp(prefix="fmi2fuzz_"))
    if args.cmd == "replay":
        calls = json.loads(args.case.read_text())["calls"]
        print(replay(Target.open(args.fmu, where), calls, args.timeout))
        return 0
    reports = []
    for fmu in args.fmus:
        rep = fuzz(Target.open(fmu, where), _seeds(args.seeds), args.length, args.timeout,
                   args.cases)
        reports.append(rep)
        for f, case in rep.cases:
            print(f"{rep.fmu}: {f.kind} in {f.function}: {f.detail}\n    replay: {case}")
        print(f"{rep.fmu}: {rep.sequences} sequences in {rep.seconds:.1f} s", flush=True)
    print(table(reports))
    if args.json:
        args.json.write_text(json.dumps([dataclasses.asdict(r) | {"cases": [
            [dataclasses.asdict(f), str(c)] for f, c in r.cases]} for r in reports], indent=1,
            allow_nan=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
