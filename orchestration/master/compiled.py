"""The compiled stepping loop: :class:`Master`'s transfer plans (:mod:`.plan`) carried out in
C (``loop.c``) on the FMUs' own FMI 2.0 functions, the library ``deburr build`` compiles
beside this file (:data:`LIBRARY`; ``orchestration/build/loop.py``).

fmpy loads and instantiates the FMUs; :class:`Program` lays every phase's plan out in C
structures holding the functions' addresses, the ``fmi2Component`` pointers and the plans'
own ctypes buffers, and :func:`run` steps in chunks: the C loop runs up to a chunk's end (a
wall-time budget, a full row buffer, the stop time) and writes the recorded rows into a
NumPy buffer; Python runs only between chunks (the rows to the recorder, progress, pending
interruptions, the failures' messages). The calls, their order and their arguments are
those of :meth:`Master.advance`, the reference path: the two give the same results bit for
bit (``tests/master/test_compiled_loop.py``).

The loop is used when the library is built from this ``loop.c`` and every FMU is FMI 2.0
co-simulation called directly (:func:`unsupported` says why not otherwise: the master then
steps in Python, :attr:`Master.stepping`).
"""
from __future__ import annotations

import ctypes
import hashlib
from pathlib import Path

import numpy as np

from fmpy import sharedLibraryExtension

from . import aborts

HERE = Path(__file__).resolve().parent
#: the C sources of the library (the loop, its structures, the CSV text of its rows)
SOURCES = (HERE / "loop.h", HERE / "loop.c", HERE / "rows.c")
#: the library ``deburr build`` compiles from :data:`SOURCES`
LIBRARY = HERE / f"loop{sharedLibraryExtension}"

#: wall seconds of one chunk: how late progress, a pending interruption and the recorder
#: see the loop at most (unless one micro step takes longer)
BUDGET = 0.02
#: bytes of the row buffer (its rows go to the recorder when it is full)
ROW_BYTES = 1 << 21

# what ended a chunk, and which call failed (loop.c)
DONE, YIELD, STOPPED, TIMEOUT, STATUS, NONFINITE = range(6)
_WHAT = {0: ("getReal", "fmi2GetReal"), 1: ("setReal", "fmi2SetReal"),
         2: ("doStep", "fmi2DoStep"), 3: ("getReal", "fmi2GetReal")}

_p = ctypes.c_void_p
_i32, _i64, _f64 = ctypes.c_int32, ctypes.c_int64, ctypes.c_double


class _Run(ctypes.Structure):
    _fields_ = [("set", _i32), ("i", _i32), ("j", _i32), ("k", _i32)]


class _Read(ctypes.Structure):
    _fields_ = [("component", _p), ("fn", _p), ("vrs", _p), ("buf", _p), ("n", _i64),
                ("seen", _i64), ("src", _i32), ("first_run", _i32), ("n_runs", _i32),
                ("pad", _i32)]


class _Set(ctypes.Structure):
    _fields_ = [("component", _p), ("fn", _p), ("vrs", _p), ("buf", _p), ("n", _i64),
                ("dst", _i32), ("dirty", _i32)]


class _Step(ctypes.Structure):
    _fields_ = [("component", _p), ("fn", _p), ("h", _f64), ("inst", _i32), ("pad", _i32)]


class _Phase(ctypes.Structure):
    _fields_ = [("first_action", _i32), ("n_actions", _i32), ("first_step", _i32),
                ("n_steps", _i32), ("first_row", _i32), ("n_rows", _i32)]


class _Program(ctypes.Structure):
    _fields_ = [("n_phases", _i64), ("n_instances", _i64), ("n_columns", _i64),
                ("t0", _f64), ("h_micro", _f64), ("timeout", _f64), ("alarm", _i64),
                ("phases", _p), ("actions", _p), ("reads", _p), ("sets", _p), ("runs", _p),
                ("steps", _p), ("rows", _p), ("row_len", _p), ("samples", _p),
                ("n_samples", _i64), ("changes", _p), ("stop", _p)]


class _Outcome(ctypes.Structure):
    _fields_ = [("m", _i64), ("rows", _i64), ("code", _i32), ("what", _i32),
                ("index", _i32), ("status", _i32)]


#: the structures in the order of loop.c's dl_size
_STRUCTS = (_Program, _Read, _Set, _Step, _Phase, _Run, _Outcome)
#: loop.c's DL_LAYOUT
LAYOUT = 1


def source_hash() -> str:
    """The fingerprint of :data:`SOURCES` the library is built with (``-DDL_SOURCE``)."""
    h = hashlib.sha256()
    for f in SOURCES:
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


