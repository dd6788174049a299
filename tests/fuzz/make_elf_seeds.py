#!/usr/bin/env python3
"""Writes small seed files for the ELF probe fuzzer (tests/fuzz/elf_seeds/): a minimal 64-bit
shared object with a dynamic symbol table, a string table and a plugin descriptor, and variants
whose offsets wrap past 2^64 or point outside the file. Run from anywhere; the output is checked
in."""
import os
import struct

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "elf_seeds")
TOP = (1 << 64) - 1


def build(shoff=None, shnum=None, sym_value=None, str_off=None, home_addr=0x1000,
          home_off=None, machine=62, cls=2, etype=3, abi=(1, 0)):
    dynstr = b"\0mimic_plugin_entry\0other\0"
    desc = struct.pack("<IHH", 64, *abi) + b"\0" * 56
    ehsize = 64
    str_at = ehsize
    sym_at = str_at + len(dynstr)
    sym_at += (-sym_at) % 8
    syms = struct.pack("<IBBHQQ", 0, 0, 0, 0, 0, 0)
    syms += struct.pack("<IBBHQQ", 1, 0x11, 0, 3, home_addr if sym_value is None else sym_value, 64)
    desc_at = sym_at + len(syms)
    sh_at = desc_at + len(desc)
    sections = [
        struct.pack("<IIQQQQIIQQ", 0, 0, 0, 0, 0, 0, 0, 0, 0, 0),
        struct.pack("<IIQQQQIIQQ", 0, 11, 2, 0, sym_at, len(syms), 2, 1, 8, 24),  # .dynsym
        struct.pack("<IIQQQQIIQQ", 0, 3, 2, 0, str_at if str_off is None else str_off,
                    len(dynstr), 0, 0, 1, 0),  # .dynstr
        struct.pack("<IIQQQQIIQQ", 0, 1, 3, home_addr, desc_at if home_off is None else home_off,
                    len(desc), 0, 0, 8, 0),  # .data.rel.ro
    ]
    n = len(sections) if shnum is None else shnum
    ident = b"\x7fELF" + bytes([cls, 1, 1, 0]) + b"\0" * 8
    eh = ident + struct.pack("<HHIQQQIHHHHHH", etype, machine, 1, 0, 0,
                             sh_at if shoff is None else shoff, 0, 64, 0, 0, 64, n, 2)
    body = eh + dynstr
    body += b"\0" * (sym_at - len(body)) + syms + desc + b"".join(sections)
    return body


SEEDS = {
    "minimal_plugin.so": build(),
    "abi_2_0.so": build(abi=(2, 0)),
    "shoff_wraps.so": build(shoff=TOP - 4 * 64 + 65),  # shoff + 4 * 64 wraps to 64
    "shnum_huge.so": build(shnum=0xFFFF),
    "sym_value_wraps.so": build(sym_value=TOP - 3),
    "sym_below_section.so": build(sym_value=0x10),
    "dynstr_wraps.so": build(str_off=TOP - 5),
    "home_offset_wraps.so": build(home_off=TOP - 7),
    "aarch64.so": build(machine=183),
    "class32.so": build(cls=1),
    "executable.so": build(etype=2),
}

if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    for name, data in SEEDS.items():
        with open(os.path.join(OUT, name), "wb") as f:
            f.write(data)
    print("wrote %d seeds" % len(SEEDS))
