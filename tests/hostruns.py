"""The paper scenario in every host we test, from the files `deburr build` writes: each run
once per test session (cached), its figures as docs/hosts.md states them.

A host runs a file as its users run it: our master (`run_one`, as `deburr simulate` does)
under Gauss-Seidel and under Jacobi coupling, libcosim at round(1e9/300) ns, ecos at the
SSP's own step (`orchestration/hosts/ecos.py`: its one ParameterSet by name), and
`fmpy.simulate_fmu` on the system FMU. The figures are the paper scenario's summary
(`orchestration/analysis/figures.py`) of the host's own outputs and its `[expect]` criteria; a run
that an FMU stops is a row naming the FMU, the time and the cause.

``python -m tests.hostruns DIST`` rewrites the table of docs/hosts.md from a build in DIST;
``tests/hosts/test_hosts_table.py`` checks that the table is current."""
from __future__ import annotations

import functools
import re
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from fmpy.util import read_csv

from orchestration.analysis import figures as report
from orchestration.hosts import libcosim as interop
from orchestration.scenario import expect
from orchestration.scenario.scenario import load
from orchestration.ssp import cell

ROOT = Path(__file__).resolve().parent.parent
HOSTS_MD = ROOT / "docs" / "hosts.md"
T = 1.0 / 300.0
#: libcosim counts time in whole nanoseconds: the nearest step to T it can take
LIBCOSIM_STEP = round(1e9 * T) * 1e-9

#: what the summary (report.summarize) reads, as "Component.variable"
SUMMARY_COLUMNS = [f"Process.{n}" for n in ("lambda", "f_t", "r_t", "dr_t", "b1", "in_contact")] \
    + ["Trajectory.r_td", "Plant.tip_deflection[1]", "Plant.tip_deflection[2]",
       "Controller.tau[1]", "Controller.tau[2]"]


@dataclass(frozen=True)
class Row:
    """One host and file: how it is run, and what it gave."""
    host: str
    file: str
    step: str
    figures: str      # "RMS lambda | RMS f_t | feeds | [expect]" cells, or the refusal

    def cells(self) -> list[str]:
        return [self.host, f"`{self.file}`", self.step, *self.figures.split(" | ")]


#: the table: (host, file) in the order docs/hosts.md lists them
PLAN = (
    ("deburr simulate, Gauss-Seidel", "DeburringSystem.ssp"),
    ("deburr simulate, Jacobi", "DeburringSystem.ssp"),
    ("libcosim", "DeburringSystem.ssp"),
    ("ecos", "DeburringSystem.ssp"),
    ("fmpy simulate", "DeburringSystem.fmu"),
    ("deburr simulate, Gauss-Seidel", "DeburringSystemNative.ssp"),
    ("deburr simulate, Jacobi", "DeburringSystemNative.ssp"),
    ("libcosim", "DeburringSystemNative.ssp"),
    ("ecos", "DeburringSystemNative.ssp"),
    ("deburr simulate, Gauss-Seidel", "fmi3/DeburringSystemNative.ssp"),
    ("deburr simulate, Jacobi", "fmi3/DeburringSystemNative.ssp"),
    ("ecos", "fmi3/DeburringSystemNative.ssp"),
    ("deburr simulate, Gauss-Seidel", "DeburringSystemSensed.ssp"),
    ("deburr simulate, Jacobi", "DeburringSystemSensed.ssp"),
    ("libcosim", "DeburringSystemSensed.ssp"),
    ("ecos", "DeburringSystemSensed.ssp"),
    ("deburr simulate, Gauss-Seidel", "DeburringSystemSensedNative.ssp"),
    ("deburr simulate, Jacobi", "DeburringSystemSensedNative.ssp"),
    ("libcosim", "DeburringSystemSensedNative.ssp"),
    ("ecos", "DeburringSystemSensedNative.ssp"),
)


class Refused(Exception):
    """A host's run that an FMU stopped: its words."""


def scenario():
    return load(cell.PAPER_SCENARIO)


def _ours(dist: Path, file: str, algorithm: str):
    from orchestration.simulate.run import run_one
    sc = scenario()
    with tempfile.TemporaryDirectory(prefix="deburr_hostrun_") as tmp:
        csv = Path(tmp) / "run.csv"
        try:
            run_one(sc, dist / file, csv, algorithm=algorithm)
        except Exception as exc:   # noqa: BLE001 - the MasterError's words are the row
            raise Refused(str(exc)) from None
        return read_csv(str(csv))


def _libcosim(dist: Path, file: str):
    cols = [tuple(c.split(".", 1)) for c in SUMMARY_COLUMNS]
    try:
        return interop.run_libcosim(dist / file, scenario().stop_time, LIBCOSIM_STEP, cols)
    except interop.LibcosimStepError as exc:
        raise Refused(str(exc)) from None


