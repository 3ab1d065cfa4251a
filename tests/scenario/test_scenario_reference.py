"""docs/scenarios.md is the reference of every key the parser knows, and only of those: the
parser's keys come from its own table (orchestration/scenario/scenario.py KEYS, TABLES) and the
figures of [expect] from orchestration/scenario/expect.py FIGURES."""
from __future__ import annotations

import re
from pathlib import Path

from orchestration.scenario import expect, scenario

DOC = Path(__file__).resolve().parents[2] / "docs" / "scenarios.md"


def documented() -> dict[str, set[str]]:
    """heading section ("" the top level) -> the keys in the first column of its tables."""
    out: dict[str, set[str]] = {}
    section = None
    for line in DOC.read_text().splitlines():
        h = re.match(r"^## (?:`\[([a-z_.<>]+)\]`|(Top level))", line)
        if h:
            section = h.group(1) or ""
            out.setdefault(section, set())
            continue
        if line.startswith("## "):
            section = None
        m = re.match(r"^\| `([A-Za-z_]+)` \|", line)
        if section is not None and m:
            out[section].add(m.group(1))
    return out


def test_every_key_of_the_parser_is_in_the_reference_and_no_other():
    doc = documented()
    for section, keys in scenario.KEYS.items():
        assert doc.get(section) == set(keys), (section, doc.get(section), set(keys))
    # the top-level tables besides the sections: each has its own heading
    for table in scenario.TABLES:
        assert any(s.startswith(table) for s in doc), table
    # and no section documented that the parser does not know
    assert set(doc) <= set(scenario.KEYS) | {"ablations.<variant>", *scenario.TABLES}


def test_every_figure_of_expect_is_in_the_reference_and_no_other():
    assert documented()["expect"] == set(expect.FIGURES)


def test_the_reference_states_each_keys_type_and_unit():
    names = {str: "string", float: "float", int: "integer"}
    rows = {}
    section = None
    for line in DOC.read_text().splitlines():
        h = re.match(r"^## (?:`\[([a-z_]+)\]`|(Top level))", line)
        if h:
            section = h.group(1) or ""
        m = re.match(r"^\| `([a-z_]+)` \| (\w+) \|([^|]*)\|", line)
        if m and section in scenario.KEYS:
            rows[(section, m.group(1))] = (m.group(2), m.group(3).strip())
    for section, keys in scenario.KEYS.items():
        for k, key in keys.items():
            assert rows[(section, k)] == (names[key.type], key.unit), (section, k)


def test_every_key_of_edge_is_in_the_reference_and_no_other():
    from orchestration.edge import section
    assert documented()["edge"] == set(section.KEYS)
