"""Fixtures of the fault tests: purpose-made faulty FMUs (built here, into temporary
folders), small SSPs wiring them, scenario files, the CLI run in-process and as a
subprocess, and an independent tally of every FMI call fmpy makes."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from fault_helpers import (assert_all_freed, cli_subprocess, write_scenario,  # noqa: F401
                           write_system)
from faulty_fmus import build_fault_fmu, build_native_fmu

from orchestration.cli.main import main
from orchestration.ssp import ssd as S

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def fault_fmus(tmp_path_factory) -> dict[str, Path]:
    """The faulty FMUs: ``Src`` and ``Sink`` (no feedthrough), ``Echo``/``Echo2`` (with a
    direct-feedthrough output ``z``), ``ClashA``/``ClashB`` (different code in a module of
    the same name, ``clash``), ``Native`` (C, returns fmi2Error; None without a compiler)."""
    d = tmp_path_factory.mktemp("fault_fmus")
    return {"Src": build_fault_fmu(d, "Src"), "Sink": build_fault_fmu(d, "Sink"),
            "Echo": build_fault_fmu(d, "Echo", feedthrough=True),
            "Echo2": build_fault_fmu(d, "Echo2", feedthrough=True),
            "ClashA": build_fault_fmu(d / "a", "ClashA", module="clash", mark="a"),
            "ClashB": build_fault_fmu(d / "b", "ClashB", module="clash", mark="b"),
            "Native": build_native_fmu(d / "native")}


@pytest.fixture
def chain(tmp_path, fault_fmus):
    """``chain(**src_params)``: the SSP Src -> Sink (Src.u bound to 1, T = 0.1 s) with the
    Src's fault parameters, e.g. ``chain(mode=MODES["raise"], fail_at=0.5)``."""
    def make(name="chain", sink=None, **src):
        return write_system(tmp_path / f"{name}.ssp", fault_fmus,
                            {"Src": {"u": 1.0, **src}, "Sink": dict(sink or {})},
                            [("Src", "y", "Sink", "u")])
    return make


@pytest.fixture
def cli(capsys):
    """Run ``deburr ARGS`` in-process: (exit code, stdout, stderr); asserts that no
    traceback reaches the user."""
    def run(*argv):
        code = main([str(a) for a in argv])
        out, err = capsys.readouterr()
        assert "Traceback" not in err and "Traceback" not in out, err
        return code, out, err
    return run


@pytest.fixture
def fmi_calls(monkeypatch):
    """Every FMI call fmpy makes during the test: (fmu object id, instance name, function,
    status), recorded below the master, in fmpy itself."""
    from fmpy import fmi1
    calls = []
    orig = fmi1._FMU._call

    def spy(self, fname, *args):
        try:
            res = orig(self, fname, *args)
        except fmi1.FMICallException as exc:
            calls.append((id(self), self.instanceName, fname, exc.status))
            raise
        calls.append((id(self), self.instanceName, fname,
                      res if isinstance(res, int) and fname != "fmi2Instantiate" else 0))
        return res

    monkeypatch.setattr(fmi1._FMU, "_call", spy)
    return calls