def _ecos(dist: Path, file: str):
    from orchestration.hosts import ecos
    try:
        return ecos.run_ecos(dist / file, scenario().stop_time)
    except ecos.EcosError as exc:
        raise Refused(str(exc)) from None


def _fmpy_system_fmu(dist: Path, file: str):
    """The system FMU through fmpy.simulate_fmu, its outputs under the components' names
    (orchestration/master/system_slave.py OUTPUTS; in_contact is the process's r_n > 0)."""
    import numpy as np
    from fmpy import simulate_fmu

    from orchestration.master.system_slave import OUTPUTS
    res = simulate_fmu(str(dist / file), stop_time=scenario().stop_time, step_size=T,
                       output_interval=T, output=list(OUTPUTS))
    cols = {"time": res["time"]}
    cols.update({f"{c}.{v}": res[name] for name, (c, v) in OUTPUTS.items()})
    cols["Process.in_contact"] = (res["r_n"] > 0.0).astype(float)
    out = np.zeros(len(res), dtype=[(n, float) for n in cols])
    for n, v in cols.items():
        out[n] = v
    return out


RUNNERS = {"deburr simulate, Gauss-Seidel": (lambda d, f: _ours(d, f, "gauss-seidel"), "T"),
           "deburr simulate, Jacobi": (lambda d, f: _ours(d, f, "jacobi"), "T"),
           "libcosim": (_libcosim, "3333333 ns"),
           "ecos": (_ecos, "T"),
           "fmpy simulate": (_fmpy_system_fmu, "T")}


def summary(res) -> dict:
    sc = scenario()
    P = sc.parameters
    return report.summarize(res, P["Controller"]["lambda_d"], P["Trajectory"]["f_td"],
                            P["Trajectory"]["b3"], **sc.summary)


def failed_expectations(res) -> list[str]:
    """The paper scenario's [expect] criteria of the full run that ``res`` does not meet."""
    sc = scenario()
    outcomes = expect.check(sc, {"full": {**summary(res), "status": "ok"}})
    assert len(outcomes) == len(sc.expect["full"]) == 6, [o.text() for o in outcomes]
    return [o.text() for o in outcomes if not o.ok]


def _refusal(message: str) -> str:
    """The FMU, the time and the cause of a refused run, from the host's message: "stopped
    by Sensors at t = 0.003333 s: a Jacobi-type host" (the cause: the FMU's own words in
    brackets, else its first clause)."""
    m = re.search(r"(\w+) '[^']*' failed at t = ([0-9.e+-]+) s: \w+: ([^:;,(]*)(?:.*?\((a [^)]*)\))?",
                  message)
    if m is None:
        return "stopped: " + message.splitlines()[0][:120]
    cause = m.group(4) or m.group(3).strip()
    return f"stopped by {m.group(1)} at t = {float(m.group(2)):.4g} s: {cause}"


def figures(res) -> str:
    s = summary(res)
    feeds = " / ".join(f"{100 * x['feed_error_rel']:+.1f}" for x in s["sections"])
    failed = failed_expectations(res)
    return (f"{100 * s['rms_lambda_error_rel']:.2f} % | {100 * s['rms_f_t_error_rel']:.2f} % | "
            f"{feeds} % | " + ("all met" if not failed else f"{len(failed)} not met"))


@functools.cache
def run(dist: Path, host: str, file: str):
    """The host's result of the file (cached per session), or the Refused it raised."""
    runner, _ = RUNNERS[host]
    try:
        return runner(dist, file)
    except Refused as exc:
        return exc


def row(dist: Path, host: str, file: str) -> Row:
    res = run(dist, host, file)
    step = RUNNERS[host][1]
    if isinstance(res, Refused):
        return Row(host, file, step, f"{_refusal(str(res))} | | | refused")
    return Row(host, file, step, figures(res))


HEADER = ("| host | file | step | RMS(lambda - lambda_d) | RMS(f_t - f_td) | feed error "
          "b1 = 20 / 40 / 80 N s/m | the scenario's [expect] |\n"
          "|---|---|---|---|---|---|---|\n")


def table(dist: Path) -> str:
    return HEADER + "".join("| " + " | ".join(row(dist, h, f).cells()) + " |\n"
                            for h, f in PLAN)


def documented_table() -> str:
    """The table as docs/hosts.md has it (from its header to the first line not a row)."""
    text = HOSTS_MD.read_text()
    i = text.index(HEADER)
    lines = text[i:].split("\n")
    n = 0
    while n < len(lines) and lines[n].startswith("|"):
        n += 1
    return "\n".join(lines[:n]) + "\n"


if __name__ == "__main__":
    dist = Path(sys.argv[1] if len(sys.argv) > 1 else "dist").resolve()
    text = HOSTS_MD.read_text()
    HOSTS_MD.write_text(text.replace(documented_table(), table(dist)))
