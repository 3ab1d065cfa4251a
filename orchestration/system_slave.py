"""The whole deburring cell as one FMU (``dist/DeburringSystem.fmu``).

A pythonfmu slave that carries the SSP (the four FMUs, their connections and parameter
values) in its resources and runs our master inside its ``do_step``: ``fmpy simulate
dist/DeburringSystem.fmu`` runs the full cell. The scenario's main parameters and
signals are exposed (tables below); its result equals the master's on the same scenario.
"""
from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from pythonfmu import Fmi2Slave, Fmi2Causality, Fmi2Variability, Real, DefaultExperiment
from pythonfmu.enums import Fmi2Status

from .archive import SystemFileError, Unpacked
from .master import Master, MasterError
from .ssp import read_ssp
from .wiring import load_models

SSP_NAME = "DeburringSystem.ssp"

#: exposed parameter -> (unit, description, [(component, parameter), ...])
PARAMETERS = {
    "lambda_d": ("N", "desired contact normal force (controller)", [("Controller", "lambda_d")]),
    "f_td": ("N", "desired tangential cutting force (trajectory modification)", [("Trajectory", "f_td")]),
    "b3": ("N", "threshold force b3 (process and trajectory)", [("Process", "b3"), ("Trajectory", "b3")]),
    "v0": ("m/s", "default feed rate of eq. 4", [("Trajectory", "v0")]),
    "L": ("m", "straight edge x1 = L (process and controller)", [("Process", "L"), ("Controller", "L")]),
    "edge_kind": ("1", "0 straight edge, 1 arc (process and controller)",
                  [("Process", "edge_kind"), ("Controller", "edge_kind")]),
    "burr_height_1": ("m", "burr height of section 1", [("Process", "burr_height_1")]),
    "burr_height_2": ("m", "burr height of section 2", [("Process", "burr_height_2")]),
    "burr_height_3": ("m", "burr height of section 3", [("Process", "burr_height_3")]),
    "burr_height_4": ("m", "burr height of section 4", [("Process", "burr_height_4")]),
    "fast_enabled": ("1", "1: fast-subsystem controller on", [("Controller", "fast_enabled")]),
    "adaptive_enabled": ("1", "1: adaptation on", [("Controller", "adaptive_enabled")]),
    "modify": ("1", "1: on-line trajectory modification (eq. 4), 0: constant feed",
               [("Trajectory", "modify")]),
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


class DeburringSystem(Fmi2Slave):
    """The deburring cell (plant, process, trajectory, controller FMUs and the deburr master) as one co-simulation FMU."""

    default_experiment = DefaultExperiment(start_time=0.0, stop_time=12.0, step_size=1.0 / 300.0)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.fmi_units, self.fmi_feedthrough = {}, {}
        self.master = None
        self._tmp = None
        self.spec = None
        self.values = {}
        self.defaults = self._read_defaults()
        for name, (unit, doc, targets) in PARAMETERS.items():
            self.values[name] = self.defaults.get(name, 0.0)
            self.fmi_units[name] = unit
            self.register_variable(Real(
                name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                description=doc + " -> " + ", ".join(f"{c}.{p}" for c, p in targets),
                getter=lambda n=name: float(self.values[n]),
                setter=lambda v, n=name: self.values.__setitem__(n, float(v))), nested=False)
        self.out = {name: 0.0 for name in OUTPUTS}
        for name, (comp, var) in OUTPUTS.items():
            self.fmi_units[name] = self._units.get((comp, var), "")
            self.fmi_feedthrough[name] = False
            self.register_variable(Real(
                name, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
                description=f"{comp}.{var}", getter=lambda n=name: float(self.out[n])),
                nested=False)

    def _ssp(self) -> Path:
        return Path(self.resources) / SSP_NAME

    def _read_defaults(self):
        """Exposed parameters' defaults: the SSP's bindings, else the FMUs' start values."""
        self._units = {}
        ssp = self._ssp() if self.resources else None
        if ssp is None or not ssp.exists():
            return {}
        tmp = tempfile.mkdtemp(prefix="deburr_sysfmu_")
        try:
            spec = read_ssp(ssp, Path(tmp))
            models = load_models(spec)
            for c, m in models.items():
                for v in m.vars.values():
                    self._units[(c, v.name)] = v.unit or ""
            out = {}
            for name, (_, _, targets) in PARAMETERS.items():
                comp, par = targets[0]
                bound = spec.component(comp).parameters
                out[name] = float(bound[par]) if par in bound else float(models[comp].vars[par].start)
            return out
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def exit_initialization_mode(self):
        try:
            self._tmp = tempfile.mkdtemp(prefix="deburr_sysfmu_")
            self.spec = read_ssp(self._ssp(), Path(self._tmp))
            overrides = {}
            for name, (_, _, targets) in PARAMETERS.items():
                for comp, par in targets:
                    overrides.setdefault(comp, {})[par] = self.values[name]
            self.master = Master(self.spec, overrides=overrides, unpacked=Unpacked(Path(self._tmp) / "run"))
            self.master.initialize()
            self._publish()
        except (MasterError, SystemFileError) as exc:
            self.log(f"DeburringSystem: initialization failed: {exc}", Fmi2Status.error)
            raise

    def _publish(self):
        m = self.master
        m.sync()
        for name, (comp, var) in OUTPUTS.items():
            self.out[name] = m.get_parameter(comp, var)

    def do_step(self, current_time, step_size):
        try:
            self.master.run(current_time + step_size)
            self._publish()
        except (MasterError, SystemFileError) as exc:
            self.log(f"DeburringSystem: {exc}", Fmi2Status.error)
            return False
        return True

    def terminate(self):
        if self.master is not None:
            self.master.close()
            self.master = None
        if self._tmp:
            shutil.rmtree(self._tmp, ignore_errors=True)
