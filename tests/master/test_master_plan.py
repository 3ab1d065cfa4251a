"""The stepping loop's batched exchange plan (``plan.Plans.phase``) on a system made for
it, without FMUs: one read per source and one set per destination where the feedthrough
dependencies allow it, the order of the one-connection-at-a-time exchange where they do
not (a source whose read outputs sit on both sides of another component's feedthrough)."""
from __future__ import annotations

from types import SimpleNamespace

from orchestration.master import plan as P
from orchestration.master.instance import Calls2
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
    # an instance's FMI 2.0 calls without an FMU: fmpy's per-call functions (a call logger is
    # set), here None
    calls = {n: Calls2(SimpleNamespace(fmiCallLogger=print, component=f"fmu {n}",
                                       fmi2GetReal=None, fmi2SetReal=None, fmi2DoStep=None))
             for n in ("S", "D")}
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


def test_an_fmi3_array_is_read_once_and_its_elements_copied_where_they_go():
    """S (FMI 3.0): output array tau (vr 5, 2 elements); D: inputs p, q. tau[2] -> D.p and
    tau[1] -> D.q: one fmi3GetFloat64 of vr 5 with 2 values, copied crosswise."""
    from orchestration.master.instance import Calls3

    def el(i):
        return W.Var(f"tau[{i + 1}]", 5, "Real", "output", "continuous", None, None, [],
                     index=i, fmi_type="Float64")
    S = W.ModelInfo(path=None, md=None, vars={"tau[1]": el(0), "tau[2]": el(1)})
    D = W.ModelInfo(path=None, md=None, vars={"p": _var("p", 0, "input"),
                                              "q": _var("q", 1, "input")})
    spec = SimpleNamespace(connections=[("S", "tau[2]", "D", "p"), ("S", "tau[1]", "D", "q")])
    models = {"S": S, "D": D}
    fmu3 = SimpleNamespace(fmiCallLogger=print, component="fmu S",
                           **{n: None for n in ("fmi3GetFloat64", "fmi3SetFloat64",
                                                "fmi3GetFloat32", "fmi3SetFloat32",
                                                "fmi3DoStep")})
    calls = {"S": Calls3(fmu3, S),
             "D": Calls2(SimpleNamespace(fmiCallLogger=print, component="fmu D",
                                         fmi2GetReal=None, fmi2SetReal=None, fmi2DoStep=None))}
    exchanges = P.exchanges(spec, models)
    assert exchanges[0].src_vrs == [(5, 1), (5, 0)]
    m = P.Plans(models, exchanges, calls, every={"S": 1, "D": 1}, h={"S": 0.1, "D": 0.1},
                record_vrs={"S": [(5, 0), (5, 1)]}, gauss_seidel=True)
    actions, steps, rows = m.phase(0, True)
    read = actions[0].obj
    assert read.vrs == [(5, 0), (5, 1)] and list(read.args[1]) == [5]
    assert (read.args[2], read.args[4]) == (1, 2)          # one value reference, two values
    assert [(st.dst, i, j, k) for st, i, j, k in read.runs] == [("D", 1, 0, 1), ("D", 0, 1, 1)]
    assert rows == [read]                                  # the recorded columns ride on it
    assert steps[0].flags is not None and steps[1].flags is None
