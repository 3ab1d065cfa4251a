"""Drive a process FMU (Python or native) through an input table with fmpy, and the input
tables the agreement tests use: the tool moving along the edge through contact and every
burr section, on the straight edge and on the arc, stamped with its time (t_x)."""
from __future__ import annotations

import shutil

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from orchestration.master.instance import Logger

INPUTS = ("x_tip[1]", "x_tip[2]", "v_tip[1]", "v_tip[2]", "t_x")


def Log():
    """FMI callbacks that collect the messages (instance, status, message), kept alive for
    the whole test run, and not routed through fmpy's logger proxy: that proxy forwards to
    one global callback, the last one registered, which may have been freed since, and an
    FMU logging through it then crashes."""
    return Logger(proxy=False)


def slave(fmu, unzip, name):
    """An instantiated FMU2Slave with a :class:`Log` (``slave.log``)."""
    md = read_model_description(str(fmu))
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.log = Log()
    s.instantiate(callbacks=s.log.callbacks, loggingOn=True)
    return s


def drive(fmu, u: np.ndarray, times, inputs, outputs, *, params: dict | None = None,
          strings: dict | None = None, h: float | None = None, initial: str | None = "start",
          before: bool = False, after: bool = True, extra=()) -> tuple[np.ndarray, np.ndarray]:
    """Drive an FMU with fmpy: the parameters and Strings set, setup at ``times[0]``,
    initialization mode with the inputs ``u[0]`` (columns: ``inputs``), then per step k
    (``len(times) - 1`` of them): set ``u[k]``, step from ``times[k]`` by ``h`` if given,
    else to ``times[k + 1]``.

    Returns (the values of the variables ``extra`` read after initialization, the rows of
    the outputs (columns: ``outputs``) read: first at initialization (``initial``: "init"
    in initialization mode with ``u[0]`` set, "start" after it, None: no row), then per step
    before it (``before``, the inputs just set) and after it (``after``))."""
    md = read_model_description(str(fmu))
    unzip = extract(str(fmu))
    try:
        vr = {v.name: v.valueReference for v in md.modelVariables}
        ivr, ovr = [vr[n] for n in inputs], [vr[n] for n in outputs]
        s = slave(fmu, unzip, "drive")
        s.setupExperiment(startTime=float(times[0]))
        if params:
            s.setReal([vr[k] for k in params], [float(v) for v in params.values()])
        if strings:
            s.setString([vr[k] for k in strings], list(strings.values()))
        s.enterInitializationMode()
        s.setReal(ivr, [float(x) for x in u[0]])
        rows = [s.getReal(ovr)] if initial == "init" else []
        s.exitInitializationMode()
        got = np.array(s.getReal([vr[n] for n in extra]) if extra else [])
        if initial == "start":
            rows.append(s.getReal(ovr))
        for k in range(len(times) - 1):
            s.setReal(ivr, [float(x) for x in u[k]])
            if before:
                rows.append(s.getReal(ovr))
            s.doStep(currentCommunicationPoint=float(times[k]),
                     communicationStepSize=float(times[k + 1] - times[k] if h is None else h))
            if after:
                rows.append(s.getReal(ovr))
        s.terminate()
        s.freeInstance()
    finally:
        shutil.rmtree(unzip, ignore_errors=True)
    return got, np.array(rows)


def run(fmu, u: np.ndarray, h: float, params: dict | None = None,
        strings: dict | None = None) -> tuple[list[str], np.ndarray]:
    """Step the process FMU on t_k = k h with the inputs ``u[k]`` (columns: INPUTS) held
    over step k. Returns the output names and a (2 n + 1) x n_outputs array: the outputs at
    initialization, then at the start of each step (inputs just set) and after it."""
    md = read_model_description(str(fmu))
    outs = [v.name for v in md.modelVariables if v.causality == "output"]
    _, rows = drive(fmu, u, np.arange(len(u) + 1) * h, INPUTS, outs, params=params,
                    strings=strings, h=h, initial="init", before=True)
    return outs, rows