_LIB: list = []


def library():
    """``(lib, why)``: the loaded library, or None and why it cannot be used (not built,
    built from other sources, of another layout). Loaded once per process (a library not
    usable is looked for again at the next call: the build may have made it since)."""
    if _LIB:
        return _LIB[0], None
    lib, why = _load()
    if lib is not None:
        _LIB.append(lib)
    return lib, why


def _load():
    if not LIBRARY.exists():
        return None, (f"the compiled stepping loop is not built ({LIBRARY.name}: `deburr "
                      "build` compiles it, with a C compiler)")
    try:
        lib = ctypes.CDLL(str(LIBRARY))
        lib.dl_source.restype = ctypes.c_char_p
        lib.dl_layout.restype = _i64
        lib.dl_size.restype = _i64
        lib.dl_size.argtypes = [_i32]
        built = lib.dl_source().decode()
    except (OSError, AttributeError) as exc:
        return None, f"the compiled stepping loop {LIBRARY} cannot be loaded: {exc}"
    try:
        mine = source_hash()
    except OSError:             # installed without its sources: its layout says
        mine = built
    sizes = [lib.dl_size(i) for i in range(len(_STRUCTS))]
    if built != mine or lib.dl_layout() != LAYOUT or sizes != [ctypes.sizeof(s) for s in _STRUCTS]:
        return None, (f"the compiled stepping loop {LIBRARY.name} is built from other sources: "
                      "run `deburr build`")
    lib.dl_now.restype = _f64
    lib.dl_now.argtypes = []
    lib.dl_run.restype = ctypes.c_int
    lib.dl_run.argtypes = [_p, _i64, _i64, _i64, _i32, _p, _i64, _f64, _p]
    lib.dl_finish.restype = ctypes.c_int
    lib.dl_finish.argtypes = [_p, _i64, _p, _p]
    lib.dl_csv.restype = _i64
    lib.dl_csv.argtypes = [_p, _i64, _i64, _p, _i64]
    return lib, None


def csv_text(rows: np.ndarray) -> memoryview | None:
    """Rows of doubles as the CSV recorder's lines (``%.17g``, comma separated), made by the
    library (rows.c), in a buffer reused by the next call; None when the library is not
    available."""
    lib, _ = library()
    if lib is None:
        return None
    rows = np.ascontiguousarray(rows, dtype=np.float64)
    n, width = rows.shape
    cap = n * width * 25 + 64          # 25 bytes a value at most, and the copies' slack
    if len(_TEXT[0]) < cap:
        _TEXT[0] = np.empty(cap, dtype=np.uint8)
    size = lib.dl_csv(rows.ctypes.data, n, width, _TEXT[0].ctypes.data, cap)
    if size < 0:
        raise RuntimeError("the CSV text of the rows does not fit its buffer")
    return memoryview(_TEXT[0])[:size]


#: the text buffer of :func:`csv_text`, reused
_TEXT = [np.empty(0, dtype=np.uint8)]


def unsupported(master) -> str | None:
    """Why the compiled loop cannot step this master's FMUs (None: it can)."""
    lib, why = library()
    if lib is None:
        return why
    for name, inst in master.instances.items():
        if name in master.solvers:
            return (f"{name} is a Model Exchange FMU the master integrates in Python: the "
                    "compiled loop steps FMI 2.0 co-simulation FMUs")
        if inst.version != "2.0":
            return (f"{name} is an FMI {inst.version} FMU: the compiled loop steps FMI 2.0 "
                    "co-simulation FMUs")
        calls = master._plans.calls[name]
        if not getattr(calls, "direct", False) or not all(
                isinstance(f, ctypes._CFuncPtr) for f in (calls._get, calls._set, calls._step)):
            return (f"{name}'s FMI calls go through fmpy or Python (its call logger is set or "
                    "an FMI function of it replaced): the compiled loop calls the library's own")
    return None


def _address(fn) -> int:
    return ctypes.cast(fn, ctypes.c_void_p).value


