"""The deburring cell composed in-process, without FMI: the same model functions the four
FMU slaves call, the same step sizes and integrators, the same Gauss-Seidel order as the
master (``orchestration/master/master.py``), in one Python loop.

This is what a user would write as "the whole cell as one script". It is the yardstick
of the co-simulation's overhead (``bench/run.py``: co-simulation / in-process) and, run
with the same parameters, it must give the co-simulation's numbers bit for bit (the
values cross the FMI boundary as doubles): :func:`simulate` returns the signals the
accuracy study compares. ``algorithm="jacobi"`` composes the cell as the master's jacobi
mode steps it, bit for bit too.

Order at each micro point t_m = t0 + m h (h = T / coupling divisor), as the master's
exchange in dependency levels: plant outputs (state) -> process inputs; the process's
force (direct feedthrough) -> plant; at a controller sample (m a multiple of the
divisor) also plant -> controller, trajectory hold value at t_m -> controller, process
-> trajectory and controller, then the controller's torque (feedthrough) -> plant; then
every due component steps (plant, process, trajectory, controller).

Jacobi: every input at t_m takes the value its source shows before the exchange. The
plant's outputs are its state (no feedthrough) and the trajectory's its hold (none either),
so what changes are the two feedthrough sources: the process's outputs are those of its
removed volume at t_m with the tool's position and velocity of the previous point
t_m-1 (the inputs it last got), and the controller's torque is the one it published at its
last step, tau(k-1) at sample k (it holds tau over a period, whatever is read). After the
exchange the recorded row shows the process's outputs at the tool's state of t_m and the
controller's torque of sample k, as the master's recorder reads them.
"""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


@dataclasses.dataclass
class Cell:
    """The four models' parameter records and derived data, as the FMUs build them."""
    plant: object        # fmus.plant.slave.PlantFmuParams
    arm: object          # fmus.plant.model.Arm
    process: object      # fmus.process.model.ProcessSetup
    trajectory: object   # fmus.trajectory.params.TrajectoryParams
    design: object       # fmus.controller.model.Design
    T: float             # controller (and trajectory) period (s)
    divisor: int         # plant <-> process communication steps per T
    t0: float = 0.0


def _record(cls, values: dict):
    """A parameter record from FMI-style values (the FMUs receive Reals as floats)."""
    kw = {}
    for f in dataclasses.fields(cls):
        if f.name in values:
            v = values[f.name]
            kw[f.name] = v if isinstance(v, str) else float(v)
    return cls(**kw)


def cell_from_scenario(sc, coupling_divisor: int | None = None) -> Cell:
    """The cell of a loaded scenario (``orchestration.scenario.scenario.load``), with the same
    parameter values the master gives the FMUs (SSP bindings = the scenario's values)."""
    from fmus.controller import model as ctl_model
    from fmus.plant import model as plant_model
    from fmus.plant.params import PlantFmuParams
    from fmus.process import model as process_model
    from fmus.process.params import ProcessParams
    from fmus.trajectory.params import TrajectoryParams
    from fmus.trajectory.params import validate as validate_trajectory
    from orchestration.ssp.cell import DEFAULT_COUPLING_DIVISOR
    P = sc.parameters
    pp = _record(PlantFmuParams, P.get("Plant", {}))
    plant_rec = plant_model.PlantParams(**{f.name: getattr(pp, f.name)
                                           for f in dataclasses.fields(plant_model.PlantParams)})
    arm = plant_model.build(plant_rec)
    proc = process_model.setup(_record(ProcessParams, P.get("Process", {})))
    traj = _record(TrajectoryParams, P.get("Trajectory", {}))
    validate_trajectory(traj)
    ctl = _record(ctl_model.ControllerParams, P.get("Controller", {}))
    d = ctl_model.design(ctl)
    if not math.isclose(ctl.T, traj.T, rel_tol=1e-12):
        raise ValueError("the controller and the trajectory sample at different periods")
    div = coupling_divisor or sc.coupling_divisor or DEFAULT_COUPLING_DIVISOR
    return Cell(plant=pp, arm=arm, process=proc, trajectory=traj, design=d, T=float(ctl.T),
                divisor=int(div))