def straight_table(n: int = 400, h: float = 1e-3, L: float = 0.85) -> np.ndarray:
    """The tool on the straight edge x1 = L: r_n oscillates +-0.4 mm about -0.15 mm with a
    period of 0.08 s (in and out of contact), r_t sweeps -0.12 .. 0.12 m (every burr
    section and beyond both ends) with a speed that falls to zero every 0.1 s (the
    regularized sign); t_x, the time of that tool state, is k h at row k."""
    t = np.arange(n) * h
    T = n * h
    wn = 2 * np.pi / 0.08
    r_n = -1.5e-4 + 4e-4 * np.sin(wn * t)
    dr_n = 4e-4 * wn * np.cos(wn * t)
    w = 2 * np.pi / 0.1
    vt = 0.24 / T
    r_t = -0.12 + vt * (t - np.sin(w * t) / w)
    dr_t = vt * (1 - np.cos(w * t))
    return np.c_[L + r_n, r_t, dr_n, dr_t, t]


def arc_table(n: int = 400, h: float = 1e-3, c=(1.05, 0.0), R: float = 0.2) -> np.ndarray:
    """The same motion in the curved coordinates of the arc (centre c, radius R): world
    position and velocity from r_n, r_t (edge.point), chain rule for the velocity."""
    rt = straight_table(n, h, L=0.0)
    r_n, r_t, dr_n, dr_t = rt[:, 0], rt[:, 1], rt[:, 2], rt[:, 3]
    rho = R - r_n
    phi = r_t / R
    x1 = c[0] - rho * np.cos(phi)
    x2 = c[1] + rho * np.sin(phi)
    drho, dphi = -dr_n, dr_t / R
    v1 = -drho * np.cos(phi) + rho * np.sin(phi) * dphi
    v2 = drho * np.sin(phi) + rho * np.cos(phi) * dphi
    return np.c_[x1, x2, v1, v2, rt[:, 4]]


#: a contour of lines, an outside and an inside fillet (tests/process/test_contour.py)
CONTOUR = ("right; line 0.85 -0.2 0.85 0.03; arc 0.87 0.03 0.02 3.141592653589793 "
           "-1.5707963267948966; line 0.87 0.05 0.95 0.05; arc 0.95 0.08 0.03 "
           "-1.5707963267948966 1.5707963267948966")


def contour_table(n: int = 400, h: float = 1e-3) -> np.ndarray:
    """The straight edge's motion along :data:`CONTOUR`: r_t from 0.1 m before its start to
    0.05 m after its end (where its first and last segments go on), through both fillets;
    the world position from (r_n, r_t) (edge.point), the velocity by central differences."""
    from fmus.process import contour, edge
    e = edge.Edge(kind=2, contour=contour.parse(CONTOUR))
    rt = straight_table(n, h, L=0.0)
    span = e.contour.length + 0.05
    r_n, r_t = rt[:, 0], 0.1 + (rt[:, 1] + 0.12) / 0.24 * span - 0.12
    x = np.array([edge.point(e, a, b) for a, b in zip(r_n, r_t)])
    v = np.gradient(x, h, axis=0)
    return np.c_[x, v, rt[:, 4]]


def rel_diff(a: np.ndarray, b: np.ndarray) -> float:
    """max |a - b| / max(|a|, |b|) over all entries (0 where both are 0)."""
    d = np.abs(a - b)
    s = np.maximum(np.abs(a), np.abs(b))
    with np.errstate(invalid="ignore", divide="ignore"):
        r = np.where(d == 0, 0.0, d / s)
    return float(np.max(r)) if r.size else 0.0


def write_table(path, rows) -> str:
    path.write_text("# burr profile for the native tests\nr_t,h\n" +
                    "".join(f"{a!r},{b!r}\n" for a, b in rows))
    return str(path)

