"""Where a study's servers listen. Two embedded studies at once (each ``deburr sweep`` in a
process of its own) both succeed, and every listening socket of their processes and of the
processes these start is on 127.0.0.1 or ::1, never 0.0.0.0 or [::], on a port the kernel
chose (port 0: its ephemeral range, which Dask's fixed 8786 and 8787 are not in). The
cluster commands of docs/studies.md, run here on 127.0.0.1 (the TLS ones with certificates
made by openssl), listen on 127.0.0.1 only, and a study runs on them.

The sockets are read from /proc: the listening ones (state 0A) of /proc/net/tcp and tcp6,
mapped to processes by the inodes of /proc/<pid>/fd."""
from __future__ import annotations

import argparse
import os
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from orchestration.cli import main as cli
from orchestration.sweep import results as R
from orchestration.sweep import run as command

from .conftest import ROOT, write_study
from .test_dask_cli import DASK, _scheduler_address
from .test_tls import _pki

pytestmark = pytest.mark.skipif(not Path("/proc/net/tcp").exists(), reason="needs /proc")

LOOPBACK = {"127.0.0.1", "::1"}
STUDY = 'stop_time = 0.2\n[grid]\n"Controller.K_p" = [100, 200]\n'
#: bounds on starting a cluster and running two 0.2 s cases (seconds on a quiet machine):
#: hang detectors, far above what a slow or loaded machine takes
LIMIT = 300.0


def _listening() -> dict[int, tuple[str, int]]:
    """This machine's listening TCP sockets: inode -> (address, port)."""
    table = {}
    for name, family in (("tcp", socket.AF_INET), ("tcp6", socket.AF_INET6)):
        try:
            lines = Path("/proc/net", name).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            f = line.split()
            if f[3] != "0A":
                continue
            addr, port = f[1].split(":")
            raw = bytes.fromhex(addr)
            if sys.byteorder == "little":   # each 32-bit word printed in the host's order
                raw = b"".join(raw[i:i + 4][::-1] for i in range(0, len(raw), 4))
            table[int(f[9])] = (socket.inet_ntop(family, raw), int(port, 16))
    return table


def _stat(pid: int) -> tuple[int, int] | None:
    """(parent, start time) of a process, None when it is gone."""
    try:
        f = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return int(f[1]), int(f[19])


def _tree(root: int) -> set[int]:
    """``root``, the processes it started, theirs, and so on."""
    parent = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit() and (s := _stat(int(d.name))) is not None:
            parent[int(d.name)] = s[0]
    pids, new = {root}, {root}
    while new:
        new = {p for p, pp in parent.items() if pp in new} - pids
        pids |= new
    return pids


def _inodes(pid: int) -> set[int]:
    out = set()
    try:
        fds = os.listdir(f"/proc/{pid}/fd")
    except OSError:
        return out
    for fd in fds:
        try:
            link = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        if link.startswith("socket:["):
            out.add(int(link[8:-1]))
    return out


