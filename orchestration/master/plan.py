"""The transfer-plan compiler: what each micro step of the stepping loop reads, sets and
steps, as batched fmi2GetReal / fmi2SetReal (FMI 3.0: fmi3GetFloat64 / fmi3SetFloat64)
calls into ctypes buffers made once; the calls themselves are compiled per FMI version by
the instance layer (:class:`.instance.Calls2`, :class:`.instance.Calls3`).

Per phase ``m mod N`` (components communicate every ``N / divisor`` micro steps) the plan
holds one read per source and one set per destination, ordered so that each direct
feedthrough is respected. ``gauss-seidel``: a source is read after the inputs its read
outputs depend on are set (ModelStructure dependencies), a destination set after all its
sources are read, so a direct-feedthrough output is computed from inputs of the same
instant. ``jacobi``: every source is read before any input is set (one communication step
of delay through feedthrough paths, as libcosim's fixed-step algorithm). Where one read per
source cannot respect the order, reads and sets are made per dependency level instead (the
order of the one-connection-at-a-time exchange, :meth:`Master._exchange`).
"""
from __future__ import annotations

import ctypes
from dataclasses import dataclass
from typing import NamedTuple

from ..ssp.wiring import ModelInfo, levels
from .instance import Batch, Calls2, Calls3


@dataclass
class Exchange:
    """One connection group: outputs of ``src`` to inputs of ``dst``, by their keys
    (:attr:`Var.key`: value references; (vr, index) for an FMI 3.0 array's elements)."""
    src: str
    src_vrs: list[int]
    dst: str
    dst_vrs: list[int]
    level: int


def exchanges(spec, models: dict[str, ModelInfo]) -> list[Exchange]:
    """The connections grouped per (dependency level of the source, source, destination),
    in that order: the order of the one-connection-at-a-time exchange."""
    lv = levels(spec, models)
    groups = {}
    for sc, sv, ec, ev in spec.connections:
        g = groups.setdefault((lv[(sc, sv)], sc, ec), ([], []))
        g[0].append(models[sc].vars[sv].key)
        g[1].append(models[ec].vars[ev].key)
    return [Exchange(sc, s, ec, d, level) for (level, sc, ec), (s, d) in sorted(groups.items())]


class Read:
    """One batched read of a source in the stepping loop: every output it gives at that
    point (to the due destinations and, on a recorded point, to the recorder) in one call,
    ``fn(*args)``; ``vrs`` the keys of the values in ``buf``, in order; ``runs`` copy slices
    of the values into the destinations' input buffers."""
    __slots__ = ("src", "vrs", "fn", "args", "buf", "n", "runs", "seen", "vals")

    def __init__(self, src: str, batch: Batch):
        self.src, self.vrs, self.n = src, batch.keys, len(batch.keys)
        self.fn, self.args, self.buf = batch.fn, batch.args, batch.buf
        self.runs: list = []      # (Set, first index here, first index there, length)
        self.seen: int | None = None    # the source's change count at the last read
        self.vals: list[float] = []     # the values of the last read


class Set:
    """The batched set of every connected input of one destination, ``fn(*args)``."""
    __slots__ = ("dst", "vrs", "fn", "args", "buf", "n", "dirty", "where")

    def __init__(self, dst: str, batch: Batch):
        self.dst, self.vrs, self.n = dst, batch.keys, len(batch.keys)
        self.fn, self.args, self.buf = batch.fn, batch.args, batch.buf
        self.where = {vr: i for i, vr in enumerate(self.vrs)}
        self.dirty = True         # a source's new values are in buf, not yet set


class Action(NamedTuple):
    """A plan entry: a read or a set and its call, ``fn(*obj.args)``."""
    is_read: bool
    obj: Read | Set
    fn: object


