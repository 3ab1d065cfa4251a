"""The whole deburring cell as one FMU (``dist/DeburringSystem.fmu``).

A pythonfmu slave that carries the SSP (the four FMUs, their connections and parameter
values) in its resources and runs our master inside its ``do_step``: ``fmpy simulate
dist/DeburringSystem.fmu`` runs the full cell, and its result equals the master's on the
same scenario.

Parameters: every parameter a scenario can set, under the scenario's own names: each field
of the four parameter records as ``<Component>.<field>`` (``Controller.K_p``, ``Plant.l1``;
:data:`RECORDS`), with the record's unit, description and valid range, and the tool's start
on the edge as ``start.r_t``, ``start.r_n``, ``start.elbow`` (:data:`START`). Defaults are the
SSP's values. A value set reaches the inner component as ``deburr simulate --set`` does:
checked against its record, ``Controller.T`` / ``Trajectory.T`` also set the macro step,
and a ``start.*`` value sets the plant's initial angles and the trajectory's r_t0 (as a
scenario's ``[start]``). Outputs: :data:`OUTPUTS`.

Failures are logged through the FMI logger with the one line ``deburr simulate`` prints,
whatever the host's loggingOn (``fmus/hostlog.py``: pythonfmu 0.7.0 passes messages on only
with it). A value refused is refused at fmi2ExitInitializationMode, where the whole parameter
set is known: with fmi2Fatal, the only refusal pythonfmu 0.7.0 lets a slave give there
(fmus/fmi2states.py keeps the FMI 2.0 state machine, as for the component FMUs); a failure
while stepping discards the step (fmi2Discard, with fmi2Terminated set).

The SSP is extracted once per process (per content, :func:`_unpacked`): instantiating the
FMU again, or a fresh extraction of it, loads the inner FMUs' binaries from the same folders.
"""
from __future__ import annotations

import atexit
import dataclasses
import hashlib
import shutil
import tempfile
from pathlib import Path

from pythonfmu import DefaultExperiment, Fmi2Causality, Fmi2Slave, Fmi2Variability, Real, String
from pythonfmu.enums import Fmi2Status

# Inside the FMU these name its own copy of fmus (the build rewrites them to the private
# package _deburr_system_fmus: pythonfmu FMUs share sys.modules, orchestration/build/bundle.py).
# All are imported now: a host may delete the folder this FMU was extracted to after its
# first run, and a later instantiation would not find a module imported only then.
from fmus import copies
from fmus.controller import kinematics
from fmus.fmi2states import Fmi2States, Refused, check_instantiation
from fmus.controller.params import ControllerParams
from fmus.hostlog import HostLogger, built_with
from fmus.params import check_value
from fmus.plant.params import PlantFmuParams
from fmus.process import edge
from fmus.process.params import ProcessParams
from fmus.trajectory.params import TrajectoryParams

from ..ssp.archive import SystemFileError, Unpacked
from ..ssp.ssd import SystemSpec, read_extracted
from ..ssp.wiring import load_models
from .instance import Logger
from .master import Master, MasterError

SSP_NAME = "DeburringSystem.ssp"
#: the most macro steps one fmi2DoStep may take: a longer step is refused (it would run
#: for minutes; a host asking for it has its step size wrong)
MAX_MACRO_STEPS = 10000

#: component -> the record of its parameters
RECORDS = {"Plant": PlantFmuParams, "Process": ProcessParams, "Trajectory": TrajectoryParams,
           "Controller": ControllerParams}

#: the tool's start on the edge (a scenario's [start]): key -> (unit, description)
START = {
    "r_t": ("m", "start of the tool on the edge, tangential coordinate r_t (sets "
                 "Plant.q_r0_1, Plant.q_r0_2 by rigid inverse kinematics and Trajectory.r_t0)"),
    "r_n": ("m", "start of the tool, normal coordinate r_n (0: touching the edge; > 0 "
                 "inside the workpiece)"),
    "elbow": ("1", "inverse-kinematics branch of the start pose: 1 = q2 > 0, -1 = q2 < 0"),
}

#: exposed output -> (component, variable)
OUTPUTS = {
    "lambda": ("Process", "lambda"), "f_t": ("Process", "f_t"), "r_n": ("Process", "r_n"),
    "r_t": ("Process", "r_t"), "dr_t": ("Process", "dr_t"), "b1": ("Process", "b1"),
    "burr_height": ("Process", "burr_height"), "removed_volume": ("Process", "removed_volume"),
    "r_td": ("Trajectory", "r_td"), "dr_td": ("Trajectory", "dr_td"),
    "tau[1]": ("Controller", "tau[1]"), "tau[2]": ("Controller", "tau[2]"),
    "q_r[1]": ("Plant", "q_r[1]"), "q_r[2]": ("Plant", "q_r[2]"),
    "q_f[1]": ("Plant", "q_f[1]"), "q_f[2]": ("Plant", "q_f[2]"),
    "q_f[3]": ("Plant", "q_f[3]"), "q_f[4]": ("Plant", "q_f[4]"),
    "x_tip[1]": ("Plant", "x_tip[1]"), "x_tip[2]": ("Plant", "x_tip[2]"),
    "tip_deflection[1]": ("Plant", "tip_deflection[1]"),
    "tip_deflection[2]": ("Plant", "tip_deflection[2]"),
}


