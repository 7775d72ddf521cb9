#!/usr/bin/env python3
"""docs/source.md names every file of src/ and tools/, and every src/ or tools/
path it names exists.  Exits 1 and lists what is missing either way.
usage: scripts/source_map.py [REPO_ROOT]"""
import os, re, sys

top = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
doc = open(os.path.join(top, "docs", "source.md"), encoding="utf-8").read()
named = set(re.findall(r"`((?:src|tools)/[A-Za-z0-9_./]+)`", doc))
files = {os.path.relpath(os.path.join(root, f), top).replace(os.sep, "/")
         for d in ("src", "tools") for root, _, names in os.walk(os.path.join(top, d))
         for f in names if f.endswith((".c", ".h", ".cpp"))}
missing, gone = sorted(files - named), sorted(named - files)
for f in missing:
    print("source_map: %s is not in docs/source.md" % f)
for f in gone:
    print("source_map: docs/source.md names %s, which does not exist" % f)
print("source_map: %d files, %d named" % (len(files), len(named)))
sys.exit(1 if missing or gone else 0)