class Step(NamedTuple):
    """A due component's doStep: name, component, communication step, the function,
    ``fn(component, real(t), h, no_prior, *extra)``, the step ``h`` and ``no_prior`` (True)
    made as the function takes them, and FMI 3.0's doStep outputs (``flags``, None for an
    FMI 2.0 FMU; see :class:`.instance.StepCall`)."""
    name: str
    component: object
    h: object
    fn: object
    real: object
    no_prior: object
    extra: tuple
    flags: tuple | None


class Phase(NamedTuple):
    """What a micro step of one phase does. ``rows``: the reads whose first values are the
    recorded columns, in column order (None: the recorded columns are read apart)."""
    actions: list[Action]
    steps: list[Step]
    rows: list[Read] | None


def _runs(pairs):
    """(i, j) index pairs -> maximal runs (i0, j0, length) of consecutive i and j."""
    out = []
    for i, j in pairs:
        if out and out[-1][0] + out[-1][2] == i and out[-1][1] + out[-1][2] == j:
            out[-1][2] += 1
        else:
            out.append([i, j, 1])
    return [tuple(r) for r in out]


class Plans:
    """The stepping loop's plans of one system, made per phase on first use. One set
    object per destination (all its connected inputs, whichever phase) and one read object
    per (source, outputs, destinations' slots), shared by the phases, so that a source
    read at one phase is not read again at the next unless it changed (``changes``).

    ``calls``: each instance's FMI functions, in the components' order; ``every``: micro
    steps between a component's communication points; ``h``: its communication step;
    ``record_vrs``: component -> its recorded outputs (column order)."""

    def __init__(self, models: dict[str, ModelInfo], exchanges: list[Exchange],
                 calls: dict[str, Calls2 | Calls3], every: dict[str, int], h: dict[str, float],
                 record_vrs: dict[str, list[int]], gauss_seidel: bool):
        self.models, self.exchanges, self.calls = models, exchanges, calls
        self.every, self.h, self.record_vrs = every, h, record_vrs
        self.gauss_seidel = gauss_seidel
        #: per instance, how often it stepped or had inputs set (its outputs may then change)
        self.changes: dict[str, int] = {n: 0 for n in calls}
        into: dict[str, list[int]] = {}
        for ex in exchanges:
            into.setdefault(ex.dst, []).extend(ex.dst_vrs)
        self._sets = {}
        for d, keys in into.items():
            batch = calls[d].write(keys)
            if sorted(batch.keys, key=repr) != sorted(keys, key=repr):
                raise ValueError(f"{d}: an FMI 3.0 array input connected in part")
            self._sets[d] = Set(d, batch)
        self._reads: dict[tuple, Read] = {}
        self._by_vr: dict[str, dict] = {}
        self._phases: dict[tuple[int, bool], Phase] = {}
        #: these plans laid out for the compiled loop (:class:`.compiled.Program`), once made
        self.program = None

    def for_phase(self, phase: int, record: bool) -> Phase:
        """The plan of a phase (made on first use, kept)."""
        plan = self._phases.get((phase, record))
        if plan is None:
            plan = self._phases[(phase, record)] = self.phase(phase, record)
        return plan

    def due(self, phase: int) -> set[str]:
        return {n for n, k in self.every.items() if phase % k == 0}

    def phase(self, phase: int, record: bool) -> Phase:
        """Compile the plan of phase ``m mod N`` (see the module doc); with ``record``, the
        reads give every recorded output too (Gauss-Seidel only: Jacobi's reads come before
        the sets, the recorded values after them)."""
        due = self.due(phase)
        exs = [ex for ex in self.exchanges if ex.dst in due]
        plan = self.merged(exs, record and self.gauss_seidel)
        if plan is None:
            plan = self._level_plan(exs), None
        actions, rows = plan
        steps = [Step(n, *c.step(self.h[n])) for n, c in self.calls.items() if n in due]
        return Phase(actions, steps, rows)

    def _action(self, is_read: bool, obj) -> Action:
        return Action(is_read, obj, obj.fn)

    def _wire(self, need: dict[str, list[int]], exs):
        """The read objects of ``need`` (source -> outputs to read) with the runs that copy
        their values into the destinations' set objects, and those set objects."""
        runs: dict[str, list] = {src: [] for src in need}
        slots = {src: self.calls[src].layout(keys) for src, keys in need.items()}
        sets = {}
        for ex in exs:
            st = sets[ex.dst] = self._sets[ex.dst]
            idx = {vr: i for i, vr in enumerate(slots[ex.src])}
            runs[ex.src].extend((ex.dst, *r) for r in _runs(
                [(idx[s], st.where[d]) for s, d in zip(ex.src_vrs, ex.dst_vrs)]))
        reads = {}
        for src, vrs in need.items():
            key = (src, tuple(vrs), tuple(runs[src]))
            rd = self._reads.get(key)
            if rd is None:
                rd = self._reads[key] = Read(src, self.calls[src].read(vrs))
                rd.runs = [(self._sets[d], i, j, k) for d, i, j, k in runs[src]]
            reads[src] = rd
        return reads, sets

    def _depends_on(self, cname: str, out_vrs, in_vrs) -> bool:
        """Does any of the outputs ``out_vrs`` of ``cname`` depend on an input in ``in_vrs``?"""
        m = self.models[cname]
        by_vr = self._by_vr.setdefault(cname, {v.key: v for v in m.vars.values()
                                               if v.type == "Real"})
        inputs = {by_vr[vr].name for vr in in_vrs}
        for vr in out_vrs:
            v = by_vr[vr]
            deps = v.depends if v.depends is not None else [i.name for i in m.inputs]
            if inputs.intersection(deps):
                return True
        return False

    @staticmethod
    def _needs(exs, first: dict[str, list[int]] | None = None) -> dict[str, list[int]]:
        """Source -> the outputs to read for ``exs`` (once each), after ``first``'s."""
        need = {c: list(vrs) for c, vrs in (first or {}).items()}
        for ex in exs:
            lst = need.setdefault(ex.src, [])
            lst.extend(vr for vr in dict.fromkeys(ex.src_vrs) if vr not in lst)
        return need

    def merged(self, exs, record: bool):
        """(actions, rows) with one read per source and one set per destination, or None
        where that cannot respect the feedthrough order."""
        reads, sets = self._wire(self._needs(exs, self.record_vrs if record else None), exs)
        if not self.gauss_seidel:
            return ([self._action(True, r) for r in reads.values()]
                    + [self._action(False, s) for s in sets.values()]), None
        before = {(True, n): set() for n in reads}
        before.update({(False, n): set() for n in sets})
        for ex in exs:
            before[(False, ex.dst)].add((True, ex.src))
        for n, rd in reads.items():
            if n in sets and self._depends_on(n, rd.vrs, sets[n].vrs):
                before[(True, n)].add((False, n))
        order = {n: i for i, n in enumerate(self.calls)}
        done, actions = set(), []
        while len(done) < len(before):
            ready = [a for a in before if a not in done and before[a] <= done]
            if not ready:
                return None               # one read per source cannot respect the order
            a = min(ready, key=lambda a: (not a[0], order[a[1]]))
            done.add(a)
            actions.append(self._action(a[0], reads[a[1]] if a[0] else sets[a[1]]))
        rows = [reads[c] for c in self.record_vrs] if record else None
        if rows is not None and any(r.vrs[:len(self.record_vrs[r.src])] != self.record_vrs[r.src]
                                    for r in rows):
            rows = None           # an FMI 3.0 array read in part: the columns read apart
        return actions, rows

    def _level_plan(self, exs):
        """Gauss-Seidel with reads per (source, dependency level) and sets per
        (destination, level), level by level: the order of :meth:`Master._exchange`."""
        actions = []
        for level in sorted({ex.level for ex in exs}):
            at = [ex for ex in exs if ex.level == level]
            reads, sets = self._wire(self._needs(at), at)
            actions += [self._action(True, r) for r in reads.values()]
            actions += [self._action(False, s) for s in sets.values()]
        return actions
