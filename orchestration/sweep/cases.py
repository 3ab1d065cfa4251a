"""A study's cases: the expansion of its grid, zip and random tables, each case checked as
``deburr simulate --set`` checks its values (the scenario's checks, then those against the
FMUs the case runs: :func:`check_fmus`), and each case's id: a hash of its full settings
(the scenario as loaded with the case's values), of the system file's contents and of each
swapped FMU's, so that a case already computed is recognised whatever its place in the
study."""
from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
from dataclasses import dataclass

import tempfile
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..jsonsafe import jsonsafe
from ..scenario import scenario as scen
from ..scenario.scenario import Scenario, ScenarioError
from ..scenario.swaps import ComponentError
from ..ssp.archive import content_hash
from .study import Study, StudyError


@dataclass
class Case:
    id: str                         # 12 hex digits of :func:`settings_hash`
    index: int                      # place in the study (0-based)
    values: dict                    # varied key -> value
    scenario: Scenario              # the base scenario with the case's values


def set_items(values: dict) -> list[str]:
    """The case's values as ``--set`` arguments (``Component.parameter=value``), written
    so that they read back as the same number (``repr`` of a float round-trips)."""
    out = []
    for k, v in values.items():
        text = json.dumps(v) if isinstance(v, str) else repr(v)
        out.append(f"{k}={text}")
    return out


def _draws(st: Study) -> list[dict]:
    if not st.random:
        return [{}]
    rng = np.random.default_rng(st.seed)
    cols = {}
    for k, d in st.random.items():
        if d.kind == "uniform":
            cols[k] = [float(x) for x in rng.uniform(d.low, d.high, st.n_random)]
        elif d.kind == "normal":
            cols[k] = [float(x) for x in rng.normal(d.mean, d.std, st.n_random)]
        else:
            idx = rng.integers(0, len(d.values), st.n_random)
            cols[k] = [d.values[int(i)] for i in idx]
    return [{k: cols[k][i] for k in cols} for i in range(st.n_random)]


def combinations(st: Study) -> list[dict]:
    """Every case's varied values: grid product x zip rows x random draws."""
    grid = [dict(zip(st.grid, vals)) for vals in itertools.product(*st.grid.values())]
    n_zip = len(next(iter(st.zip.values()))) if st.zip else 1
    zips = [{k: v[i] for k, v in st.zip.items()} for i in range(n_zip)]
    return [{**g, **z, **r} for g in grid for z in zips for r in _draws(st)]


def settings(sc: Scenario) -> dict:
    """What a case computes from: every setting of the loaded scenario but its name, file,
    description and ablations (a case runs the scenario alone), as JSON (a swapped FMU's
    path as a string, a solver under ``"<role>=<path>"``)."""
    d = dataclasses.asdict(sc)
    for k in ("name", "path", "description", "ablations"):
        d.pop(k)
    d["solvers"] = {f"{r}={p}": dataclasses.asdict(s) for (r, p), s in sc.solvers.items()}
    return jsonsafe(d)


def settings_hash(sc: Scenario, system_hash: str, fmus: dict[str, str] | None = None) -> str:
    """The hash of a case's :func:`settings`, of its system file's hash and of ``fmus``
    (each swapped FMU's path -> its content hash; none: the hash of a study without)."""
    data = {"settings": settings(sc), "system": system_hash}
    if fmus:
        data["fmus"] = fmus
    blob = json.dumps(data, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()


def load_base(st: Study, use: dict[str, Path] | None = None) -> Scenario:
    """The study's base scenario as ``deburr simulate --use`` loads it (``use``: role ->
    another FMU file)."""
    if not st.scenario.is_file():
        raise StudyError(f"{st.path}: scenario = {st.scenario}: no such file")
    try:
        return scen.load(st.scenario, use=use)
    except (ScenarioError, ComponentError) as exc:
        raise StudyError(f"{st.path}: base scenario: {exc}") from None


def expand(st: Study, system_hash: str, use: dict[str, Path] | None = None,
           strict: bool = False) -> list[Case]:
    """The study's cases, each loaded and checked like ``deburr simulate --set`` (with
    ``--use``, ``--strict``: ``use``, ``strict``); the first bad value is refused with a
    message naming the study file, the key and the value."""
    base = load_base(st, use)
    records = scen.value_records(base)
    fmus = {str(p): content_hash(p) for p in base.components.values()}
    section = {k: s for s in ("grid", "zip", "random") for k in getattr(st, s)}
    checked: set = set()
    cases, ids = [], {}
    for i, values in enumerate(combinations(st)):
        for k, v in values.items():      # each key and value once, with a message naming it
            if (k, repr(v)) in checked:
                continue
            try:
                scen.parse_overrides([(k, v)], records=records, where=f"[{section[k]}]")
            except ScenarioError as exc:
                raise StudyError(f"{st.path}: {exc}") from None
            checked.add((k, repr(v)))
        try:
            sc = scen.load(st.scenario, overrides=set_items(values), use=use)
        except (ScenarioError, ComponentError) as exc:
            raise StudyError(f"{st.path}: case {i} ({', '.join(set_items(values))}): {exc}") from None
        sc.ablations = {}
        sc.strict = strict
        if st.stop_time is not None:
            sc.stop_time = st.stop_time
        if st.step_timeout is not None:
            sc.step_timeout = st.step_timeout
        h = settings_hash(sc, system_hash, fmus)[:12]
        if h in ids:
            raise StudyError(f"{st.path}: cases {ids[h]} and {i} have the same settings "
                             f"({', '.join(set_items(values))})")
        ids[h] = i
        cases.append(Case(id=h, index=i, values=values, scenario=sc))
    return cases


def check_fmus(st: Study, cases: list[Case], ssp: Path) -> None:
    """Every case's values checked against the FMUs it runs (those of the system file
    ``ssp``, a swapped one in its role) by ``deburr simulate``'s own set-up
    (:func:`orchestration.simulate.run.prepare`), before anything runs: the first
    refusal names the study file and the case. What a swapped FMU lacks is said once."""
    # the master and its FMI layer: once the study file and its cases are checked
    from ..simulate import run
    from ..ssp.archive import Unpacked
    warned: set = set()
    with tempfile.TemporaryDirectory(prefix="deburr_check_") as tmp:
        unpacked = Unpacked(Path(tmp))
        for c in cases:
            try:
                run.prepare(c.scenario, ssp, {}, unpacked, warned=warned).master.close()
            except InputError as exc:
                raise StudyError(f"{st.path}: case {c.index} "
                                 f"({', '.join(set_items(c.values))}): {exc}") from None
