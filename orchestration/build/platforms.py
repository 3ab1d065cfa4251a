"""The platforms a native FMU carries a binary for, and the compiler that builds each.

Every native FMU carries, by default, one binary per platform of :data:`PLATFORMS`,
cross-compiled here by zig (the ``ziglang`` package: ``python -m ziglang cc``, clang with
the C libraries of every target; ``ZIG`` names another zig command). Without zig the
machine's own C compiler (``CC``, else cc, gcc or clang) builds the platform of this
machine, and the other platforms are skipped with one line of note; ``CC``, if set, builds
this machine's platform even when zig is there (an explicit choice).

* ``x86_64-linux`` (FMI 2.0: ``linux64``), ``aarch64-linux``: against glibc
  :data:`GLIBC` (zig's version-pinned glibc stubs): no symbol needs a newer glibc, so the
  binary loads on any Linux of that age or newer (RHEL 7 and 8, Debian 8, Ubuntu 14.04 on).
* ``x86_64-windows`` (``win64``): a DLL on the Universal C Runtime (part of Windows 10 and
  newer), MinGW-w64's start-up code linked in.
* ``x86_64-darwin``, ``aarch64-darwin``: dylibs for macOS :data:`MACOS` and newer, linked
  to libSystem only. FMI 2.0 names one folder, ``darwin64``: it holds a universal binary
  of both (:mod:`.macho`), which a host on either Mac loads; FMI 2.0.5's ``aarch64-darwin``
  folder holds the arm64 one too, for hosts that look there.

FMI 2.0.5 names the folders of platforms it has no name for with FMI 3.0's platform tuples
(``aarch64-linux``); FMI 3.0 uses the tuples for all.

zig's builds are reproducible (the same zig, flags and sources give the same bytes): no
debug information and no symbol table beyond the exports (``-s``), no build id, the
baseline instruction set of each architecture (``-mcpu=baseline``), the Windows linker's
timestamps derived from the content (``/Brepro``), the dylib's own name relative
(``@rpath/<name>.dylib``), not the folder it was linked in.
"""
from __future__ import annotations

import importlib.util
import os
import shlex
import shutil
import sys
from dataclasses import dataclass, field

from . import macho

#: the glibc the Linux binaries are linked against: the oldest they need
GLIBC = "2.17"
#: the oldest macOS the dylibs load on
MACOS = "11.0"


@dataclass(frozen=True)
class Platform:
    """A platform a binary is built for."""
    name: str                       # FMI 3.0's platform tuple, and the --platforms name
    zig_target: str                 # zig's -target
    extension: str                  # the shared library's: .so, .dll, .dylib
    fmi2_folders: tuple[str, ...]   # the folders of binaries/ that hold it in FMI 2.0
    what: str                       # for the documentation


#: every platform, in the order of a build, of its notes and of docs/platforms.md
PLATFORMS: tuple[Platform, ...] = (
    Platform("x86_64-linux", f"x86_64-linux-gnu.{GLIBC}", ".so", ("linux64",),
             f"Linux x86-64 (glibc {GLIBC} or newer)"),
    Platform("aarch64-linux", f"aarch64-linux-gnu.{GLIBC}", ".so", ("aarch64-linux",),
             f"Linux aarch64 (glibc {GLIBC} or newer)"),
    Platform("x86_64-windows", "x86_64-windows-gnu", ".dll", ("win64",),
             "Windows x86-64 (Universal C Runtime)"),
    Platform("x86_64-darwin", f"x86_64-macos.{MACOS}", ".dylib", ("darwin64",),
             f"macOS x86-64 ({MACOS} or newer)"),
    Platform("aarch64-darwin", f"aarch64-macos.{MACOS}", ".dylib",
             ("darwin64", "aarch64-darwin"), f"macOS arm64 (Apple silicon, {MACOS} or newer)"),
)
BY_NAME: dict[str, Platform] = {p.name: p for p in PLATFORMS}
NAMES: tuple[str, ...] = tuple(BY_NAME)


def host_platform() -> str | None:
    """The platform of this machine (fmpy's platform tuple), if it is one of ours."""
    import fmpy
    return fmpy.platform_tuple if fmpy.platform_tuple in BY_NAME else None


def parse_platforms(text: str) -> list[str]:
    """``--platforms`` (names separated by commas; ``all``: every one) -> the names, in
    :data:`PLATFORMS` order; ValueError naming an unknown one."""
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise ValueError(f"no platform given; known: {', '.join(NAMES)} (or all)")
    unknown = [n for n in names if n not in BY_NAME and n != "all"]
    if unknown:
        raise ValueError(f"unknown platform {unknown[0]!r}; known: {', '.join(NAMES)} (or all)")
    return [n for n in NAMES if n in names or "all" in names]


