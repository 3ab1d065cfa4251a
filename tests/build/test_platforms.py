"""The binaries every native FMU carries (orchestration/build/platforms.py, docs/platforms.md),
read from their bytes (tests/binfmt.py): one per platform, in the folders FMI 2.0 and
FMI 3.0 name, each of the right format and architecture, exporting the FMI functions and
nothing else, needing nothing beyond the platform's C library:

* Linux (x86-64 and aarch64): libc and libm only, no symbol of a glibc newer than GLIBC;
* Windows: KERNEL32 and the Universal C Runtime only;
* macOS (macOS cannot run here): libSystem only, every undefined symbol bound to it, the
  dylib's own name relative to the loader (@rpath), the minimum macOS MACOS; FMI 2.0's
  darwin64 a universal binary whose slices are the thin binaries, aligned to their pages.
"""
from __future__ import annotations

import zipfile
from pathlib import Path

import binfmt
import pytest
from fmpy import read_model_description, supported_platforms

from orchestration.build import macho
from orchestration.build.platforms import BY_NAME, GLIBC, MACOS, NAMES, zig_command

FMI2_FOLDERS = {"linux64": ["x86_64-linux"], "aarch64-linux": ["aarch64-linux"],
                "win64": ["x86_64-windows"], "darwin64": ["x86_64-darwin", "aarch64-darwin"],
                "aarch64-darwin": ["aarch64-darwin"]}
MACHINE = {n: n.split("-")[0] for n in NAMES}
FORMAT = {"linux": "ELF", "windows": "PE", "darwin": "Mach-O"}
#: the symbols every Mach-O dylib exports besides its own (the linker's)
MACHO_LINKER = {"___dso_handle", "__mh_dylib_header"}


def _native(dist) -> list[Path]:
    """Every native FMU of the build (source FMUs: their C files), FMI 2.0 and 3.0."""
    if zig_command() is None:
        pytest.skip("no zig: the native FMUs carry this machine's platform only")
    out = [f for d in ("fmus", "fmi3") for f in sorted((dist / d).glob("*.fmu"))
           if "c-code" in supported_platforms(str(f))]
    assert out, "no native FMU was built"
    return out


@pytest.fixture(scope="module")
def carried(dist):
    """FMU -> (FMI version, model identifier, binaries/ entry -> its bytes, its
    documentation/platforms.md)."""
    out = {}
    for fmu in _native(dist):
        md = read_model_description(str(fmu))
        ident = (md.coSimulation or md.modelExchange).modelIdentifier
        with zipfile.ZipFile(fmu) as z:
            out[f"{fmu.parent.name}/{fmu.name}"] = (
                int(md.fmiVersion[0]), ident,
                {n: z.read(n) for n in z.namelist() if n.startswith("binaries/")},
                z.read("documentation/platforms.md").decode())
    return out


def _fmi_exports(lib: binfmt.Library) -> set[str]:
    if lib.format == "Mach-O":
        assert MACHO_LINKER <= lib.exports
        return {s.removeprefix("_") for s in lib.exports - MACHO_LINKER}
    return lib.exports


def test_every_platform_in_its_folder(carried):
    for fmu, (version, ident, binaries, doc) in carried.items():
        folders = FMI2_FOLDERS if version == 2 else {n: [n] for n in NAMES}
        expected = {f"binaries/{f}/{ident}{BY_NAME[n[0]].extension}" for f, n in folders.items()}
        assert set(binaries) == expected, fmu
        for f in folders:
            assert f"| `binaries/{f}/` |" in doc, (fmu, f)


