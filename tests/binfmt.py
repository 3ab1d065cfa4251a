"""What a shared library says about itself, read from its bytes (no tool needed): ELF
(Linux), PE (Windows) and Mach-O (macOS, thin or universal). For the tests of the binaries
the build carries for each platform: their architecture, the symbols they export, the
libraries they need and, for ELF, the glibc versions their symbols require."""
from __future__ import annotations

import struct
from dataclasses import dataclass, field


@dataclass
class Library:
    format: str                     # "ELF", "PE", "Mach-O"
    machine: str                    # "x86_64", "aarch64"
    exports: set[str] = field(default_factory=set)
    needed: list[str] = field(default_factory=list)     # libraries (ELF, Mach-O) or DLLs
    imports: dict[str, str] = field(default_factory=dict)  # symbol -> library it is bound to
    glibc: set[str] = field(default_factory=set)         # ELF: GLIBC_x.y versions needed
    minos: str | None = None                             # Mach-O: the oldest macOS
    install_name: str | None = None                      # Mach-O: its own name (LC_ID_DYLIB)


def _cstr(data: bytes, at: int) -> str:
    return data[at:data.index(b"\0", at)].decode()


# --- ELF ---------------------------------------------------------------------------------

ELF_MACHINES = {62: "x86_64", 183: "aarch64"}


