"""The archive's binaries are lean (issue 14, item 4): no debug sections and no static symbol table in
binaries/linux64/TankerSlosh.so (ELF) and binaries/win64/TankerSlosh.dll (PE/COFF), while the FMI
functions stay exported. Rests on the ELF and PE/COFF file formats, read here directly from the bytes
(no binutils), so it does not trust the strip step it checks."""

import struct
import zipfile
from pathlib import Path

import pytest

from conftest import ROOT

FMU = ROOT / "target" / "fmu" / "TankerSlosh.fmu"


def binary(name):
    with zipfile.ZipFile(FMU) as z:
        return z.read(name)


def elf_sections(b):
    """Section names of a little-endian ELF64 file."""
    assert b[:4] == b"\x7fELF" and b[4] == 2 and b[5] == 1, "not a little-endian ELF64 file"
    shoff, = struct.unpack_from("<Q", b, 0x28)
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", b, 0x3A)
    headers = [struct.unpack_from("<IIQQQQIIQQ", b, shoff + i * shentsize) for i in range(shnum)]
    strtab = headers[shstrndx]
    names = b[strtab[4]:strtab[4] + strtab[5]]
    return [names[h[0]:names.index(b"\0", h[0])].decode() for h in headers]


def pe_sections(b):
    """(section names, PointerToSymbolTable, NumberOfSymbols) of a PE file; long names ("/n") are
    resolved through the COFF string table when there is one."""
    pe, = struct.unpack_from("<I", b, 0x3C)
    assert b[pe:pe + 4] == b"PE\0\0", "not a PE file"
    machine, nsec, _, symptr, nsym, optsize, _ = struct.unpack_from("<HHIIIHH", b, pe + 4)
    assert machine == 0x8664, "not x86-64"
    first = pe + 24 + optsize
    names = []
    for i in range(nsec):
        raw = b[first + 40 * i:first + 40 * i + 8].rstrip(b"\0").decode()
        if raw.startswith("/") and symptr:
            off = symptr + 18 * nsym + int(raw[1:])
            raw = b[off:b.index(b"\0", off)].decode()
        names.append(raw)
    return names, symptr, nsym


@pytest.fixture(scope="module")
def archive():
    assert FMU.is_file(), f"{FMU} is missing: run scripts/build_fmu.sh first"
    with zipfile.ZipFile(FMU) as z:
        return set(z.namelist())


def test_linux_binary_has_no_debug_information(archive):
    b = binary("binaries/linux64/TankerSlosh.so")
    names = elf_sections(b)
    assert ".text" in names and ".dynsym" in names, names
    assert [n for n in names if n.startswith(".debug") or n in (".symtab", ".strtab")] == [], names
    assert b"fmi2DoStep\0" in b and b"fmi2Instantiate\0" in b


def test_windows_binary_has_no_debug_information(archive):
    assert "binaries/win64/TankerSlosh.dll" in archive
    b = binary("binaries/win64/TankerSlosh.dll")
    names, symptr, nsym = pe_sections(b)
    assert ".text" in names and ".edata" in names, names
    assert (symptr, nsym) == (0, 0), "a COFF symbol table is left"
    assert [n for n in names if n.startswith(".debug") or n.startswith("/")] == [], names
    assert b"fmi2DoStep\0" in b and b"fmi2Instantiate\0" in b