class Started:
    """The processes a test starts and what they listen on. On leaving, whatever the
    outcome: SIGTERM to each started process, then SIGKILL to each process of their trees
    ever seen that is still there (the same process: its start time)."""

    def __init__(self):
        self.procs: list[subprocess.Popen] = []
        self.known: dict[int, int] = {}                     # pid -> start time
        self.seen: dict[int, set] = {}                      # root -> {(pid, address, port)}

    def __enter__(self):
        return self

    def popen(self, args, log: Path) -> subprocess.Popen:
        with open(log, "wb") as f:
            p = subprocess.Popen(args, stdout=f, stderr=subprocess.STDOUT, cwd=ROOT)
        self.procs.append(p)
        self.sample()
        return p

    def sample(self) -> None:
        """Add the listening sockets of every started process's tree to :attr:`seen`."""
        table = _listening()
        for p in self.procs:
            for pid in _tree(p.pid):
                if (s := _stat(pid)) is not None:
                    self.known.setdefault(pid, s[1])
                for inode in _inodes(pid):
                    if inode in table:
                        self.seen.setdefault(p.pid, set()).add((pid, *table[inode]))

    def watch(self, seconds: float) -> None:
        """Sample until every started process has ended, or for ``seconds``."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline and any(p.poll() is None for p in self.procs):
            self.sample()
            time.sleep(0.05)

    def __exit__(self, *exc):
        for p in self.procs:
            if p.poll() is None:
                p.terminate()
        for p in self.procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        for pid, start in self.known.items():
            s = _stat(pid)
            if s is not None and s[1] == start:
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass


def _assert_loopback(seen: set, what: str) -> None:
    wide = sorted(s for s in seen if s[1] not in LOOPBACK)
    assert not wide, f"{what} listens beyond loopback: {wide}"


def _ephemeral() -> tuple[int, int]:
    low, high = Path("/proc/sys/net/ipv4/ip_local_port_range").read_text().split()
    return int(low), int(high)


def _ok_rows(out: Path) -> list[str]:
    return [r["status"] for r in R.read_table(out / "study.csv")]


def test_two_embedded_studies_at_once_listen_on_loopback_and_free_ports(tmp_path, base,
                                                                       dist_system):
    p = write_study(tmp_path, STUDY)
    low, high = _ephemeral()
    with Started() as st:
        runs = [st.popen([sys.executable, "-m", "orchestration.cli.main", "sweep", str(p),
                          "--out", str(tmp_path / f"out{i}"), "--dist", str(dist_system),
                          "--workers", "1", "--quiet"], tmp_path / f"log{i}")
                for i in (1, 2)]
        st.watch(LIMIT)
        for i, r in enumerate(runs, 1):
            log = (tmp_path / f"log{i}").read_text()
            assert r.poll() == 0, log
            assert _ok_rows(tmp_path / f"out{i}") == ["ok", "ok"]
            seen = st.seen.get(r.pid, set())
            _assert_loopback(seen, f"study {i}")
            assert all(low <= port <= high for _, _, port in seen), \
                f"study {i}: a port not chosen by the kernel: {sorted(seen)}"
            # its scheduler (its address on stderr) and a worker process were seen
            port = int(log.split(" worker(s) at ")[1].split(";")[0].rsplit(":", 1)[1])
            assert port in {s[2] for s in seen}, sorted(seen)
            assert len({s[0] for s in seen}) >= 2, sorted(seen)


def _documented(marker: str) -> list[str]:
    """The commands of the ```sh block of docs/studies.md holding ``marker`` (a line ending
    in a backslash goes on on the next), comments dropped."""
    text = (ROOT / "docs" / "studies.md").read_text()
    block = next(b.split("```")[0] for b in text.split("```sh\n")[1:] if marker in b)
    lines = [shlex.split(line, comments=True) for line in block.replace("\\\n", " ").splitlines()]
    return [shlex.join(a) for a in lines if a]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _up(proc, log: Path, words: str, limit: float = LIMIT) -> None:
    """Wait until ``log`` (the process's output) holds ``words``: the server is listening.
    The process ending first, or no such line within ``limit`` s, fails with its log."""
    deadline = time.monotonic() + limit
    while words not in log.read_text(errors="replace"):
        assert proc.poll() is None, f"it ended (exit {proc.returncode}):\n{log.read_text()}"
        assert time.monotonic() < deadline, f"no {words!r} after {limit:g} s:\n{log.read_text()}"
        time.sleep(0.1)


def _run_documented(tmp_path, dist_system, commands: list[str], files: dict[str, str],
                    inside: dict[str, str], security, address) -> None:
    """Start the documented scheduler and worker (``dask ...``), check their sockets once the
    workers are up, run the documented ``deburr sweep`` on a two-case study, and check the
    sockets again. An argument named in ``files`` is replaced by its value, the keys of
    ``inside`` (hosts, ports) within an argument by theirs; ``address(scheduler)``: the
    scheduler's address."""
    import distributed
    dask = str(DASK if DASK.exists() else shutil.which("dask"))
    study = write_study(tmp_path, STUDY)
    files = {**files, "STUDY.toml": str(study), "DIR": str(tmp_path / "out")}

    def args(line: str) -> list[str]:
        out = []
        for a in shlex.split(line):
            if a in files:
                a = files[a]
            else:
                for k, v in inside.items():
                    a = a.replace(k, v)
            out.append(a)
        return out
    dasks = [args(c) for c in commands if c.startswith("dask ")]
    sweep = [args(c) for c in commands if c.startswith("deburr sweep ")]
    assert [a[1] for a in dasks] == ["scheduler", "worker"] and len(sweep) == 1, commands
    with Started() as st:
        sched = st.popen([dask, *dasks[0][1:]], tmp_path / "scheduler.log")
        _up(sched, tmp_path / "scheduler.log", "Scheduler at:")
        addr = address(sched)
        worker = st.popen([dask, *dasks[1][1:]], tmp_path / "worker.log")
        try:
            with distributed.Client(addr, security=security, timeout="120s") as c:
                c.wait_for_workers(2, timeout=LIMIT)
        except (OSError, TimeoutError) as exc:
            raise AssertionError(f"no client at {addr} ({exc!r}); the scheduler's log:\n"
                                 f"{(tmp_path / 'scheduler.log').read_text()[-3000:]}\n"
                                 f"the worker's:\n{(tmp_path / 'worker.log').read_text()[-3000:]}")
        st.sample()
        assert sched.poll() is None and worker.poll() is None
        # the scheduler and its HTTP server; the nanny, and each worker and its HTTP server
        assert len(st.seen[sched.pid]) >= 2 and len(st.seen[worker.pid]) >= 5, st.seen
        assert int(addr.rsplit(":", 1)[1]) in {s[2] for s in st.seen[sched.pid]}
        line = [a.replace("tcp://127.0.0.1:PORT", addr) for a in sweep[0][2:]]
        assert cli.main(["sweep", *line, "--dist", str(dist_system), "--quiet"]) == 0
        assert _ok_rows(tmp_path / "out") == ["ok", "ok"]
        st.sample()
        for p, what in ((sched, "dask scheduler"), (worker, "dask worker")):
            _assert_loopback(st.seen[p.pid], what)


@pytest.mark.skipif(not DASK.exists() and shutil.which("dask") is None, reason="no dask CLI")
def test_documented_loopback_cluster_listens_on_loopback_only(tmp_path, base, dist_system):
    commands = _documented("--scheduler-file scheduler.json")
    sched_file = tmp_path / "scheduler.json"

    def address(sched):
        a = _scheduler_address(sched_file, sched)
        assert a.startswith("tcp://127.0.0.1:")
        return a
    _run_documented(tmp_path, dist_system, commands, {"scheduler.json": str(sched_file)}, {},
                    None, address)


@pytest.mark.skipif(not DASK.exists() and shutil.which("dask") is None, reason="no dask CLI")
@pytest.mark.skipif(shutil.which("openssl") is None, reason="needs the openssl CLI")
def test_documented_tls_cluster_on_loopback_listens_there_only(tmp_path, base, dist_system):
    commands = _documented("--protocol tls")
    assert any("--tls-ca-file" in c for c in commands if c.startswith("deburr sweep "))
    creds = _pki(tmp_path / "pki", "cluster")
    files = dict(zip(creds[::2], creds[1::2]))
    port = _free_port()
    paths = {"ca.pem": files["--tls-ca-file"], "node.pem": files["--tls-cert"],
             "node.key": files["--tls-key"]}
    inside = {"10.0.0.1": "127.0.0.1", "10.0.0.2": "127.0.0.1", "8786": str(port),
              "8787": str(_free_port())}
    security = command.security(argparse.Namespace(
        tls_ca_file=files["--tls-ca-file"], tls_cert=files["--tls-cert"],
        tls_key=files["--tls-key"]))
    _run_documented(tmp_path, dist_system, commands, paths, inside, security,
                    lambda sched: f"tls://127.0.0.1:{port}")
