"""The progress of a run: a bar in place on a terminal, a line every 10 % elsewhere."""
import io

from orchestration.simulate.progress import progress


class _Tty(io.StringIO):
    def isatty(self):
        return True


def _feed(show, n=1000):
    for k in range(1, n + 1):
        show(k / n)


def test_a_pipe_gets_a_line_every_ten_percent():
    s = io.StringIO()
    _feed(progress("run", s))
    lines = s.getvalue().splitlines()
    assert "\r" not in s.getvalue()
    assert [int(x.split(":")[1].split("%")[0]) for x in lines] == list(range(10, 101, 10))
    assert all(x.startswith("run: ") for x in lines)


def test_a_terminal_gets_the_bar_redrawn_in_place():
    s = _Tty()
    _feed(progress("run", s))
    text = s.getvalue()
    assert text.count("\r") == 101 and "100%" in text.split("\r")[-1]     # 0 ... 100 %
    assert text.count("\n") == 1


class _Clock:
    """A fake wall clock: each macro step costs ``cost`` s, a sleep advances it exactly."""

    def __init__(self, cost):
        self.now, self.cost, self.slept = 100.0, cost, []

    def step(self, i):
        self.now += self.cost[i] if isinstance(self.cost, list) else self.cost

    def sleep(self, dt):
        self.slept.append(dt)
        self.now += dt


def test_pacer_sleeps_to_real_time_and_counts_overruns():
    from orchestration.simulate.progress import Pacer

    # 10 macro steps of 0.1 s at real time: 0.02 s of work each, the 6th takes 0.25 s
    cost = [0.02] * 10
    cost[5] = 0.25
    clock = _Clock(cost)
    seen = []
    p = Pacer(1.0, 1.0, seen.append, clock=lambda: clock.now, sleep=clock.sleep)
    start = clock.now
    for k in range(1, 11):
        clock.step(k - 1)
        p(k / 10)
    rec = p.record()
    assert seen == [k / 10 for k in range(1, 11)]
    # the 6th ends 0.15 s after its deadline, the 7th (on time itself) still 0.07 s late
    assert rec["steps"] == 10 and rec["overruns"] == 2
    assert abs(rec["max_lateness_s"] - (0.25 - 0.1)) < 1e-9
    # the schedule is absolute: after the overrun the next steps catch up, and the run
    # ends at its last deadline, 0.9 s after the first step's end
    assert abs(clock.now - (start + 0.02 + 0.9)) < 1e-9
    # twice real time: half the wall time
    clock = _Clock(0.0)
    p = Pacer(2.0, 1.0, clock=lambda: clock.now, sleep=clock.sleep)
    t0 = clock.now
    for k in range(1, 11):
        p(k / 10)
    assert abs(clock.now - t0 - 0.45) < 1e-9 and p.overruns == 0


def test_pace_runs_the_scenario_at_real_time(tmp_path, dist_system, capsys):
    import json

    from orchestration.cli.main import main
    from orchestration.ssp.cell import PAPER_SCENARIO
    code = main(["simulate", str(PAPER_SCENARIO), "--dist", str(dist_system), "--out",
                 str(tmp_path), "--quiet", "--no-ablations", "--stop-time", "0.4",
                 "--pace", "2"])
    assert code == 0, capsys.readouterr().err
    full = json.loads((tmp_path / "paper_simulation.json").read_text())["variants"]["full"]
    assert full["pacing"]["steps"] == 120 and full["pacing"]["pace"] == 2.0
    # the first macro step starts the schedule: 119 steps of T / 2 after it
    assert full["stepping_wall_s"] >= 119 * (0.4 / 120) / 2
    assert main(["simulate", str(PAPER_SCENARIO), "--pace", "0"]) == 2
