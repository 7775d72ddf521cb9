#!/usr/bin/env python3
"""Cycles in the source's structure: exits 1 if there is one, printing each.
- call graphs, from the objects' symbol tables (nm): an edge a -> b when a.o
  uses a symbol b.o defines; the library's objects and the tool's;
- include graphs of src/ and tools/: an edge a -> b when a file of module a
  includes a header of module b that exists in that folder (a .c with its .h
  is one module, as a reader takes them).
Each cycle is a strongly connected component of more than one module.
usage: scripts/call_cycles.py BUILD_DIR"""
import glob, os, re, subprocess, sys

build = sys.argv[1] if len(sys.argv) > 1 else "build"
top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.setrecursionlimit(10000)


def sccs(edges):
    index, low, stack, on, out, n = {}, {}, [], set(), [], [0]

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
            if len(comp) > 1: out.append(sorted(comp))
    for v in sorted(edges):
        if v not in index: strong(v)
    return out


def call_graph(objdir, least):
    objs = glob.glob(os.path.join(build, "CMakeFiles", objdir, "*.o"))
    if len(objs) < least:  # an empty glob would pass with no edges at all
        sys.exit("call_cycles: found %d objects under %s/CMakeFiles/%s" % (len(objs), build, objdir))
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
    return {a: sorted({defs[s] for s in u if s in defs and defs[s] != a}) for a, u in uses.items()}


def include_graph(folder):
    d = os.path.join(top, folder)
    files = [f for f in os.listdir(d) if f.endswith((".c", ".h", ".cpp"))]
    mod = lambda f: os.path.splitext(f)[0]
    g = {}
    for f in files:
        for inc in re.findall(r'#include\s+"([^"]+)"', open(os.path.join(d, f), errors="replace").read()):
            if os.path.dirname(inc) or inc not in files or mod(inc) == mod(f):
                continue
            g.setdefault(mod(f), set()).add(mod(inc))
    return {a: sorted(b) for a, b in g.items()}


graphs = [("library calls", call_graph("vxt_objects.dir/src", 10)),
          ("tool calls", call_graph("vxt_tool.dir/tools", 5)),
          ("src includes", include_graph("src")),
          ("tools includes", include_graph("tools"))]
found = 0
for what, g in graphs:
    cycles = sccs(g)
    found += len(cycles)
    for c in cycles:
        print("%s: cycle: %s" % (what, " <-> ".join(c)))
    print("%s: %d modules, %d edges, %d cycles" % (what, len(g), sum(len(e) for e in g.values()), len(cycles)))
sys.exit(1 if found else 0)
