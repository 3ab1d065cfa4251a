"""``deburr validate``: every problem of the built FMUs (fmpy's validator) and SSPs."""
from __future__ import annotations

import tempfile
from pathlib import Path

from fmpy.validation import validate_fmu as fmpy_validate

from .archive import SystemFileError, zip_problems
from .ssp import read_ssp
from .wiring import check_system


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


def validate_ssp(path: Path) -> list[str]:
    """Every problem of an SSP file: readable, FMUs valid, the system fit to run."""
    with tempfile.TemporaryDirectory(prefix="deburr_ssp_") as tmp:
        try:
            spec = read_ssp(path, Path(tmp))
        except SystemFileError as exc:
            return [str(exc)]
        problems = []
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