#: C99, no fused multiply-add (the same doubles as the Python model), hidden symbols but
#: the FMI functions
CFLAGS = ("-std=c99", "-O2", "-fPIC", "-shared", "-ffp-contract=off",
          "-fvisibility=hidden", "-Wall", "-Wextra", "-pedantic")

#: the compilers looked for on PATH, in this order, when CC is not set (cc: the system's
#: default, as make's; then the two common names)
COMPILERS = ("cc", "gcc", "clang")


@dataclass(frozen=True)
class Compiler:
    """A C compiler command, and whether it is zig's (which cross-compiles)."""
    command: tuple[str, ...]
    zig: bool = False

    def args(self, platform: Platform, library: str) -> list[str]:
        """The command and the flags that build the shared library ``library`` (its file
        name) for ``platform``; the sources, include folders and ``-o`` follow."""
        if not self.zig:
            return [*self.command, *CFLAGS]
        args = [*self.command, "cc", "-target", platform.zig_target, "-mcpu=baseline",
                *CFLAGS, "-s"]
        if platform.extension == ".dll":
            args.append("-Wl,/Brepro")
        elif platform.extension == ".dylib":
            args.append(f"-Wl,-install_name,@rpath/{library}")
        return args


def _env_command(var: str) -> tuple[str, list[str] | None]:
    """``$var`` as a command (a program with options, e.g. ``ccache gcc``): its text and the
    command, None if its program is not found; ("", None) if it is not set."""
    text = os.environ.get(var, "").strip()
    if not text:
        return "", None
    cmd = shlex.split(text)
    return text, (cmd if cmd and shutil.which(cmd[0]) else None)


def _not_found(var: str, text: str) -> str:
    return f"{var} = {text!r}: {shlex.split(text)[0]!r} is not found"


def local_compiler() -> list[str] | None:
    """This machine's C compiler: ``$CC`` if set (None if its program is not found: an
    explicit choice is not replaced by another compiler), else the first of
    :data:`COMPILERS` on PATH."""
    text, cmd = _env_command("CC")
    if text:
        return cmd
    for name in COMPILERS:
        if shutil.which(name):
            return [shutil.which(name)]
    return None


def no_local_compiler_reason() -> str:
    """Why :func:`local_compiler` found none, in a few words for a one-line message."""
    return f"no C compiler ({_no_local()})"


def _no_local() -> str:
    text, _ = _env_command("CC")
    if text:
        return _not_found("CC", text)
    return f"CC is not set, and none of {', '.join(COMPILERS)} is on PATH"


def zig_command() -> list[str] | None:
    """The zig command: ``$ZIG`` if set (None if its program is not found), else the
    ``ziglang`` package's (``python -m ziglang``) if it is installed."""
    text, cmd = _env_command("ZIG")
    if text:
        return cmd
    if importlib.util.find_spec("ziglang") is not None:
        return [sys.executable, "-m", "ziglang"]
    return None


def no_zig_reason() -> str:
    """Why :func:`zig_command` found none, in a few words for a one-line message."""
    return f"no zig ({_no_zig()})"


def _no_zig() -> str:
    text, _ = _env_command("ZIG")
    if text:
        return _not_found("ZIG", text)
    return "the ziglang package is not installed"


@dataclass
class Plan:
    """Which compiler builds which platform, and which platforms are skipped and why."""
    compilers: dict[str, Compiler] = field(default_factory=dict)
    skipped: dict[str, str] = field(default_factory=dict)

    @property
    def names(self) -> list[str]:
        return list(self.compilers)

    def note(self) -> str | None:
        """The one line that says which platforms are not built and why (None: all are)."""
        if not self.skipped or not self.compilers:
            return None
        why = "; ".join(dict.fromkeys(self.skipped.values()))
        return (f"{why}: the native FMUs carry {', '.join(self.compilers)} only "
                f"({', '.join(self.skipped)} not built)")

    def reason(self) -> str:
        """Why nothing is built (when :attr:`compilers` is empty): why this machine's
        platform is not, else why the first platform is not."""
        host = host_platform()
        return self.skipped.get(host) or next(iter(self.skipped.values()), "no platform chosen")


