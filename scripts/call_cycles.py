#!/usr/bin/env python3
"""Call cycles between src/ files, from the objects' symbol tables (nm): an edge
a -> b when a.o uses a symbol b.o defines.  Prints each cycle (a strongly
connected component of more than one file) and exits 1 if there is one.
usage: scripts/call_cycles.py BUILD_DIR"""
import glob, os, subprocess, sys

build = sys.argv[1] if len(sys.argv) > 1 else "build"
objs = glob.glob(os.path.join(build, "CMakeFiles/vxt_objects.dir/src/*.o"))
if len(objs) < 10:  # an empty glob would pass with no edges at all
    sys.exit("call_cycles: found %d library objects under %s/CMakeFiles/vxt_objects.dir/src" % (len(objs), build))
defs, uses = {}, {}
for o in objs:
    name = os.path.basename(o).split(".")[0]
    out = subprocess.run(["nm", o], capture_output=True, text=True).stdout.split("\n")
    uses[name] = set()
    for line in out:
        p = line.split()
        if len(p) == 3 and p[1] in "TDRB":
            defs[p[2]] = name
        elif len(p) == 2 and p[0] == "U":
            uses[name].add(p[1])
edges = {a: sorted({defs[s] for s in u if s in defs and defs[s] != a}) for a, u in uses.items()}
index, low, stack, on, sccs, n = {}, {}, [], set(), [], [0]
def strong(v):
    index[v] = low[v] = n[0]; n[0] += 1; stack.append(v); on.add(v)
    for w in edges.get(v, []):
        if w not in index:
            strong(w); low[v] = min(low[v], low[w])
        elif w in on:
            low[v] = min(low[v], index[w])
    if low[v] == index[v]:
        comp = []
        while True:
            w = stack.pop(); on.discard(w); comp.append(w)
            if w == v: break
        if len(comp) > 1: sccs.append(sorted(comp))
for v in sorted(edges):
    if v not in index: strong(v)
for c in sccs:
    print("cycle:", " <-> ".join(c))
print("%d files, %d call edges, %d cycles" % (len(edges), sum(len(e) for e in edges.values()), len(sccs)))
sys.exit(1 if sccs else 0)
