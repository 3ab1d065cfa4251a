"""TLS: a client with a certificate of the cluster's CA runs the study; one without a
certificate, or with one of another CA, is refused with a one-line error."""
from __future__ import annotations

import logging
import shutil
import subprocess

import pytest

from orchestration.cli import main as cli
from orchestration.sweep import results as R

from .conftest import write_study

pytestmark = pytest.mark.skipif(shutil.which("openssl") is None, reason="needs the openssl CLI")


def _pki(d, name):
    d.mkdir()
    run = lambda *a: subprocess.run(["openssl", *a], check=True, capture_output=True)  # noqa: E731
    run("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", str(d / "ca.key"),
        "-out", str(d / "ca.pem"), "-days", "1", "-subj", f"/CN={name} CA")
    run("req", "-newkey", "rsa:2048", "-nodes", "-keyout", str(d / "node.key"),
        "-out", str(d / "node.csr"), "-subj", "/CN=127.0.0.1")
    (d / "ext.cnf").write_text("subjectAltName=IP:127.0.0.1\n")
    run("x509", "-req", "-in", str(d / "node.csr"), "-CA", str(d / "ca.pem"), "-CAkey",
        str(d / "ca.key"), "-CAcreateserial", "-out", str(d / "node.pem"), "-days", "1",
        "-extfile", str(d / "ext.cnf"))
    return ["--tls-ca-file", str(d / "ca.pem"), "--tls-cert", str(d / "node.pem"),
            "--tls-key", str(d / "node.key")]


def test_tls_cluster_admits_only_its_certificates(tmp_path, base, dist_system, capsys):
    distributed = pytest.importorskip("distributed")
    from distributed.security import Security
    good, other = _pki(tmp_path / "good", "good"), _pki(tmp_path / "other", "other")
    g = dict(zip(good[::2], good[1::2]))
    sec = Security(tls_ca_file=g["--tls-ca-file"], tls_client_cert=g["--tls-cert"],
                   tls_client_key=g["--tls-key"], tls_scheduler_cert=g["--tls-cert"],
                   tls_scheduler_key=g["--tls-key"], tls_worker_cert=g["--tls-cert"],
                   tls_worker_key=g["--tls-key"], require_encryption=True)
    p = write_study(tmp_path, 'stop_time = 0.2\n[grid]\n"Controller.K_p" = [100, 200]\n')
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, host="127.0.0.1",
                                  protocol="tls://", security=sec, dashboard_address=None,
                                  silence_logs=logging.CRITICAL) as cluster:
        addr = cluster.scheduler_address
        assert addr.startswith("tls://")
        args = ["sweep", str(p), "--dist", str(dist_system), "--quiet", "--scheduler", addr]
        assert cli.main(args + ["--out", str(tmp_path / "ok")] + good) == 0
        assert [r["status"] for r in R.read_table(tmp_path / "ok" / "study.csv")] == ["ok"] * 2
        capsys.readouterr()
        for creds, words in (([], "needs --tls-ca-file"), (other, "cannot use")):
            assert cli.main(args + ["--out", str(tmp_path / "no")] + creds) == 2
            err = capsys.readouterr().err.splitlines()[-1]
            assert err.startswith("deburr: error: cannot use the Dask scheduler") and \
                words in err, err
            assert not (tmp_path / "no" / "cases").exists()