class Program:
    """Every phase's plan of ``master`` (its :class:`.plan.Plans`, all phases made now) in
    the C structures of loop.c. The plans' read and set objects and this program share
    their ctypes buffers; the read, set and change counts are copied in (:meth:`load`) and
    back (:meth:`store`) around each compiled run, so that Python's transfers (the initial
    exchange, :meth:`Master.sync`) and the C loop's go on from each other."""

    def __init__(self, lib, master):
        self.lib = lib
        plans = master._plans
        self.plans = plans
        N = master.N
        names = list(plans.calls)
        idx = {n: i for i, n in enumerate(names)}
        phases = [plans.for_phase(p, rec) for p in range(N) for rec in (False, True)]
        # every read and set object of the plans, each once
        self.read_objs = list(plans._reads.values())
        self.set_objs = list(plans._sets.values())
        r_idx = {id(r): i for i, r in enumerate(self.read_objs)}
        s_idx = {id(s): i for i, s in enumerate(self.set_objs)}
        runs, reads = [], (_Read * max(1, len(self.read_objs)))()
        for i, r in enumerate(self.read_objs):
            c = reads[i]
            c.component, c.fn = r.args[0].value, _address(r.fn)
            c.vrs, c.buf, c.n = ctypes.addressof(r.args[1]), ctypes.addressof(r.buf), r.n
            c.src, c.first_run, c.n_runs = idx[r.src], len(runs), len(r.runs)
            runs += [(s_idx[id(st)], a, b, k) for st, a, b, k in r.runs]
        sets = (_Set * max(1, len(self.set_objs)))()
        for i, s in enumerate(self.set_objs):
            c = sets[i]
            c.component, c.fn = s.args[0].value, _address(s.fn)
            c.vrs, c.buf, c.n, c.dst = ctypes.addressof(s.args[1]), ctypes.addressof(s.buf), \
                s.n, idx[s.dst]
        run_arr = (_Run * max(1, len(runs)))(*[_Run(*r) for r in runs])
        actions, steps, rows, row_len = [], [], [], []
        ph_arr = (_Phase * len(phases))()
        k_of = {n: len(v) for n, v in master._record_vrs.items()}
        for i, ph in enumerate(phases):
            c = ph_arr[i]
            c.first_action, c.n_actions = len(actions), len(ph.actions)
            actions += [r_idx[id(obj)] if is_read else -1 - s_idx[id(obj)]
                        for is_read, obj, _ in ph.actions]
            c.first_step, c.n_steps = len(steps), len(ph.steps)
            for st in ph.steps:
                steps.append(_Step(st.component.value, _address(st.fn), st.h.value,
                                   idx[st.name]))
            if ph.rows is None:
                c.first_row, c.n_rows = 0, -1
            else:
                c.first_row, c.n_rows = len(rows), len(ph.rows)
                rows += [r_idx[id(r)] for r in ph.rows]
                row_len += [k_of[r.src] for r in ph.rows]
        # the recorded outputs read apart (Master.sample): each component's, in column order
        self._sample_vrs = []
        samples = (_Read * max(1, len(master._record_vrs)))()
        for i, (cname, vrs) in enumerate(master._record_vrs.items()):
            calls = plans.calls[cname]
            arr = (ctypes.c_uint * len(vrs))(*vrs)
            self._sample_vrs.append(arr)
            c = samples[i]
            c.component, c.fn = calls.component.value, _address(calls._get)
            c.vrs, c.n, c.src = ctypes.addressof(arr), len(vrs), idx[cname]
        self.names = names
        self.changes = (_i64 * len(names))()
        self.n_columns = sum(k_of.values())
        prog = self.prog = _Program()
        prog.n_phases, prog.n_instances, prog.n_columns = N, len(names), self.n_columns
        prog.t0, prog.h_micro = master.spec.start_time, master.h_micro
        prog.timeout = master.step_timeout or 0.0
        self._keep = [reads, sets, run_arr, ph_arr, samples,
                      (ctypes.c_int32 * max(1, len(actions)))(*actions),
                      (_Step * max(1, len(steps)))(*steps),
                      (ctypes.c_int32 * max(1, len(rows)))(*rows),
                      (ctypes.c_int32 * max(1, len(row_len)))(*row_len)]
        self.reads, self.sets = reads, sets
        prog.reads, prog.sets = ctypes.addressof(reads), ctypes.addressof(sets)
        prog.runs, prog.phases = ctypes.addressof(run_arr), ctypes.addressof(ph_arr)
        prog.samples, prog.n_samples = ctypes.addressof(samples), len(master._record_vrs)
        prog.actions, prog.steps, prog.rows, prog.row_len = (ctypes.addressof(a)
                                                             for a in self._keep[5:])
        prog.changes = ctypes.addressof(self.changes)
        prog.stop = ctypes.addressof(aborts.STOP)
        self.ref = ctypes.byref(prog)

    def load(self):
        """The plans' read, set and change counts into the C structures."""
        for i, r in enumerate(self.read_objs):
            self.reads[i].seen = -1 if r.seen is None else r.seen
        for i, s in enumerate(self.set_objs):
            self.sets[i].dirty = int(s.dirty)
        for i, n in enumerate(self.names):
            self.changes[i] = self.plans.changes[n]

    def store(self):
        """The C structures' counts back into the plans (and each read's last values)."""
        for i, r in enumerate(self.read_objs):
            seen = self.reads[i].seen
            if seen >= 0 and seen != r.seen:
                r.seen, r.vals = seen, r.buf[:]
        for i, s in enumerate(self.set_objs):
            s.dirty = bool(self.sets[i].dirty)
        for i, n in enumerate(self.names):
            self.plans.changes[n] = self.changes[i]


