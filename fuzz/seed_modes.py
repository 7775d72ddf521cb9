#!/usr/bin/env python3
"""Copy each .vxt in SRC to DST twice: as it is, and with its second-last byte's
bits 1, 2, 4, 16, 32 and 64 set, so fuzz_open runs its costlier query families (batches,
export, lazy read, settings and a budgeted rewrite, a file round trip, a stored rewrite with bytes changed) on it.  Such a byte is part of a checksum, which fuzz and
coverage builds accept.  usage: seed_modes.py SRC DST"""
import os
import sys

src, dst = sys.argv[1], sys.argv[2]
os.makedirs(dst, exist_ok=True)
for name in sorted(os.listdir(src)):
    if not name.endswith(".vxt"):
        continue
    data = bytearray(open(os.path.join(src, name), "rb").read())
    open(os.path.join(dst, name), "wb").write(data)
    if len(data) >= 2:
        data[-2] |= 0x77
        open(os.path.join(dst, name[:-4] + "-modes.vxt"), "wb").write(data)
