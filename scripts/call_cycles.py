#!/usr/bin/env python3
"""Cycles in the source's structure: exits 1 if there is one, printing each.
- call graphs, from the objects' symbol tables (nm): an edge a -> b when a.o
  uses a symbol b.o defines; the library's objects and the tool's;
- include graphs of src/ and tools/: an edge a -> b when a file of module a
  includes a header of module b that exists in that tree (a .c with its .h
  is one module, as a reader takes them).
Each cycle is a strongly connected component of more than one module.
And src/'s folders, lowest first as CMakeLists.txt's VXT_SRC_FOLDERS lists
them: every call and include between two folders goes down that order (a
folder uses only the folders before it), so the folder graph has no loop.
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
    objs = glob.glob(os.path.join(build, "CMakeFiles", objdir, "**", "*.o"), recursive=True)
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


def tree_files(folder):
    """{file name: path} of the sources under folder (names are unique)."""
    out = {}
    for root, _, names in os.walk(os.path.join(top, folder)):
        for f in names:
            if f.endswith((".c", ".h", ".cpp")):
                if f in out:
                    sys.exit("call_cycles: %s is in %s and %s" % (f, out[f], root))
                out[f] = os.path.join(root, f)
    return out


def include_graph(folder):
    files = tree_files(folder)
    mod = lambda f: os.path.splitext(f)[0]
    g = {}
    for f in files:
        for inc in re.findall(r'#include\s+"([^"]+)"', open(files[f], errors="replace").read()):
            if os.path.dirname(inc) or inc not in files or mod(inc) == mod(f):
                continue
            g.setdefault(mod(f), set()).add(mod(inc))
    return {a: sorted(b) for a, b in g.items()}


def folder_order():
    cm = open(os.path.join(top, "CMakeLists.txt")).read()
    order = re.search(r"set\(VXT_SRC_FOLDERS ([a-z ]+)\)", cm).group(1).split()
    on_disk = sorted(d for d in os.listdir(os.path.join(top, "src")) if os.path.isdir(os.path.join(top, "src", d)))
    if sorted(order) != on_disk:
        sys.exit("call_cycles: VXT_SRC_FOLDERS %s, src/ holds %s" % (order, on_disk))
    folder = {}
    for f, path in tree_files("src").items():
        folder[os.path.splitext(f)[0]] = os.path.basename(os.path.dirname(path))
    return order, folder


def folder_check(what, g, order, folder):
    """Edges between folders that go up the order (a lower folder using a higher one)."""
    rank = {d: i for i, d in enumerate(order)}
    bad, edges = [], set()
    for a, bs in g.items():
        for b in bs:
            fa, fb = folder.get(a), folder.get(b)
            if fa is None or fb is None or fa == fb:
                continue
            edges.add((fa, fb))
            if rank[fa] < rank[fb]:
                bad.append("%s: %s/%s -> %s/%s goes up the folder order" % (what, fa, a, fb, b))
    return bad, edges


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
order, folder = folder_order()
for what, g in graphs[0], graphs[2]:
    bad, edges = folder_check(what, g, order, folder)
    found += len(bad)
    for b in bad:
        print(b)
    print("%s between src/ folders (%s): %d edges, %d up the order" % (what, " < ".join(order), len(edges), len(bad)))
sys.exit(1 if found else 0)