def read_elf(data: bytes) -> Library:
    """A 64-bit little-endian ELF shared object: its dynamic symbols, DT_NEEDED and the
    versions of .gnu.version_r."""
    if data[:4] != b"\x7fELF" or data[4] != 2 or data[5] != 1:
        raise ValueError("not a 64-bit little-endian ELF file")
    machine, = struct.unpack_from("<H", data, 18)
    shoff, = struct.unpack_from("<Q", data, 40)
    shentsize, shnum = struct.unpack_from("<HH", data, 58)
    sections = [struct.unpack_from("<IIQQQQIIQQ", data, shoff + i * shentsize)
                for i in range(shnum)]
    lib = Library("ELF", ELF_MACHINES.get(machine, str(machine)))
    for name, typ, _, _, off, size, link, info, _, entsize in sections:
        strtab = sections[link][4] if link < len(sections) else 0
        if typ == 11:                                   # SHT_DYNSYM
            for k in range(1, size // entsize):
                st_name, st_info, _, st_shndx, _, _ = struct.unpack_from(
                    "<IBBHQQ", data, off + k * entsize)
                sym = _cstr(data, strtab + st_name)
                if st_shndx == 0:
                    lib.imports[sym] = ""
                elif st_info >> 4 in (1, 2):            # STB_GLOBAL, STB_WEAK
                    lib.exports.add(sym)
        elif typ == 6:                                  # SHT_DYNAMIC
            for k in range(size // 16):
                tag, val = struct.unpack_from("<qQ", data, off + 16 * k)
                if tag == 1:                            # DT_NEEDED
                    lib.needed.append(_cstr(data, strtab + val))
        elif typ == 0x6FFFFFFE:                         # SHT_GNU_verneed
            at = off
            for _ in range(info):
                _, _, file_, aux, nxt = struct.unpack_from("<HHIII", data, at)
                a = at + aux
                while True:
                    _, _, _, vname, anext = struct.unpack_from("<IHHII", data, a)
                    v = _cstr(data, strtab + vname)
                    if v.startswith("GLIBC_"):
                        lib.glibc.add(v)
                    if not anext:
                        break
                    a += anext
                if not nxt:
                    break
                at += nxt
    return lib


def glibc_key(version: str) -> tuple[int, ...]:
    """``GLIBC_2.17`` -> (2, 17)."""
    return tuple(int(x) for x in version.split("_", 1)[1].split("."))


# --- PE ----------------------------------------------------------------------------------

PE_MACHINES = {0x8664: "x86_64", 0xAA64: "aarch64"}


def read_pe(data: bytes) -> Library:
    """A PE32+ DLL: its export names and, per DLL it imports from, the names it imports."""
    if data[:2] != b"MZ":
        raise ValueError("not a PE file")
    pe, = struct.unpack_from("<I", data, 0x3C)
    if data[pe:pe + 4] != b"PE\0\0":
        raise ValueError("not a PE file")
    machine, nsect = struct.unpack_from("<HH", data, pe + 4)
    optsize, = struct.unpack_from("<H", data, pe + 20)
    opt = pe + 24
    if struct.unpack_from("<H", data, opt)[0] != 0x20B:
        raise ValueError("not a PE32+ file")
    dirs = [struct.unpack_from("<II", data, opt + 112 + 8 * i) for i in range(16)]
    sects = [struct.unpack_from("<8sIIII", data, opt + optsize + 40 * i) for i in range(nsect)]

    def at(rva: int) -> int:
        for _, vsize, va, rawsize, raw in sects:
            if va <= rva < va + max(vsize, rawsize):
                return raw + rva - va
        raise ValueError(f"RVA {rva:#x} is in no section")

    lib = Library("PE", PE_MACHINES.get(machine, str(machine)))
    erva, esize = dirs[0]
    if esize:
        e = at(erva)
        nnames, _, names_rva = struct.unpack_from("<III", data, e + 24)
        for k in range(nnames):
            lib.exports.add(_cstr(data, at(struct.unpack_from("<I", data, at(names_rva) + 4 * k)[0])))
    irva, isize = dirs[1]
    d = at(irva) if isize else 0
    while isize:
        lookup, _, _, name_rva, thunk = struct.unpack_from("<IIIII", data, d)
        if not name_rva:
            break
        dll = _cstr(data, at(name_rva))
        lib.needed.append(dll)
        t = at(lookup or thunk)
        while True:
            entry, = struct.unpack_from("<Q", data, t)
            if not entry:
                break
            if not entry >> 63:                         # by name (not by ordinal)
                lib.imports[_cstr(data, at(entry & 0x7FFFFFFF) + 2)] = dll
            t += 8
        d += 20
    return lib


# --- Mach-O ------------------------------------------------------------------------------

MACHO_CPUS = {0x01000007: "x86_64", 0x0100000C: "aarch64"}
LC_SYMTAB, LC_LOAD_DYLIB, LC_ID_DYLIB, LC_BUILD_VERSION = 0x2, 0xC, 0xD, 0x32
LC_VERSION_MIN_MACOSX = 0x24
#: every load command that names a library the binary is linked to (weak, lazy, re-export,
#: upward): one ordinal each, in order
DYLIB_COMMANDS = {LC_LOAD_DYLIB, 0x80000018, 0x20, 0x8000001F, 0x80000023}


def macho_slices(data: bytes) -> list[bytes]:
    """The thin binaries of a Mach-O file: the slices of a universal one (its big-endian
    fat_header and fat_arch table), or the file itself."""
    magic, = struct.unpack_from(">I", data)
    if magic != 0xCAFEBABE:
        return [data]
    n, = struct.unpack_from(">I", data, 4)
    out = []
    for i in range(n):
        _, _, off, size, align = struct.unpack_from(">iiIII", data, 8 + 20 * i)
        assert off % (1 << align) == 0, "a slice off its alignment"
        out.append(data[off:off + size])
    return out


def _version(v: int) -> str:
    return f"{v >> 16}.{(v >> 8) & 0xFF}"


def read_macho(data: bytes) -> Library:
    """A thin 64-bit Mach-O dylib: the libraries its load commands name, its exported
    symbols and its undefined ones with the library each is bound to (two-level
    namespace: the library ordinal in n_desc), its minimum macOS."""
    magic, cpu, _, _, ncmds, _, _ = struct.unpack_from("<IiiIIII", data)
    if magic != 0xFEEDFACF:
        raise ValueError("not a thin 64-bit Mach-O file")
    lib = Library("Mach-O", MACHO_CPUS.get(cpu, str(cpu)))
    at, symtab = 32, None
    for _ in range(ncmds):
        cmd, size = struct.unpack_from("<II", data, at)
        if cmd in DYLIB_COMMANDS:
            lib.needed.append(_cstr(data, at + struct.unpack_from("<I", data, at + 8)[0]))
        elif cmd == LC_ID_DYLIB:
            lib.install_name = _cstr(data, at + struct.unpack_from("<I", data, at + 8)[0])
        elif cmd == LC_SYMTAB:
            symtab = struct.unpack_from("<IIII", data, at + 8)
        elif cmd == LC_BUILD_VERSION:
            lib.minos = _version(struct.unpack_from("<I", data, at + 12)[0])
        elif cmd == LC_VERSION_MIN_MACOSX:
            lib.minos = _version(struct.unpack_from("<I", data, at + 8)[0])
        at += size
    if symtab:
        symoff, nsyms, stroff, _ = symtab
        for k in range(nsyms):
            strx, typ, _, desc, _ = struct.unpack_from("<IBBHQ", data, symoff + 16 * k)
            if not typ & 0x01 or typ & 0xE0:            # not external, or a debug entry
                continue
            name = _cstr(data, stroff + strx)
            if typ & 0x0E == 0x0:                       # N_UNDF
                ordinal = desc >> 8
                lib.imports[name] = (lib.needed[ordinal - 1] if 0 < ordinal <= len(lib.needed)
                                     else f"ordinal {ordinal}")
            elif typ & 0x0E == 0xE:                     # N_SECT
                lib.exports.add(name)
    return lib


def read(data: bytes) -> list[Library]:
    """Every binary in ``data`` (a universal Mach-O file holds several)."""
    if data[:4] == b"\x7fELF":
        return [read_elf(data)]
    if data[:2] == b"MZ":
        return [read_pe(data)]
    return [read_macho(s) for s in macho_slices(data)]
