"""A scenario's acceptance checks as a JUnit XML report (``deburr simulate --junit FILE``),
the format CI systems read (GitLab, Jenkins, GitHub test reporters): one ``<testsuite>``
per scenario; a ``<testcase>`` per variant (an ``<error>`` if it failed, ``<skipped>`` if
it was skipped) and one per
criterion (a ``<failure>`` if it is not met), ``classname`` ``<scenario>.<variant>``."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from ..master.recorder import OutputError


def document(scenario: str, variants: dict, outcomes) -> ET.ElementTree:
    """The report: ``variants`` the JSON's records, ``outcomes`` :func:`.expect.check`'s."""
    suite = ET.Element("testsuite", name=scenario)
    n = failures = errors = skipped = 0
    total_time = 0.0
    for label, rec in variants.items():
        t = float(rec.get("wall_time_s") or 0.0)
        total_time += t
        case = ET.SubElement(suite, "testcase", classname=f"{scenario}.{label}", name="run",
                             time=f"{t:.3f}")
        n += 1
        if rec.get("status") == "skipped":
            skipped += 1
            ET.SubElement(case, "skipped", message=rec.get("message") or "")
        elif rec.get("status") != "ok":
            errors += 1
            ET.SubElement(case, "error", type=rec.get("category") or "failed",
                          message=rec.get("message") or "").text = rec.get("message")
    for o in outcomes:
        case = ET.SubElement(suite, "testcase", classname=f"{scenario}.{o.variant}",
                             name=o.criterion.key, time="0")
        n += 1
        if not o.ok:
            failures += 1
            ET.SubElement(case, "failure", type="expectation", message=o.text()).text = o.text()
        else:
            ET.SubElement(case, "system-out").text = o.text()
    suite.set("tests", str(n))
    suite.set("failures", str(failures))
    suite.set("errors", str(errors))
    suite.set("skipped", str(skipped))
    suite.set("time", f"{total_time:.3f}")
    root = ET.Element("testsuites", name="deburr", tests=str(n), failures=str(failures),
                      errors=str(errors), time=f"{total_time:.3f}")
    root.append(suite)
    ET.indent(root)
    return ET.ElementTree(root)


def write(path: Path, scenario: str, variants: dict, outcomes) -> None:
    """Write the report to ``path`` (its folder made if missing); OutputError if it cannot."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        document(scenario, variants, outcomes).write(path, encoding="utf-8",
                                                     xml_declaration=True)
    except OSError as exc:
        raise OutputError(f"cannot write the JUnit report {path}: {exc.strerror or exc}") from None
