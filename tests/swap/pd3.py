"""The FMI 3.0 PD controller of docs/swap.md (``pd_controller3.py``), built with pythonfmu3
as the page says, and its variant with arrays: ``tau`` an output and ``q_r``, ``dq_r``
inputs of dimension 2, connected element by element to the system's scalars."""
from __future__ import annotations

import subprocess
from pathlib import Path

from tests.swap.test_tutorial import BIN, blocks

#: the array variant: the doc's scalar registrations of tau, q_r and dq_r replaced
ARRAY_EDITS = [
    ("from pythonfmu3 import Fmi3Causality, Fmi3Slave, Fmi3Variability, Float64",
     "from pythonfmu3 import Dimension, Fmi3Causality, Fmi3Slave, Fmi3Variability, Float64"),
    ('INPUTS = ["q_r[1]", "q_r[2]", "dq_r[1]", "dq_r[2]"] \\\n    + ', "INPUTS = "),
    ("class PDController3(Fmi3Slave):", "class PDArrays3(Fmi3Slave):"),
    ("""        for i in range(2):
            self.register_variable(Float64(f"tau[{i + 1}]", causality=Fmi3Causality.output,
                                           getter=lambda i=i: self.tau[i]))""",
     """        for name in ("q_r", "dq_r"):
            self.u.update({f"{name}[1]": 0.0, f"{name}[2]": 0.0})
            self.register_variable(Float64(
                name, causality=Fmi3Causality.input, dimensions=[Dimension(start="2")],
                getter=lambda n=name: [self.u[f"{n}[1]"], self.u[f"{n}[2]"]],
                setter=lambda v, n=name: self.u.update({f"{n}[1]": v[0], f"{n}[2]": v[1]})))
        self.register_variable(Float64("tau", causality=Fmi3Causality.output,
                                       dimensions=[Dimension(start="2")],
                                       getter=lambda: list(self.tau)))"""),
    ("    def _get_fmu_state(self):", "    def _unused_get_fmu_state(self):"),
    ("    def _set_fmu_state(self, state):", "    def _unused_set_fmu_state(self, state):"),
]


def source(array: bool = False) -> str:
    """The page's FMI 3.0 controller (``array``: its array variant)."""
    text = next(b for b in blocks("python") if b.startswith("# pd_controller3.py"))
    if array:
        for old, new in ARRAY_EDITS:
            assert old in text, old
            text = text.replace(old, new)
        text = text.replace("# pd_controller3.py", "# pd_arrays3.py", 1)
    return text


def build_pd3(where: Path, array: bool = False) -> Path:
    """``where/PDController3.fmu`` (``array``: ``where/PDArrays3.fmu``), built with
    `pythonfmu3 build -f ... --handle-state --serialize-state`."""
    where.mkdir(parents=True, exist_ok=True)
    name = "pd_arrays3.py" if array else "pd_controller3.py"
    (where / name).write_text(source(array))
    subprocess.run([str(BIN / "pythonfmu3"), "build", "-f", name, "-d", str(where),
                    "--handle-state", "--serialize-state"],
                   cwd=where, check=True, capture_output=True)
    return where / ("PDArrays3.fmu" if array else "PDController3.fmu")
