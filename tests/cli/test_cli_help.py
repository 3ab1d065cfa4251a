"""`deburr --help` lists every command with its line, and --debug works before the
command's name and after it."""
from __future__ import annotations

import re

import pytest

from orchestration.cli.main import COMMANDS, main


def _commands() -> list[str]:
    import argparse
    sub = argparse.ArgumentParser().add_subparsers()
    for command in COMMANDS:
        command.add_parsers(sub)
    return list(sub.choices)


def test_the_help_lists_every_command_on_one_line(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "80")
    with pytest.raises(SystemExit) as done:
        main(["--help"])
    assert done.value.code == 0
    out = capsys.readouterr().out
    names = _commands()
    assert {"build", "system", "validate", "check-interface", "fmu-metadata", "simulate",
            "sweep"} <= set(names)
    lines = out.splitlines()
    for name in names:
        mine = [i for i, x in enumerate(lines) if re.match(rf"    {re.escape(name)}\s{{2,}}\S", x)]
        assert len(mine) == 1, (name, out)
        following = lines[mine[0] + 1]
        assert not re.match(r"\s{20,}\S", following), f"{name}: its help takes two lines"


@pytest.mark.parametrize("where", ["before", "after"])
def test_debug_before_or_after_the_command(tmp_path, capsys, where):
    """--debug shows the traceback (the exception propagates) wherever it stands; without
    it, the error is one line."""
    args = ["simulate", str(tmp_path / "none.toml")]
    argv = ["--debug", *args] if where == "before" else [*args, "--debug"]
    with pytest.raises(Exception, match="none.toml"):
        main(argv)
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.startswith("deburr: error: ") and err.count("\n") == 1
