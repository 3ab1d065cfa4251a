"""A study on a real cluster: ``dask scheduler`` and two ``dask worker`` processes started
here on 127.0.0.1 (bounded in time, stopped by the test)."""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from orchestration.sweep import results as R
from orchestration.sweep import run as command

from .conftest import write_study

DASK = Path(sys.executable).with_name("dask")


def _scheduler_address(path: Path, proc, limit: float = 120.0) -> str:
    """The address in the scheduler file, once the scheduler has written it whole (it opens
    the file, then writes it: a read in between sees it empty or cut)."""
    deadline = time.monotonic() + limit
    while time.monotonic() < deadline:
        assert proc.poll() is None, "the scheduler ended"
        try:
            return json.loads(path.read_text())["address"]
        except (OSError, ValueError, KeyError):
            time.sleep(0.1)
    raise AssertionError(f"no scheduler address in {path} after {limit:g} s")


@pytest.mark.skipif(not DASK.exists() and shutil.which("dask") is None, reason="no dask CLI")
def test_study_on_dask_scheduler_and_workers(tmp_path, base, dist_system):
    dask = str(DASK if DASK.exists() else shutil.which("dask"))
    sched_file = tmp_path / "scheduler.json"
    procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", "0",
                               "--no-dashboard", "--scheduler-file", str(sched_file)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        address = _scheduler_address(sched_file, procs[0])
        assert address.startswith("tcp://127.0.0.1:")
        for _ in range(2):
            procs.append(subprocess.Popen(
                [dask, "worker", address, "--nthreads", "1", "--nworkers", "1",
                 "--host", "127.0.0.1", "--no-dashboard"],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        import distributed

        # bounds on starting two worker processes (seconds on a quiet machine): hang
        # detectors, far above what a slow or loaded machine takes
        with distributed.Client(address, timeout="120s") as c:
            c.wait_for_workers(2, timeout=300)
        p = write_study(tmp_path, 'stop_time = 0.2\n[zip]\n"Controller.K_p" = [100, 200, 300]\n'
                                  '"Controller.K_r" = [10.0, 20.0, 30.0]\n')
        out = tmp_path / "out"
        assert command.run_study(p, out, dist_system, scheduler=address, quiet=True) == 0
        rows = R.read_table(out / "study.csv")
        assert [(r["Controller.K_p"], r["status"]) for r in rows] == \
            [("100", "ok"), ("200", "ok"), ("300", "ok")]
        assert all(float(r["rms_lambda_error"]) > 0 for r in rows)
        assert len({r["worker"] for r in rows}) >= 1
        assert sorted(f.name for f in (out / "plots").glob("*.png"))
    finally:
        for pr in reversed(procs):
            pr.terminate()
        for pr in reversed(procs):
            try:
                pr.wait(timeout=20)
            except subprocess.TimeoutExpired:
                pr.kill()
                pr.wait()