@dataclasses.dataclass(frozen=True)
class Exposed:
    """One parameter of the system FMU: ``component.parameter`` (component ``start``: a key
    of the start pose), its record field (None for the start pose) and what the
    modelDescription says of it."""
    component: str
    parameter: str
    unit: str
    description: str
    field: dataclasses.Field | None = None
    text: bool = False                      # a String parameter (a file path)

    @property
    def name(self) -> str:
        return f"{self.component}.{self.parameter}"

    @property
    def bounds(self) -> tuple[float | None, float | None]:
        """(min, max) of the modelDescription: the record's range (FMI bounds are closed;
        an open bound is the description's "valid: > x")."""
        m = self.field.metadata if self.field is not None else {}
        if self.component == "start" and self.parameter == "elbow":
            return -1, 1
        return m.get("lo"), m.get("hi")


def _valid(m: dict) -> str:
    rng = []
    if m.get("lo") is not None:
        rng.append(("> " if m["lo_open"] else ">= ") + f"{m['lo']:g}")
    if m.get("hi") is not None:
        rng.append(("< " if m["hi_open"] else "<= ") + f"{m['hi']:g}")
    return f"; valid: {', '.join(rng)}" if rng else ""


def exposed_parameters() -> list[Exposed]:
    """Every parameter of the system FMU, from the parameter records (:data:`RECORDS`) and
    :data:`START`, in that order."""
    out = []
    for comp, record in RECORDS.items():
        for f in dataclasses.fields(record):
            m = f.metadata
            if "doc" not in m or m.get("causality", "parameter") != "parameter":
                continue
            doc = m["doc"] + _valid(m) + (f" [source: {m['source']}]" if m.get("source") else "")
            out.append(Exposed(comp, f.name, m.get("unit", ""), doc, f,
                               text=isinstance(f.default, str)))
    out += [Exposed("start", k, unit, doc) for k, (unit, doc) in START.items()]
    return out


class ParameterError(Exception):
    """A value set on the system FMU that the scenario loader would refuse."""


def _checked(e: Exposed, value):
    """``value`` of ``e`` as the component takes it, or ParameterError (the record's check)."""
    if e.text:
        return str(value)
    if e.field is None:
        return float(value)
    try:
        check_value(e.field, value)
    except ValueError as exc:
        raise ParameterError(f"{e.name}: {exc}") from None
    default = e.field.default
    if isinstance(default, int) and not isinstance(default, bool):
        if value != int(value):
            raise ParameterError(f"{e.name} = {value!r} must be an integer")
        return int(value)
    return value


def start_pose(process: dict, plant: dict, start: dict,
               trajectory: dict | None = None) -> dict[str, dict[str, float]]:
    """What the start pose ``start`` (r_t, r_n, elbow) sets, as a scenario's ``[start]``
    does (orchestration/scenario/scenario.py ``apply_start``): the plant's initial joint angles by
    rigid inverse kinematics of the edge point, the trajectory's r_t0; and the check that
    the cut from there to the trajectory's r_t_end is within the arm's reach, away from its
    singular poses. ``process``, ``plant``, ``trajectory``: the components' parameter values
    (over their records' defaults)."""
    elbow = start.get("elbow", 1)
    if elbow not in (1, -1):
        raise ParameterError(f"start.elbow = {elbow!r} must be 1 or -1")
    pp = dataclasses.replace(ProcessParams(), **process)
    arm = dataclasses.replace(PlantFmuParams(), **plant)
    tp = dataclasses.replace(TrajectoryParams(), **(trajectory or {}))
    try:
        e = edge.of(pp)
    except ValueError as exc:
        raise ParameterError(f"Process edge: {exc}") from None
    r_t, r_n = start.get("r_t", 0.0), start.get("r_n", 0.0)
    x = edge.point(e, r_n, r_t)
    try:
        q = kinematics.inverse_kinematics(arm.l1, arm.l2, x, int(elbow))
    except ValueError:
        raise ParameterError(f"start: the edge point ({x[0]:.4g}, {x[1]:.4g}) m (r_t = {r_t} m) "
                             f"is out of reach of the arm (l1 + l2 = {arm.l1 + arm.l2:.4g} m)") from None
    if r_t < tp.r_t_end:
        why = kinematics.unreachable_cut(arm.l1, arm.l2, e, r_t, tp.r_t_end, int(elbow))
        if why is not None:
            raise ParameterError(f"start: {why} (Trajectory.r_t_end)")
    return {"Plant": {"q_r0_1": float(q[0]), "q_r0_2": float(q[1])},
            "Trajectory": {"r_t0": float(r_t)}}