def _flat_names(outputs) -> list[str]:
    """Column names "name" / "name[i]" of (name, size) outputs, element by element."""
    out = []
    for n, size in outputs:
        out += [n] if size is None else [f"{n}[{i + 1}]" for i in range(size)]
    return out


def _columns_index(columns):
    """(component, index in that component's flat outputs) per CSV column "Comp.name[i]":
    the outputs as the four slaves hold them (declaration order, element by element)."""
    from fmus.controller import model as cm
    from fmus.plant import model as pm
    from fmus.process import model as prm
    from fmus.trajectory import model as tm
    names = {"Plant": _flat_names((n, size) for n, size, _, _ in pm.OUTPUTS) + ["t_x"],
             "Process": list(prm.OUTPUT_NAMES) + ["t_s"],
             "Trajectory": list(tm.OUTPUT_NAMES),
             "Controller": _flat_names((n, size) for n, size, _, _ in cm.OUTPUTS)}
    index = {c: {n: j for j, n in enumerate(ns)} for c, ns in names.items()}
    return [(c.split(".", 1)[0], index[c.split(".", 1)[0]][c.split(".", 1)[1]])
            for c in columns]


def simulate(cell: Cell, stop_time: float, record: bool = True, csv=None, columns=None,
             algorithm: str = "gauss-seidel"):
    """Run the cell to ``stop_time`` (a multiple of T); return a dict of arrays sampled at
    every controller instant t_k = t0 + k T, k = 0..n (after the exchange at t_k, as the
    master's recorder sees them): ``time``, ``lambda``, ``r_t``, ``f_t``, ``tau1``,
    ``tau2``, ``x_tip1``, ``x_tip2`` (empty lists with ``record=False``).

    The models are called as the four FMU slaves call them, with their values in plain
    floats: ``plant.model.step_list``, ``tip_state`` and ``state_signals``;
    ``process.model.outputs_flat`` and ``step_flat``; ``trajectory.model.step_flat``;
    ``controller.model.step_flat`` with the inputs as one list.

    ``csv`` (a path) with ``columns`` (the co-simulation's recorded columns, "Comp.name[i]"):
    also write every one of those outputs at every sample through the master's recorder
    (``orchestration.master.recorder.CsvRecorder``), the same file the co-simulation writes.

    ``algorithm``: ``"gauss-seidel"`` (the master's default) or ``"jacobi"`` (the module's
    docstring says what each input takes)."""
    from fmus.controller import model as cm
    from fmus.plant import model as pm
    from fmus.process import model as prm
    from fmus.trajectory import model as tm

    arm, proc, tp, d = cell.arm, cell.process, cell.trajectory, cell.design
    T, N, t0 = cell.T, cell.divisor, cell.t0
    h = T / N
    n_total = round((stop_time - t0) / h)
    if not math.isclose(t0 + n_total * h, stop_time, rel_tol=1e-12, abs_tol=1e-12) \
            or n_total % N:
        raise ValueError(f"stop time {stop_time!r} s is not a multiple of T = {T!r} s")
    n_sub = max(1, math.ceil(h / cell.plant.h_max - 1e-9))
    method = "dop853" if cell.plant.integrator else "rk4"
    if algorithm not in ("gauss-seidel", "jacobi"):
        raise ValueError(f"unknown algorithm {algorithm!r} (gauss-seidel or jacobi)")
    jacobi = algorithm == "jacobi"
    nq, NR = arm.nq, arm.N
    iF, il, ift, irt, idrt, iJ = (prm.OUTPUT_NAMES.index(n) for n in
                                  ("F_tip[1]", "lambda", "f_t", "r_t", "dr_t", "dF_dx[1]"))

    drives = pm.drives_of(cell.plant)                  # the drives' limits (None: ideal)
    tau_held = [0.0, 0.0]                              # the torque held over the plant's last step

    def plant_outputs(x, tip, t_x):
        """The plant's outputs as its slave publishes them, in the order of pm.OUTPUTS (the
        strain gauges' eps, recorded only where connected, as NaN), then its t_x."""
        strain, tip_rigid, energy = pm.state_signals(arm, x)
        (px, py), (vx, vy) = tip
        return (x[:NR] + x[nq:nq + NR] + x[NR:nq] + x[nq + NR:] + [px, py, vx, vy]
                + list(strain) + [px - tip_rigid[0], py - tip_rigid[1], energy]
                + list(pm.applied_torque(drives, tau_held, x[nq:nq + 2])) + [math.nan] * 4
                + [t_x])

    # --- initial values (the master's initialization exchange)
    x = pm.initial_state(arm).tolist()
    tip = pm.tip_state(arm, x)
    vol = 0.0
    pin = [*tip[0], *tip[1]]
    pout = prm.outputs_flat([vol], pin, proc)
    tstate = tm.init((pout[irt], pout[idrt], pout[ift], t0), tp, t0)
    tout = tm.outputs_flat(tstate, t0, tp)   # the trajectory FMU's outputs after init
    cstate = cm.initial_state(d)
    tau = [0.0] * NR
    if jacobi:      # the torque the controller publishes when it leaves initialization
        u = x[:NR] + x[nq:nq + NR] + x[NR:nq] + x[nq + NR:] + [pout[il], pout[ift], *tout[:3]]
        tau = list(cm.step_flat(cstate, u, d)[1][:NR])
    pin_prev = pin
    # the time stamps: the plant's t_x (the time of its state, t + h after a step from t),
    # the one before its last step, and the stamp the process last got with its inputs
    t_x = t_x_prev = stamp_prev = t0
    x_prev = x
    rec = {k: [] for k in ("time", "lambda", "r_t", "f_t", "tau1", "tau2", "x_tip1",
                           "x_tip2")}
    writer = specs = None
    if csv is not None:
        from orchestration.master.recorder import CsvRecorder
        writer = CsvRecorder(Path(csv), list(columns))
        specs = _columns_index(columns)
    for m in range(n_total + 1):
        t = t0 + m * h
        sample = m % N == 0
        # exchange: plant -> process (and controller), process -> plant (feedthrough)
        pin = [*tip[0], *tip[1]]
        pout = prm.outputs_flat([vol], pin, proc)
        seen = pout if not jacobi else prm.outputs_flat([vol], pin_prev, proc)
        t_s = t_x if not jacobi else stamp_prev      # the stamp the process's outputs show
        F = [seen[iF], seen[iF + 1]]
        tau_in = tau                                   # jacobi: the torque published before
        if sample:
            u = (x[:NR] + x[nq:nq + NR] + x[NR:nq] + x[nq + NR:]
                 + [seen[il], seen[ift], tout[0], tout[1], tout[2]])
            cnext, cout = cm.step_flat(cstate, u, d)   # torque of sample k (feedthrough)
            tau = list(cout[:NR])
            if not jacobi:
                tau_in = tau
            if writer is not None:
                src = {"Plant": plant_outputs(x, tip, t_x), "Process": pout + (t_x,),
                       "Trajectory": tout,
                       "Controller": cout}
                writer.sample(t, [src[c][j] for c, j in specs])
            if record:
                rec["time"].append(t)
                rec["lambda"].append(pout[il])
                rec["r_t"].append(pout[irt])
                rec["f_t"].append(pout[ift])
                rec["tau1"].append(tau[0])
                rec["tau2"].append(tau[1])
                rec["x_tip1"].append(tip[0][0])
                rec["x_tip2"].append(tip[0][1])
        if m == n_total:
            break
        # steps: plant, process, trajectory, controller
        # Plant.force_jacobian = 1: about the tool state of the stamp (the plant's _state_at)
        lin = pm.linear_force_of(arm, x if t_s == t_x else x_prev, seen[iJ:iJ + 4],
                                 seen[iJ + 4:iJ + 8]) if cell.plant.force_jacobian else None
        x_prev, t_x_prev = x, t_x
        x = pm.step_list(arm, x, tau_in, F, h, n_sub, method=method, drives=drives, lin=lin)
        t_x = t + h
        tau_held = [float(tau_in[0]), float(tau_in[1])]
        tip = pm.tip_state(arm, x)
        vol, _ = prm.step_flat(vol, pin, h, proc)
        pin_prev, stamp_prev = pin, t_x_prev
        if sample:
            # the hold at t + T, as the trajectory FMU publishes it after this step
            tstate, tout = tm.step_flat(tstate, (seen[irt], seen[idrt], seen[ift], t_s), t, T,
                                        tp)
            cstate = cnext
    if writer is not None:
        writer.close()
    return {k: np.asarray(v, float) for k, v in rec.items()}
