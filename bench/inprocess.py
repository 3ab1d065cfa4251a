"""The deburring cell composed in-process, without FMI: the same model functions the four
FMU slaves call, the same step sizes and integrators, the same Gauss-Seidel order as the
master (``orchestration/master.py``), in one Python loop.

This is what a user would write as "the whole cell as one script". It is the yardstick
of the co-simulation's overhead (``bench/run.py``: co-simulation / in-process) and, run
with the same parameters, it must give the co-simulation's numbers bit for bit (the
values cross the FMI boundary as doubles): :func:`simulate` returns the signals the
accuracy study compares.

Order at each micro point t_m = t0 + m h (h = T / coupling divisor), as the master's
exchange in dependency levels: plant outputs (state) -> process inputs; the process's
force (direct feedthrough) -> plant; at a controller sample (m a multiple of the
divisor) also plant -> controller, trajectory hold value at t_m -> controller, process
-> trajectory and controller, then the controller's torque (feedthrough) -> plant; then
every due component steps (plant, process, trajectory, controller).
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
    trajectory: object   # fmus.trajectory.model.TrajectoryParams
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
    """The cell of a loaded scenario (``orchestration.scenario.load``), with the same
    parameter values the master gives the FMUs (SSP bindings = the scenario's values)."""
    from fmus.plant import model as plant_model
    from fmus.plant.slave import PlantFmuParams
    from fmus.process import model as process_model
    from fmus.trajectory import model as traj_model
    from fmus.controller import model as ctl_model
    from orchestration.system import DEFAULT_COUPLING_DIVISOR
    P = sc.parameters
    pp = _record(PlantFmuParams, P.get("Plant", {}))
    plant_rec = plant_model.PlantParams(**{f.name: getattr(pp, f.name)
                                           for f in dataclasses.fields(plant_model.PlantParams)})
    arm = plant_model.build(plant_rec)
    proc = process_model.setup(_record(process_model.ProcessParams, P.get("Process", {})))
    traj = _record(traj_model.TrajectoryParams, P.get("Trajectory", {}))
    traj_model.validate(traj)
    ctl = _record(ctl_model.ControllerParams, P.get("Controller", {}))
    d = ctl_model.design(ctl)
    if not math.isclose(ctl.T, traj.T, rel_tol=1e-12):
        raise ValueError("the controller and the trajectory sample at different periods")
    div = coupling_divisor or sc.coupling_divisor or DEFAULT_COUPLING_DIVISOR
    return Cell(plant=pp, arm=arm, process=proc, trajectory=traj, design=d, T=float(ctl.T),
                divisor=int(div))


def _columns_getter(columns):
    """(component, key, index) per CSV column "Comp.name" / "Comp.name[i]": where the
    in-process loop holds each value (the Process's outputs are keyed with the index)."""
    specs = []
    for c in columns:
        comp, var = c.split(".", 1)
        if comp != "Process" and var.endswith("]"):
            base, i = var[:-1].split("[")
            specs.append((comp, base, int(i) - 1))
        else:
            specs.append((comp, var, None))
    return specs


def simulate(cell: Cell, stop_time: float, record: bool = True, csv=None, columns=None):
    """Run the cell to ``stop_time`` (a multiple of T); return a dict of arrays sampled at
    every controller instant t_k = t0 + k T, k = 0..n (after the exchange at t_k, as the
    master's recorder sees them): ``time``, ``lambda``, ``r_t``, ``f_t``, ``tau1``,
    ``tau2``, ``x_tip1``, ``x_tip2`` (empty lists with ``record=False``).

    The plant's signals come from ``plant.model.outputs`` (as the plant FMU takes them).

    ``csv`` (a path) with ``columns`` (the co-simulation's recorded columns, "Comp.name[i]"):
    also write every one of those outputs at every sample through the master's recorder
    (``orchestration.recorder.CsvRecorder``), the same file the co-simulation writes."""
    from fmus.plant import model as pm
    from fmus.process import model as prm
    from fmus.trajectory import model as tm
    from fmus.controller import model as cm

    arm, proc, tp, d = cell.arm, cell.process, cell.trajectory, cell.design
    T, N, t0 = cell.T, cell.divisor, cell.t0
    h = T / N
    n_total = round((stop_time - t0) / h)
    if not math.isclose(t0 + n_total * h, stop_time, rel_tol=1e-12, abs_tol=1e-12) \
            or n_total % N:
        raise ValueError(f"stop time {stop_time!r} s is not a multiple of T = {T!r} s")
    n_sub = max(1, math.ceil(h / cell.plant.h_max - 1e-9))
    method = "dop853" if cell.plant.integrator else "rk4"
    nq, NR = arm.nq, arm.N

    # --- initial values (the master's initialization exchange)
    x = pm.initial_state(arm)
    po = pm.outputs(arm, x)                           # as the plant FMU publishes them
    x_tip, v_tip = po["x_tip"], po["v_tip"]
    pstate = prm.initial_state(proc)
    pin = (x_tip[0], x_tip[1], v_tip[0], v_tip[1])
    pout = prm.outputs(pstate, pin, proc)
    tstate = tm.init((pout["r_t"], pout["dr_t"], pout["f_t"]), tp, t0)
    tout = tm.outputs(tstate, t0, tp)     # the trajectory FMU's outputs after initialization
    cstate = cm.initial_state(d)
    u = {"q_r": x[:NR].copy(), "dq_r": x[nq:nq + NR].copy(), "q_f": x[NR:nq].copy(),
         "dq_f": x[nq + NR:].copy(), "lambda": 0.0, "f_t": 0.0, "r_td": 0.0, "dr_td": 0.0,
         "ddr_td": 0.0}
    tau = np.zeros(NR)
    F = np.zeros(2)
    rec = {k: [] for k in ("time", "lambda", "r_t", "f_t", "tau1", "tau2", "x_tip1",
                           "x_tip2")}
    writer = specs = None
    if csv is not None:
        from orchestration.recorder import CsvRecorder
        writer = CsvRecorder(Path(csv), list(columns))
        specs = _columns_getter(columns)
        plant_out = {}
    for m in range(n_total + 1):
        t = t0 + m * h
        sample = m % N == 0
        # exchange: plant -> process (and controller), process -> plant (feedthrough)
        pin = (x_tip[0], x_tip[1], v_tip[0], v_tip[1])
        pout = prm.outputs(pstate, pin, proc)
        F[0], F[1] = pout["F_tip[1]"], pout["F_tip[2]"]
        if sample:
            u["q_r"][:] = x[:NR]
            u["dq_r"][:] = x[nq:nq + NR]
            u["q_f"][:] = x[NR:nq]
            u["dq_f"][:] = x[nq + NR:]
            u["lambda"], u["f_t"] = pout["lambda"], pout["f_t"]
            u["r_td"], u["dr_td"], u["ddr_td"] = tout["r_td"], tout["dr_td"], tout["ddr_td"]
            cnext, cout = cm.step(cstate, u, d)      # torque of sample k (feedthrough)
            tau[:] = cout["tau"]
            if writer is not None:
                strain, tip_rigid, energy = pm.state_signals(arm, x)
                plant_out.update(po)
                plant_out["tip_deflection"] = (x_tip[0] - tip_rigid[0], x_tip[1] - tip_rigid[1])
                plant_out["energy"] = energy
                src = {"Plant": plant_out, "Process": pout, "Trajectory": tout,
                       "Controller": cout}
                writer.sample(t, [float(src[c][k]) if i is None else float(src[c][k][i])
                                  for c, k, i in specs])
            if record:
                rec["time"].append(t)
                rec["lambda"].append(pout["lambda"])
                rec["r_t"].append(pout["r_t"])
                rec["f_t"].append(pout["f_t"])
                rec["tau1"].append(tau[0])
                rec["tau2"].append(tau[1])
                rec["x_tip1"].append(x_tip[0])
                rec["x_tip2"].append(x_tip[1])
        if m == n_total:
            break
        # steps: plant, process, trajectory, controller
        x = pm.step(arm, x, tau, F, h, n_sub, method=method)
        po = pm.outputs(arm, x)
        x_tip, v_tip = po["x_tip"], po["v_tip"]
        pstate, _ = prm.step(pstate, pin, t, h, proc)
        if sample:
            # the hold at t + T, as the trajectory FMU publishes it after this step
            tstate, tout = tm.step(tstate, (pout["r_t"], pout["dr_t"], pout["f_t"]), t, T, tp)
            cstate = cnext
    if writer is not None:
        writer.close()
    return {k: np.asarray(v, float) for k, v in rec.items()}