def _hand_rows(recorder, block: np.ndarray):
    """Rows ``[t, columns...]`` to the recorder: at once where it takes a block, else row by
    row, as Python floats."""
    if not len(block):
        return
    take = getattr(recorder, "sample_rows", None)
    if take is not None:
        take(block)
        return
    for row in block.tolist():
        recorder.sample(row[0], row[1:])


def run(master, prog: Program, n_total: int, recorder, every: int, progress, alarm):
    """Step ``master`` from its micro step to ``n_total`` with the compiled loop (see
    :meth:`Master.run`, whose contract this is), the rows to ``recorder`` every ``every``
    micro steps and at the end. A failure raises as the Python loop does, after the rows
    computed before it went to the recorder."""
    lib, N = prog.lib, master.N
    width = 1 + prog.n_columns
    cap = max(1, ROW_BYTES // (8 * width)) if recorder is not None else 0
    rows = np.zeros((max(cap, 1), width)) if recorder is not None else None
    rows_at = rows.ctypes.data if rows is not None else None
    out = _Outcome()
    # a progress callback that paces the run (Pacer) sees every macro step
    per_step = bool(getattr(progress, "every_step", False))
    prog.load()
    prog.prog.alarm = int(alarm.active)
    try:
        while master.m < n_total:
            if aborts.PENDING:
                raise aborts.take_pending()
            end = n_total if not per_step else min(n_total, (master.m // N + 1) * N)
            out.rows = 0
            try:
                code = lib.dl_run(prog.ref, master.m, end, every, recorder is not None,
                                  rows_at, cap, BUDGET, ctypes.byref(out))
            except aborts.StepTimeout:
                # the timer ran out in native code, its handler raising on the way out: the
                # loop's own check names the macro step that overran, if it saw it
                if out.code != TIMEOUT:
                    raise
                aborts.take_pending()
                code = TIMEOUT
            finally:        # a signal handler raising on the way out: the rows so far kept
                master.m = out.m
                master.t = master.time_at(out.m)
                if out.rows:
                    _hand_rows(recorder, rows[:out.rows])
            if progress is not None and (master.m % N == 0 or master.m == n_total):
                progress(master.m / n_total)
            if code in (DONE, YIELD):
                continue
            _raise(master, prog, code, out, rows[out.rows] if rows is not None else None)
        if recorder is not None:
            code = lib.dl_finish(prog.ref, master.m, rows_at, ctypes.byref(out))
            if code != DONE:
                _raise(master, prog, code, out, rows[0])
            _hand_rows(recorder, rows[:1])
    finally:
        prog.store()


def _raise(master, prog: Program, code: int, out: _Outcome, row):
    """The error of a chunk that ended with ``code``, as the Python loop raises it (``row``:
    the row being recorded, where a failed read apart left its values)."""
    from .instance import status_error
    if code == STOPPED:
        pending = aborts.take_pending()      # clears the flag too
        if pending is not None:
            raise pending
        return
    if code == TIMEOUT:          # in native code, where no signal handler runs
        master._overran(master.time_at((out.m - 1) // master.N * master.N))
    t = master.time_at(out.m)
    what, fname = _WHAT[out.what]
    if out.what == 0:
        r = prog.read_objs[out.index]
        name, vrs, vals = r.src, r.vrs, r.buf[:]
    elif out.what == 1:
        name = prog.set_objs[out.index].dst
    elif out.what == 2:
        name = prog.names[prog._keep[6][out.index].inst]
    else:
        name = list(master._record_vrs)[out.index]
        vrs = master._record_vrs[name]
        start = 1 + sum(len(v) for v in list(master._record_vrs.values())[:out.index])
        vals = row[start:start + len(vrs)].tolist()
    if code == NONFINITE:
        master._nonfinite(name, vrs, vals, t)
    master._fail(name, what, status_error(fname, out.status), t)