def plan(names=None, cc: list[str] | None = None) -> Plan:
    """The compiler of each platform of ``names`` (default: every one): ``cc`` (a compiler
    command the caller chose) or ``$CC`` builds this machine's platform; zig every other, and
    this machine's too when neither is given; without zig, the first local compiler on PATH
    builds this machine's platform."""
    names = list(NAMES) if names is None else [n for n in NAMES if n in names]
    host = host_platform()
    explicit = bool(cc) or bool(_env_command("CC")[0])
    zig = zig_command()
    out = Plan()
    for n in names:
        if n == host and (explicit or not zig):
            local = cc or local_compiler()
            if local:
                out.compilers[n] = Compiler(tuple(local))
            elif explicit:
                out.skipped[n] = no_local_compiler_reason()
            else:
                out.skipped[n] = f"no C compiler ({_no_local()}; {_no_zig()})"
        elif zig:
            out.compilers[n] = Compiler(tuple(zig), zig=True)
        else:
            out.skipped[n] = no_zig_reason()
    return out


def binary_entries(name: str, binaries: dict[str, bytes], fmi_version: int) -> dict[str, bytes]:
    """The ``binaries/`` entries of an FMU of model identifier ``name`` from its binaries
    (platform name -> bytes): FMI 3.0 one folder per platform tuple; FMI 2.0 the folders of
    :attr:`Platform.fmi2_folders`, the binaries of one folder (the two macOS ones in
    ``darwin64``) joined into one universal binary."""
    out: dict[str, bytes] = {}
    for f, names in folders_of(binaries, fmi_version).items():
        ext = BY_NAME[names[0]].extension
        data = [binaries[n] for n in names]
        out[f"binaries/{f}/{name}{ext}"] = data[0] if len(data) == 1 else macho.universal(data)
    return out


def folders_of(names, fmi_version: int) -> dict[str, list[str]]:
    """binaries/ folder -> the platforms its binary holds, for the platforms ``names``."""
    out: dict[str, list[str]] = {}
    for n in (n for n in NAMES if n in names):
        for f in (BY_NAME[n].fmi2_folders if fmi_version == 2 else (n,)):
            out.setdefault(f, []).append(n)
    return out


def platforms_readme(name: str, binaries: dict[str, bytes], chosen: Plan,
                     fmi_version: int) -> bytes:
    """The FMU's documentation/platforms.md: the platforms it carries a binary for, the
    folder of each, and how the binaries were built."""
    lines = [f"# {name}: platforms", "",
             "The binaries this FMU carries, compiled from its `sources/` (C99, no fused "
             "multiply-add):", "", "| folder | platform |", "|---|---|"]
    for folder, names in folders_of(binaries, fmi_version).items():
        what = " and ".join(BY_NAME[n].what for n in names)
        if len(names) > 1:
            what = f"universal binary: {what}"
        lines.append(f"| `binaries/{folder}/` | {what} |")
    by_zig = [n for n in binaries if chosen.compilers[n].zig]
    by_local = [n for n in binaries if not chosen.compilers[n].zig]
    lines.append("")
    if by_zig:
        lines.append(f"{', '.join(by_zig)}: cross-compiled by zig (clang), "
                     f"`-target {' / '.join(BY_NAME[n].zig_target for n in by_zig)}`.")
    if by_local:
        lines.append(f"{', '.join(by_local)}: compiled by the local C compiler, against this "
                     "machine's C library.")
    missing = [n for n in NAMES if n not in binaries]
    if missing:
        listed = ("the SourceFiles of modelDescription.xml" if fmi_version == 2
                  else "the SourceFiles of sources/buildDescription.xml")
        lines += ["", f"Not carried: {', '.join(missing)}. Any C99 compiler builds them from "
                  f"`sources/` ({listed}, `-I sources`)."]
    return ("\n".join(lines) + "\n").encode()


#: pythonfmu 0.7.0's binaries: its folder -> the platform (they run the model in the host's
#: Python: docs/pythonfmu.md)
PYTHONFMU_FOLDERS = {"linux64": "Linux x86-64 (glibc 2.32 or newer)",
                     "win64": "Windows x86-64 (with Python's python3.dll and the MSVC runtime)"}


def python_platforms_readme(name: str, folders) -> bytes:
    """A pythonfmu FMU's documentation/platforms.md: the folders of binaries/ it carries."""
    lines = [f"# {name}: platforms", "",
             "The binaries this FMU carries are pythonfmu's: they run the model in the "
             "host's Python interpreter (3.11 or newer, with numpy and scipy installed).", "",
             "| folder | platform |", "|---|---|"]
    lines += [f"| `binaries/{f}/` | {PYTHONFMU_FOLDERS.get(f, f)} |" for f in sorted(folders)]
    return ("\n".join(lines) + "\n").encode()
