"""``deburr validate``: every problem of the built FMUs (fmpy's validator) and SSPs (the
SSP 1.0 schemas, our reader, the FMUs inside, the system's wiring)."""
from __future__ import annotations

import functools
import tempfile
import zipfile
from pathlib import Path

import fmpy
from fmpy.validation import validate_fmu as fmpy_validate
from lxml import etree

from ..ssp.archive import SystemFileError, zip_problems
from ..ssp.ssd import read_ssp
from ..ssp.wiring import check_system


def validate_fmu(path: Path) -> list[str]:
    """Problems of one FMU file, each prefixed with the file name."""
    problems = zip_problems(path, "FMU", "modelDescription.xml")
    if problems:
        return problems
    try:
        problems = fmpy_validate(str(path))
    except Exception as exc:  # noqa: BLE001 - report, never crash
        problems = [f"cannot be read: {exc}"]
    return [f"{path}: {p}" for p in problems]


#: the official SSP 1.0 schemas, as fmpy ships them (its SSP reader validates against them)
SSP_SCHEMA_DIR = Path(fmpy.__file__).parent / "ssp" / "schema"


@functools.cache
def _ssd_schema() -> etree.XMLSchema:
    return etree.XMLSchema(file=str(SSP_SCHEMA_DIR / "SystemStructureDescription.xsd"))


def ssd_schema_problems(text: bytes, where: str = "SystemStructure.ssd") -> list[str]:
    """Where the SystemStructure.ssd ``text`` breaks the SSP 1.0 schema, one problem per
    line: ``<where> line N: <the schema's message>``."""
    try:
        root = etree.fromstring(text)
    except etree.XMLSyntaxError as exc:
        return [f"{where}: not valid XML: {exc}"]
    schema = _ssd_schema()
    if schema.validate(root):
        return []
    return [f"{where} line {e.line}: {e.message}" for e in schema.error_log]


def ssp_schema_problems(path: Path) -> list[str]:
    """:func:`ssd_schema_problems` of the SystemStructure.ssd inside the SSP ``path``."""
    try:
        with zipfile.ZipFile(path) as zf:
            text = zf.read("SystemStructure.ssd")
    except (OSError, KeyError, zipfile.BadZipFile):
        return []          # read_ssp names what is wrong with the archive
    return ssd_schema_problems(text)


def validate_ssp(path: Path) -> list[str]:
    """Every problem of an SSP file: valid against the SSP 1.0 schema, readable, FMUs
    valid, the system fit to run."""
    with tempfile.TemporaryDirectory(prefix="deburr_ssp_") as tmp:
        schema = ssp_schema_problems(path)
        try:
            spec = read_ssp(path, Path(tmp))
        except SystemFileError as exc:
            return schema + [str(exc)]
        problems = list(schema)
        for c in spec.components:
            problems += [p.replace(str(Path(tmp) / c.source), c.source)
                         for p in validate_fmu(Path(tmp) / c.source)]
        try:
            problems += check_system(spec)
        except SystemFileError as exc:
            problems.append(str(exc))
        return problems


def validate_paths(files: list[Path] | None, dist: Path) -> list[str]:
    """Validate the given files, or every FMU and SSP in ``dist``."""
    if files is None:
        files = sorted((dist / "fmus").glob("*.fmu")) + sorted(dist.glob("*.fmu")) + \
            sorted(dist.glob("*.ssp"))
        if not files:
            return [f"{dist}: no FMU or SSP found (run `deburr build` first)"]
    problems = []
    for f in files:
        if f.suffix == ".ssp":
            problems += [f"{f}: {p}" for p in validate_ssp(f)]
        else:
            problems += validate_fmu(f)
    return problems