def test_each_binary_is_its_platforms(carried):
    """Format, architecture, exports (the FMI functions, the same everywhere, nothing
    else), the libraries needed."""
    for fmu, (version, ident, binaries, _) in carried.items():
        folders = FMI2_FOLDERS if version == 2 else {n: [n] for n in NAMES}
        linux = binfmt.read(binaries[f"binaries/{'linux64' if version == 2 else 'x86_64-linux'}/"
                                     f"{ident}.so"])[0]
        fmi = {s for s in linux.exports if s.startswith(f"fmi{version}")}
        assert fmi and linux.exports == fmi, f"{fmu}: {sorted(linux.exports - fmi)}"
        assert {f"fmi{version}GetVersion", f"fmi{version}FreeInstance"} <= fmi
        for folder, names in folders.items():
            data = binaries[f"binaries/{folder}/{ident}{BY_NAME[names[0]].extension}"]
            libs = binfmt.read(data)
            assert [lib.machine for lib in libs] == [MACHINE[n] for n in names], (fmu, folder)
            for lib, n in zip(libs, names):
                where = f"{fmu} {folder} ({n})"
                assert lib.format == FORMAT[n.split("-")[1]], where
                assert _fmi_exports(lib) == fmi, where
                if lib.format == "ELF":
                    assert set(lib.needed) <= {"libc.so.6", "libm.so.6"}, (where, lib.needed)
                    newest = max(lib.glibc, key=binfmt.glibc_key)
                    assert binfmt.glibc_key(newest) <= binfmt.glibc_key(f"GLIBC_{GLIBC}"), \
                        (where, sorted(lib.glibc))
                elif lib.format == "PE":
                    for dll in lib.needed:
                        assert dll == "KERNEL32.dll" or dll.startswith("api-ms-win-crt-"), \
                            (where, dll)
                else:
                    assert lib.needed == ["/usr/lib/libSystem.B.dylib"], (where, lib.needed)
                    assert set(lib.imports.values()) == {"/usr/lib/libSystem.B.dylib"}, where
                    assert lib.install_name == f"@rpath/{ident}.dylib", where
                    assert lib.minos == MACOS, where


def test_darwin64_is_the_universal_binary_of_both_macs(carried):
    for fmu, (version, ident, binaries, _) in carried.items():
        if version != 2:
            continue
        fat = binaries[f"binaries/darwin64/{ident}.dylib"]
        x86, arm = binfmt.macho_slices(fat)
        assert arm == binaries[f"binaries/aarch64-darwin/{ident}.dylib"], fmu
        assert macho.cpu_type(x86)[0] == macho.CPU_TYPE_X86_64, fmu
        assert macho.universal([x86, arm]) == fat, fmu


def test_a_universal_binary_of_one_cpu_twice_is_refused(carried):
    _, ident, binaries, _ = next(v for v in carried.values() if v[0] == 2)
    arm = binaries[f"binaries/aarch64-darwin/{ident}.dylib"]
    with pytest.raises(ValueError, match="two slices of one CPU type"):
        macho.universal([arm, arm])
    with pytest.raises(ValueError, match="not a thin 64-bit"):
        macho.universal([binaries[f"binaries/linux64/{ident}.so"]])


def test_python_fmus_say_what_they_carry(dist):
    """pythonfmu's binaries: linux64 (glibc 2.32, as documentation/platforms.md says) and
    win64."""
    fmus = [f for f in sorted((dist / "fmus").glob("*.fmu"))
            if "c-code" not in supported_platforms(str(f))]
    assert {f.stem for f in fmus} >= {"Plant", "Process", "Trajectory", "Controller", "Sensors"}
    for fmu in fmus:
        with zipfile.ZipFile(fmu) as z:
            names = z.namelist()
            doc = z.read("documentation/platforms.md").decode()
            linux = binfmt.read(z.read(f"binaries/linux64/{fmu.stem}.so"))[0]
        folders = sorted({n.split("/")[1] for n in names if n.startswith("binaries/")})
        assert folders == ["linux64", "win64"], fmu
        assert [line.split("`")[1] for line in doc.splitlines() if line.startswith("| `")] == \
            [f"binaries/{f}/" for f in folders], fmu
        assert max(linux.glibc, key=binfmt.glibc_key) == "GLIBC_2.32"
        assert "glibc 2.32 or newer" in doc


def test_docs_platforms_table_is_the_builds():
    """docs/platforms.md's table of platforms: one row per platform of the build, its FMI
    2.0 folders, FMI 3.0 folder and zig target as orchestration/build/platforms.py has them."""
    text = (Path(__file__).resolve().parents[2] / "docs" / "platforms.md").read_text()
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 5 and cells[0].strip("`") in NAMES:
            rows[cells[0].strip("`")] = cells
    assert list(rows) == list(NAMES)
    for n, (_, fmi2, fmi3, target, _) in rows.items():
        assert [c.split("`")[1] for c in fmi2.split(", ")] == list(BY_NAME[n].fmi2_folders), n
        assert fmi3 == f"`{n}`" and target == f"`{BY_NAME[n].zig_target}`", n
