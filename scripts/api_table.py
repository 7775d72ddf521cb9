#!/usr/bin/env python3
"""docs/library.md's table of public functions ("Every public function and what it
does with bad input") names every VXT_API function of include/vxt.h exactly once,
and no other: a function added to the header without its error behaviour written
down fails this check (ctest api_table).
usage: scripts/api_table.py [REPO_ROOT]"""
import os
import re
import sys

top = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
header = open(os.path.join(top, "include", "vxt.h"), encoding="utf-8").read()
doc = open(os.path.join(top, "docs", "library.md"), encoding="utf-8").read()
declared = re.findall(r"VXT_API\s+[^;(]*?\b(vxt_\w+)\s*\(", header)
start = doc.find("<!-- api-table")
if start < 0:
    sys.exit("docs/library.md: no <!-- api-table --> marker before the function table")
rows = []
for line in doc[start:].splitlines()[1:]:
    if not line.startswith("|"):
        if rows:
            break
        continue
    rows.append(line)
listed = []
for row in rows[2:]:  # the heading and the rule
    first = row.split("|")[1]
    listed += re.findall(r"`(vxt_\w+)`", first)
bad = 0
for name in sorted(set(declared) - set(listed)):
    print("docs/library.md: %s is declared in include/vxt.h but not in the function table" % name)
    bad += 1
for name in sorted(set(listed) - set(declared)):
    print("docs/library.md: %s is in the function table but not declared in include/vxt.h" % name)
    bad += 1
for name in sorted({n for n in listed if listed.count(n) > 1}):
    print("docs/library.md: %s is in the function table more than once" % name)
    bad += 1
if bad:
    sys.exit(1)
print("api_table: %d functions, each in the table once" % len(declared))
