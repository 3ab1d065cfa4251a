"""`deburr --help` lists every command with its line."""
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