#: SSP content digest -> where it and its FMUs are extracted, once per process (see the
#: module docstring), and its folder
_UNPACKED: dict[str, tuple[Unpacked, Path]] = {}


def _unpacked(ssp: Path) -> tuple[Unpacked, Path]:
    """The process-wide extraction of the SSP ``ssp`` (by content: a fresh extraction of
    this FMU finds the same folders) and the SSP's folder."""
    key = hashlib.sha256(ssp.read_bytes()).hexdigest()
    if key not in _UNPACKED:
        root = Path(tempfile.mkdtemp(prefix="deburr_sysfmu_"))
        atexit.register(shutil.rmtree, root, True)
        u = Unpacked(root)
        _UNPACKED[key] = (u, u.folder(ssp, "SSP", "ssp"))
    return _UNPACKED[key]


class DeburringSystem(Fmi2States, Fmi2Slave):
    """The deburring cell (plant, process, trajectory, controller FMUs and the deburr master) as one co-simulation FMU."""

    default_experiment = DefaultExperiment(start_time=0.0, stop_time=12.0, step_size=1.0 / 300.0)
    #: its modelDescription's canGetAndSetFMUstate (the master's FMUs are not saved)
    CAN_GET_AND_SET_FMU_STATE = False

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        #: errors go to the host whatever its loggingOn (fmus/hostlog.py; None: through
        #: pythonfmu)
        version = built_with(self.resources)
        self._host_log = HostLogger.of(kwargs.get("logger"), self.instance_name, version)
        self._fmi2_begin(self._host_log, version, kwargs.get("logger") is not None)
        check_instantiation(self, kwargs.get("logger"), version)
        copies.report_many_copies(self)
        self.fmi_units, self.fmi_feedthrough, self.fmi_bounds = {}, {}, {}
        self.master = None
        self._failure: str | None = None
        self._units: dict[tuple[str, str], str] = {}
        self.spec, defaults, has = self._read_ssp()
        self.exposed = {e.name: e for e in exposed_parameters()
                        if has is None or e.component == "start" or e.name in has}
        self.values = {n: defaults.get(n, e.field.default if e.field else 0.0)
                       for n, e in self.exposed.items()}
        #: the parameters a host set (they override the SSP's values, as --set does)
        self.given: set[str] = set()
        for name, e in self.exposed.items():
            self.fmi_units[name] = e.unit
            self.fmi_bounds[name] = e.bounds
            var = (String if e.text else Real)(
                name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                description=e.description, getter=lambda n=name: self._get(n),
                setter=lambda v, n=name: self._set(n, v))
            self.register_variable(var, nested=False)
        self.out = {name: 0.0 for name in OUTPUTS}
        for name, (comp, var) in OUTPUTS.items():
            self.fmi_units[name] = self._units.get((comp, var), "")
            self.fmi_feedthrough[name] = False
            self.register_variable(Real(
                name, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
                description=f"{comp}.{var}", getter=lambda n=name: float(self.out[n])),
                nested=False)

    def log(self, msg: str, status: Fmi2Status = Fmi2Status.ok, category: str | None = None,
            debug=None):
        """pythonfmu's ``log``, but an error or a discard reaches the host whatever loggingOn
        says: straight to the host's logger callback when pythonfmu's own way would drop it
        (fmus/hostlog.py, as the component slaves do); the rest as pythonfmu does."""
        log = self._host_log
        if status >= Fmi2Status.discard and log is not None and not log.passes():
            log.send(status, category or f"logStatus{status.name.capitalize()}", msg)
            return
        super().log(msg, status, category)

    def _get(self, name):
        v = self.values[name]
        return v if self.exposed[name].text else float(v)

    def _set(self, name, value):
        self.values[name] = value
        self.given.add(name)

    def _read_ssp(self) -> tuple[SystemSpec | None, dict, set | None]:
        """The SSP's system, the exposed parameters' defaults (the SSP's bindings, else the
        FMUs' start values; the start pose as the SSP records it) and the parameters the
        FMUs have (None: no SSP in the resources, every record field)."""
        ssp = Path(self.resources) / SSP_NAME if self.resources else None
        if ssp is None or not ssp.exists():
            return None, {}, None
        unpacked, folder = _unpacked(ssp)
        spec = read_extracted(ssp, folder)
        models = load_models(spec)
        defaults, has = {}, set()
        for c, m in models.items():
            bound = spec.component(c).parameters
            for v in m.vars.values():
                self._units[(c, v.name)] = v.unit or ""
                if v.causality == "parameter":
                    has.add(f"{c}.{v.name}")
                    value = bound.get(v.name, v.start)
                    defaults[f"{c}.{v.name}"] = value if v.type == "String" else float(value)
        start = {"r_t": defaults.get("Trajectory.r_t0", 0.0), "r_n": 0.0, "elbow": 1.0}
        start.update(spec.start)
        for k in START:
            defaults[f"start.{k}"] = float(start[k])
        return spec, defaults, has

    # ------------------------------------------------------------------ the run
    def overrides(self) -> tuple[dict[str, dict[str, object]], float | None]:
        """The parameter values to set on the components (those a host set, checked, and
        what they imply) and the macro step they ask for (None: the SSP's); raises
        ParameterError as the scenario loader would."""
        given: dict[str, dict[str, object]] = {}
        for name in sorted(self.given):
            e = self.exposed[name]
            if e.component != "start":
                given.setdefault(e.component, {})[e.parameter] = _checked(e, self.values[name])
        if any(self.exposed[n].component == "start" for n in self.given):
            current = {c: {e.parameter: self.values[n] for n, e in self.exposed.items()
                           if e.component == c and (not e.text or e.parameter == "edge")}
                       for c in ("Process", "Plant", "Trajectory")}
            start = {k: self.values[f"start.{k}"] for k in START}
            for c, vals in start_pose(current["Process"], current["Plant"], start,
                                      current["Trajectory"]).items():
                given.setdefault(c, {}).update(vals)
        T_c, T_t = given.get("Controller", {}).get("T"), given.get("Trajectory", {}).get("T")
        if T_c is not None and T_t is not None and T_c != T_t:
            raise ParameterError(f"Controller.T = {T_c!r} s and Trajectory.T = {T_t!r} s "
                                 "differ: both sample at the controller period")
        T = T_c if T_c is not None else T_t
        if T is not None:
            given.setdefault("Controller", {})["T"] = given.setdefault("Trajectory", {})["T"] = T
        return given, (float(T) if T is not None else None)

    def exit_initialization_mode(self):
        try:
            given, T = self.overrides()
            ssp = Path(self.resources) / SSP_NAME
            unpacked, folder = _unpacked(ssp)
            spec = read_extracted(ssp, folder)
            if T is not None:
                spec.macro_step = T
            self.spec = spec
            # fmpy's logger proxy forwards to one logger per process, the last registered: a
            # master of its own would take the messages this FMU logs to its host
            self.master = Master(spec, overrides=given, unpacked=unpacked, logger=Logger(proxy=False))
            self.master.initialize()
            self._publish()
        except BaseException as exc:  # noqa: BLE001 - refused with its words (module docstring)
            raise Refused(self._fail(exc), whole=True) from None

    def _fail(self, exc: BaseException) -> str:
        """The failure as ``deburr simulate`` prints it (every later step refused), the
        system closed. The outputs keep the values of the last communication point reached
        (the host's fmi2LastSuccessfulTime; none at all when initialization failed)."""
        if isinstance(exc, (MasterError, SystemFileError, ParameterError)):
            self._failure = f"deburr: error: {exc}"
        else:
            self._failure = f"deburr: internal error: {type(exc).__name__}: {exc}"
        self._close()
        return self._failure

    def _publish(self):
        m = self.master
        m.sync()
        for name, (comp, var) in OUTPUTS.items():
            self.out[name] = m.get_parameter(comp, var)

    def do_step(self, current_time, step_size):
        if self._failure is not None:
            self.log(f"cannot step at t = {current_time!r} s: {self._failure}", Fmi2Status.error)
            return False
        m = self.master
        if (current_time + step_size - m.t) / m.spec.macro_step > MAX_MACRO_STEPS:
            self.log(f"fmi2DoStep({current_time!r}, {step_size!r}): the step would take more than "
                     f"{MAX_MACRO_STEPS} macro steps of {m.spec.macro_step!r} s: take shorter "
                     "steps", Fmi2Status.error)
            return False
        try:
            self.master.run(current_time + step_size)
            self._publish()
        except BaseException as exc:  # noqa: BLE001 - a discarded step (module docstring)
            self.log(self._fail(exc), Fmi2Status.error)
            return False
        return True

    def _close(self):
        if self.master is not None:
            master, self.master = self.master, None
            try:
                master.close()
            except BaseException as exc:  # noqa: BLE001 - a failure to free is logged, not raised
                self.log(f"deburr: error: closing the system: {exc}", Fmi2Status.error)

    def terminate(self):
        self._close()
