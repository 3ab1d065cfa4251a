"""docs/hosts.md: every host and file we ship gives the paper scenario's figures there, or
stops at once naming the cause; the table says so, and is current (tests/hostruns.py runs
each host once per session)."""
from __future__ import annotations

import hostruns as H


def test_every_file_meets_the_paper_expectations_in_every_host_or_stops_naming_why(
        dist_system):
    """DeburringSystem.ssp, DeburringSystemNative.ssp and the system FMU meet every [expect]
    criterion of the paper scenario under Gauss-Seidel and Jacobi coupling, from the same
    file (no parameter set for the host); the sensed cell (Python or native) meets them under
    Gauss-Seidel and is refused at its first step in a Jacobi-type host, with that cause."""
    sensed = {"DeburringSystemSensed.ssp": "Sensors", "DeburringSystemSensedNative.ssp": "SensorsNative"}
    for host, file in H.PLAN:
        res = H.run(dist_system, host, file)
        if file in sensed and host != "deburr simulate, Gauss-Seidel":
            assert isinstance(res, H.Refused), (host, file)
            assert "a Jacobi-type host" in str(res) and sensed[file] in str(res), (host, str(res))
            row = H.row(dist_system, host, file)
            assert row.figures.startswith(f"stopped by {sensed[file]} at t = 0.003333 s"), row
            continue
        assert not isinstance(res, H.Refused), (host, file, str(res))
        assert H.failed_expectations(res) == [], (host, file)


def test_the_hosts_table_is_current(dist_system):
    """docs/hosts.md's table is what the hosts give now (python -m tests.hostruns dist)."""
    assert H.documented_table() == H.table(dist_system)
