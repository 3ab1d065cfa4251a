"""A file a command writes (`deburr system -o`, `deburr fmu-metadata -o`) goes into a folder
that exists: a missing one is refused in one line (exit code 2), and nothing is made."""
from __future__ import annotations

import pytest

from orchestration.cli.main import main


@pytest.mark.parametrize("argv", [["system", "-o", "{out}"],
                                  ["fmu-metadata", "--role", "Controller", "Mine.fmu",
                                   "-o", "{out}"]])
def test_a_missing_output_folder_is_refused(tmp_path, capsys, argv):
    out = tmp_path / "no" / "such" / "x.out"
    code = main([a.format(out=out) for a in argv])
    err = capsys.readouterr().err
    assert code == 2
    assert err == f"deburr: error: -o {out}: the folder {out.parent} does not exist\n"
    assert not (tmp_path / "no").exists()
