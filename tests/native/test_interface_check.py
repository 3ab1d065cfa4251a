"""``deburr check-interface``: every difference of a deliberately altered copy (a renamed
input, a changed unit, a changed causality, a dropped output, another default), none for
Process vs ProcessNative; exit codes 3 and 0 (2 for a file that is not an FMU)."""
from __future__ import annotations

import re
import zipfile

import pytest

from orchestration.cli.main import main
from orchestration.validate import interface


def altered(src, dest, edits):
    """A copy of the FMU ``src`` whose modelDescription.xml has the (regex, replacement)
    edits applied (each must match)."""
    with zipfile.ZipFile(src) as z:
        entries = {i.filename: z.read(i.filename) for i in z.infolist()}
    md = entries["modelDescription.xml"].decode()
    for pattern, repl in edits:
        md, n = re.subn(pattern, repl, md, count=1)
        assert n == 1, pattern
    entries["modelDescription.xml"] = md.encode()
    with zipfile.ZipFile(dest, "w") as z:
        for name, data in entries.items():
            z.writestr(name, data)
    return dest


RENAME = (r'name="x_tip\[1\]"', 'name="x_tool[1]"')
UNIT = (r'(name="r_t" [^>]*>\s*<Real) unit="m"', r'\1 unit="mm"')


def test_renamed_input_and_changed_unit_are_reported(native_fmu, tmp_path):
    bad = altered(native_fmu, tmp_path / "Altered.fmu", [RENAME, UNIT])
    diffs = interface.compare(native_fmu, bad)
    assert "input x_tip[1] [m]: in ProcessNative.fmu only" in diffs
    assert "input x_tool[1] [m]: in Altered.fmu only" in diffs
    assert "r_t: unit m in ProcessNative.fmu, mm in Altered.fmu" in diffs
    # the outputs now depend on another set of inputs: reported for each one
    assert any(d.startswith("F_tip[1]: depends directly on") for d in diffs)
    assert len([d for d in diffs if "depends directly" in d]) == 22   # all but removed_volume


def test_causality_variability_missing_output_and_defaults(python_fmu, tmp_path):
    bad = altered(python_fmu, tmp_path / "Other.fmu", [
        (r'(name="k_e" [^>]*)causality="parameter" variability="fixed"',
         r'\1causality="parameter" variability="tunable"'),
        (r'(name="b3" [^>]*>\s*<Real) start="0.1"', r'\1 start="0.2"'),
        (r'(name="lambda" [^>]*)causality="output"', r'\1causality="local"'),
    ])
    diffs = interface.compare(python_fmu, bad)
    assert "k_e: variability fixed in Process.fmu, tunable in Other.fmu" in diffs
    assert "output lambda [N]: in Process.fmu only" in diffs
    assert not any(d.startswith("b3:") for d in diffs)             # starts: only if asked
    assert "b3: start 0.1 in Process.fmu, 0.2 in Other.fmu" in \
        interface.compare(python_fmu, bad, starts=True)


def test_no_difference_between_the_python_and_the_c_process(python_fmu, native_fmu):
    assert interface.compare(python_fmu, native_fmu) == []
    assert interface.compare(native_fmu, python_fmu, starts=True) == []


def test_command_line_exit_codes(python_fmu, native_fmu, tmp_path, capsys):
    assert main(["check-interface", str(python_fmu), str(native_fmu), "--starts"]) == 0
    assert "0 differences" in capsys.readouterr().out
    bad = altered(native_fmu, tmp_path / "Altered.fmu", [RENAME, UNIT])
    assert main(["check-interface", str(python_fmu), str(bad)]) == 3
    out = capsys.readouterr().out
    assert "r_t: unit m in Process.fmu, mm in Altered.fmu" in out
    assert "difference(s) found" in out
    (tmp_path / "not.fmu").write_text("no")
    assert main(["check-interface", str(python_fmu), str(tmp_path / "not.fmu")]) == 2


@pytest.mark.parametrize("role", ["Plant", "Trajectory", "Controller"])
def test_another_role_differs(python_fmu, dist, role):
    assert len(interface.compare(python_fmu, dist / "fmus" / f"{role}.fmu")) > 10
