"""A universal ("fat") Mach-O binary from thin ones, as Apple's ``lipo -create`` writes it.

A universal binary is a big-endian header, ``fat_header`` (magic ``FAT_MAGIC``, the number
of slices) and one ``fat_arch`` per slice (CPU type and subtype, offset, size, alignment as
a power of two), then each thin binary unchanged at its offset, aligned to its
architecture's page size (arm64: 16 KiB, x86-64: 4 KiB). macOS's loader picks the slice of
its CPU (<mach-o/fat.h>, <mach-o/loader.h>).
"""
from __future__ import annotations

import struct

FAT_MAGIC = 0xCAFEBABE
#: a thin 64-bit Mach-O, as its first four bytes read little-endian
MH_MAGIC_64 = 0xFEEDFACF
CPU_TYPE_X86_64 = 0x01000007
CPU_TYPE_ARM64 = 0x0100000C
#: log2 of the page size of each CPU type: a slice's alignment in the universal file
PAGE_ALIGN = {CPU_TYPE_X86_64: 12, CPU_TYPE_ARM64: 14}


def cpu_type(thin: bytes) -> tuple[int, int]:
    """(cputype, cpusubtype) of a thin little-endian 64-bit Mach-O; ValueError otherwise."""
    if len(thin) < 32 or struct.unpack_from("<I", thin)[0] != MH_MAGIC_64:
        raise ValueError("not a thin 64-bit little-endian Mach-O binary")
    return struct.unpack_from("<ii", thin, 4)


def universal(thins: list[bytes]) -> bytes:
    """The universal binary of ``thins`` (thin 64-bit Mach-O binaries of distinct CPU
    types, x86-64 and arm64), slices in the given order."""
    archs = [cpu_type(t) for t in thins]
    if len({a[0] for a in archs}) != len(archs):
        raise ValueError("two slices of one CPU type")
    for cputype, _ in archs:
        if cputype not in PAGE_ALIGN:
            raise ValueError(f"unknown CPU type {cputype:#x}")
    header = struct.pack(">II", FAT_MAGIC, len(thins))
    offset = len(header) + 20 * len(thins)
    table, body = b"", b""
    for (cputype, subtype), thin in zip(archs, thins):
        align = PAGE_ALIGN[cputype]
        start = -(-offset // (1 << align)) * (1 << align)
        body += b"\0" * (start - offset) + thin
        table += struct.pack(">iiIII", cputype, subtype, start, len(thin), align)
        offset = start + len(thin)
    return header + table + body


def slices(data: bytes) -> list[bytes]:
    """The thin binaries of a universal binary (a thin one: itself)."""
    if struct.unpack_from(">I", data)[0] != FAT_MAGIC:
        cpu_type(data)
        return [data]
    n = struct.unpack_from(">I", data, 4)[0]
    out = []
    for i in range(n):
        _, _, start, size, _ = struct.unpack_from(">iiIII", data, 8 + 20 * i)
        out.append(data[start:start + size])
    return out
