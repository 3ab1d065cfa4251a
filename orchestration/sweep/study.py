"""Study files (TOML): a base scenario and the parameters a parameter study varies.

::

    name = "gains"                         # optional, default: the file stem
    description = "..."
    scenario = "../paper_simulation.toml"  # the base scenario, relative to this file
    stop_time = 3.0                        # s, optional: overrides the scenario's
    figures = ["rms_lambda_error", "tool_left_edge"]   # columns of study.csv
    keep_csv = false                       # keep each case's CSV (default: summary only)
    case_timeout = 600.0                   # s of wall time per case (its process is stopped)
    step_timeout = 60.0                    # s per macro step (default: the scenario's, else 60)

    [grid]                                 # cartesian product of the lists
    "Controller.K_p" = [50, 100, 200, 400]
    [zip]                                  # lists of equal length, varied together
    "Process.L" = [0.849, 0.851]
    "Controller.L" = [0.849, 0.851]
    [random]                               # n draws (numpy's default_rng(seed))
    n = 100
    seed = 1
    "Process.k_e" = {dist = "uniform", low = 1.0e4, high = 4.0e4}
    "Process.b3" = {dist = "normal", mean = 0.1, std = 0.01}
    "Controller.fast_enabled" = {dist = "choice", values = [0, 1]}

The cases are the product of the grid, the zip rows and the random draws (each draw is
combined with every grid point, so that grid points are compared on the same draws).
Keys are ``Component.parameter`` as for ``deburr simulate --set``; the values are checked
(type, unit, range) by the scenario checks of :mod:`orchestration.scenario.scenario`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from ..scenario import expect as _expect
from ..scenario.scenario import ScenarioError, read_toml

TOP_KEYS = {"name", "description", "scenario", "stop_time", "figures", "keep_csv",
            "case_timeout", "step_timeout", "grid", "zip", "random"}
DISTRIBUTIONS = {"uniform": ("low", "high"), "normal": ("mean", "std"), "choice": ("values",)}
#: figures a study may collect: name -> (SI unit, meaning); those of
#: orchestration/analysis/figures.py's summary as the scenario's criteria name them
#: (orchestration/scenario/expect.py), and the derived scalars of
#: :func:`orchestration.sweep.results.figures`. The plots take their units from here.
FIGURES = {
    **{k: _expect.FIGURES[k] for k in (
        "rms_lambda_error", "rms_lambda_error_rel", "rms_f_t_error", "rms_f_t_error_rel",
        "rms_r_t_error", "rms_tip_deflection", "rms_tip_vibration",
        "rms_tip_vibration_whole_run", "tool_left_edge")},
    "feed_error_rel_max": ("1", "max over the burr sections of |relative feed error|"),
    "max_abs_tau_1": ("N.m", "largest |joint torque 1| after t_from"),
    "max_abs_tau_2": ("N.m", "largest |joint torque 2| after t_from"),
}
DEFAULT_FIGURES = ("rms_lambda_error", "rms_f_t_error", "feed_error_rel_max", "tool_left_edge")
DEFAULT_CASE_TIMEOUT = 600.0


class StudyError(ScenarioError):
    """The study file is not usable; the message names the file and the key."""


@dataclass
class Distribution:
    kind: str                       # "uniform", "normal" or "choice"
    low: float = 0.0
    high: float = 0.0
    mean: float = 0.0
    std: float = 0.0
    values: list = field(default_factory=list)


@dataclass
class Study:
    name: str
    path: Path
    scenario: Path                  # the base scenario file
    description: str = ""
    stop_time: float | None = None
    figures: tuple[str, ...] = DEFAULT_FIGURES
    keep_csv: bool = False
    case_timeout: float = DEFAULT_CASE_TIMEOUT
    step_timeout: float | None = None
    grid: dict[str, list] = field(default_factory=dict)
    zip: dict[str, list] = field(default_factory=dict)
    random: dict[str, Distribution] = field(default_factory=dict)
    n_random: int = 0
    seed: int = 0

    @property
    def keys(self) -> list[str]:
        """Every varied key, in file order: grid, zip, random."""
        return list(self.grid) + list(self.zip) + list(self.random)


def _number(where: str, v, positive: bool = False) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise StudyError(f"{where} = {v!r}: expected a finite number")
    if positive and not v > 0:
        raise StudyError(f"{where} = {v!r}: must be > 0")
    return float(v)


def _values(where: str, v) -> list:
    if not isinstance(v, list):
        raise StudyError(f"{where} = {v!r}: expected a list of values")
    if not v:
        raise StudyError(f"{where} is an empty list: nothing to vary")
    for x in v:
        if isinstance(x, (dict, list)):
            raise StudyError(f"{where}: value {x!r} is not a number or a string")
    return list(v)


def _key(where: str, k: str) -> str:
    if k.count(".") < 1 or not all(k.split(".", 1)):
        raise StudyError(f"{where}: key {k!r} is not Component.parameter")
    return k


def _distribution(where: str, spec) -> Distribution:
    if not isinstance(spec, dict) or "dist" not in spec:
        raise StudyError(f"{where}: expected {{dist = \"uniform\"|\"normal\"|\"choice\", ...}}, "
                         f"got {spec!r}")
    kind = spec["dist"]
    if kind not in DISTRIBUTIONS:
        raise StudyError(f"{where}: unknown distribution {kind!r}; known: {sorted(DISTRIBUTIONS)}")
    need = DISTRIBUTIONS[kind]
    missing = [p for p in need if p not in spec]
    extra = sorted(set(spec) - set(need) - {"dist"})
    if missing:
        raise StudyError(f"{where}: a {kind} distribution needs {', '.join(need)}; "
                         f"missing {', '.join(missing)}")
    if extra:
        raise StudyError(f"{where}: unknown key(s) {extra} for a {kind} distribution "
                         f"(it takes {', '.join(need)})")
    if kind == "choice":
        return Distribution(kind, values=_values(f"{where} values", spec["values"]))
    a, b = (_number(f"{where} {p}", spec[p]) for p in need)
    if kind == "uniform" and not b > a:
        raise StudyError(f"{where}: uniform high = {b!r} must be > low = {a!r}")
    if kind == "normal" and not b > 0:
        raise StudyError(f"{where}: normal std = {b!r} must be > 0")
    return Distribution(kind, low=a, high=b) if kind == "uniform" else \
        Distribution(kind, mean=a, std=b)


def parse(data: dict, path: Path) -> Study:
    """Check a study file's table (every key, before anything runs)."""
    unknown = sorted(set(data) - TOP_KEYS)
    if unknown:
        raise StudyError(f"{path}: unknown key(s) {unknown}; known: {sorted(TOP_KEYS)}")
    if "scenario" not in data:
        raise StudyError(f"{path}: no `scenario = \"...\"` (the base scenario file)")
    if not isinstance(data["scenario"], str):
        raise StudyError(f"{path}: scenario = {data['scenario']!r}: expected a file name")
    st = Study(name=path.stem, path=path, scenario=(path.parent / data["scenario"]))
    for k in ("name", "description"):
        if k in data:
            if not isinstance(data[k], str):
                raise StudyError(f"{path}: {k} = {data[k]!r}: expected a string")
            setattr(st, k, data[k])
    if "stop_time" in data:
        st.stop_time = _number(f"{path}: stop_time", data["stop_time"], positive=True)
    if "case_timeout" in data:
        st.case_timeout = _number(f"{path}: case_timeout", data["case_timeout"], positive=True)
    if "step_timeout" in data:
        st.step_timeout = _number(f"{path}: step_timeout", data["step_timeout"])
        if st.step_timeout < 0:
            raise StudyError(f"{path}: step_timeout = {st.step_timeout!r}: must be >= 0 (0: none)")
    if "keep_csv" in data:
        if not isinstance(data["keep_csv"], bool):
            raise StudyError(f"{path}: keep_csv = {data['keep_csv']!r}: expected true or false")
        st.keep_csv = data["keep_csv"]
    if "figures" in data:
        figs = data["figures"]
        if not isinstance(figs, list) or not figs or not all(isinstance(f, str) for f in figs):
            raise StudyError(f"{path}: figures = {figs!r}: expected a list of figure names")
        bad = [f for f in figs if f not in FIGURES]
        if bad:
            raise StudyError(f"{path}: figures: unknown figure(s) {bad}; known: {list(FIGURES)}")
        st.figures = tuple(figs)
    for section in ("grid", "zip", "random"):
        if section in data and not isinstance(data[section], dict):
            raise StudyError(f"{path}: [{section}] must be a table")
    for k, v in data.get("grid", {}).items():
        st.grid[_key(f"{path}: [grid]", k)] = _values(f"{path}: [grid] {k!r}", v)
    for k, v in data.get("zip", {}).items():
        st.zip[_key(f"{path}: [zip]", k)] = _values(f"{path}: [zip] {k!r}", v)
    lengths = {k: len(v) for k, v in st.zip.items()}
    if len(set(lengths.values())) > 1:
        raise StudyError(f"{path}: [zip] lists must have equal lengths, got {lengths}")
    rnd = dict(data.get("random", {}))
    if rnd:
        n, seed = rnd.pop("n", None), rnd.pop("seed", 0)
        if n is None:
            raise StudyError(f"{path}: [random] needs n (the number of draws)")
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise StudyError(f"{path}: [random] n = {n!r}: must be an integer >= 1")
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise StudyError(f"{path}: [random] seed = {seed!r}: must be an integer >= 0")
        st.n_random, st.seed = n, seed
        for k, spec in rnd.items():
            st.random[_key(f"{path}: [random]", k)] = _distribution(f"{path}: [random] {k!r}", spec)
        if not st.random:
            raise StudyError(f"{path}: [random] varies no key")
    seen: dict[str, str] = {}
    for section in ("grid", "zip", "random"):
        for k in getattr(st, section):
            if k in seen:
                raise StudyError(f"{path}: {k!r} is varied in both [{seen[k]}] and [{section}]")
            seen[k] = section
    if not seen:
        raise StudyError(f"{path}: nothing varies: give a [grid], [zip] or [random] table")
    return st


def load(path: Path) -> Study:
    """Read and check a study file (the cases are checked by :mod:`.cases`)."""
    path = Path(path)
    return parse(read_toml(path, "study file", StudyError), path)
