"""The stepping loop's batched exchange plan (``plan.Plans.phase``) on a system made for
it, without FMUs: one read per source and one set per destination where the feedthrough
dependencies allow it, the order of the one-connection-at-a-time exchange where they do
not (a source whose read outputs sit on both sides of another component's feedthrough)."""
from __future__ import annotations

from types import SimpleNamespace

from orchestration.master import plan as P
from orchestration.ssp import wiring as W


def _var(name, vr, causality, depends=None):
    return W.Var(name, vr, "Real", causality, "continuous", None, 0.0, depends)


def _master(algorithm="gauss-seidel"):
    """S: input x, outputs a (depends on x) and b (on nothing); D: input u, output y
    (depends on u). Connections S.b -> D.u, D.y -> S.x: no algebraic loop, but a read of
    S's a and b together must come both before D's set (b) and after S's set (a)."""
    S = W.ModelInfo(path=None, md=None, vars={"x": _var("x", 0, "input"),
                                              "a": _var("a", 1, "output", ["x"]),
                                              "b": _var("b", 2, "output", [])})
    D = W.ModelInfo(path=None, md=None, vars={"u": _var("u", 0, "input"),
                                              "y": _var("y", 1, "output", ["u"])})
    spec = SimpleNamespace(connections=[("S", "b", "D", "u"), ("D", "y", "S", "x")])
    models = {"S": S, "D": D}
    lv = W.levels(spec, models)
    calls = {n: SimpleNamespace(component=f"fmu {n}", get_real=None, set_real=None, do_step=None,
                                size=int, real=float, flag=int) for n in ("S", "D")}
    exchanges = [P.Exchange("S", [2], "D", [0], lv[("S", "b")]),
                 P.Exchange("D", [1], "S", [0], lv[("D", "y")])]
    assert exchanges == P.exchanges(spec, models)
    return P.Plans(models, exchanges, calls, every={"S": 1, "D": 1}, h={"S": 0.1, "D": 0.1},
                   record_vrs={"S": [1, 2], "D": [1]},
                   gauss_seidel=algorithm == "gauss-seidel")


def _order(actions):
    return [("get" if is_read else "set", a.src if is_read else a.dst, list(a.vrs))
            for is_read, a, *_ in actions]


def test_merged_reads_and_sets_follow_the_feedthrough():
    m = _master()
    actions, steps, rows = m.phase(0, False)
    assert _order(actions) == [("get", "S", [2]), ("set", "D", [0]), ("get", "D", [1]),
                               ("set", "S", [0])]
    assert rows is None and [n for n, *_ in steps] == ["S", "D"]


def test_a_read_that_cannot_be_merged_falls_back_to_the_level_order():
    m = _master()
    assert m.merged(m.exchanges, record=True) is None
    actions, _, rows = m.phase(0, True)
    # level by level, as Master._exchange: S.b -> D.u, then D.y -> S.x; the recorded
    # columns are read apart, after the exchange (rows None: Master.sample)
    assert _order(actions) == [("get", "S", [2]), ("set", "D", [0]), ("get", "D", [1]),
                               ("set", "S", [0])]
    assert rows is None


def test_recorded_columns_ride_on_the_exchange_reads():
    m = _master()
    m.models["S"].vars["a"].depends = []       # a no longer depends on x: S read once
    m = P.Plans(m.models, m.exchanges, m.calls, m.every, m.h, m.record_vrs, m.gauss_seidel)
    actions, _, rows = m.phase(0, True)
    assert _order(actions) == [("get", "S", [1, 2]), ("set", "D", [0]), ("get", "D", [1]),
                               ("set", "S", [0])]
    assert [r.src for r in rows] == ["S", "D"]
    runs = {a.src: [(st.dst, i, j, k) for st, i, j, k in a.runs] for r, a, *_ in actions if r}
    assert runs == {"S": [("D", 1, 0, 1)], "D": [("S", 0, 0, 1)]}


def test_jacobi_reads_every_source_before_any_set():
    m = _master("jacobi")
    actions, _, rows = m.phase(0, True)
    kinds = [k for k, _, _ in _order(actions)]
    assert kinds == ["get", "get", "set", "set"] and rows is None
