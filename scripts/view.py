#!/usr/bin/env python3
"""Open a face-pair texture in the browser: export a level's tables for the WebGL2
viewer (viewer/, shaders/vxt_pairs_es.glsl) and serve them from localhost.
docs/gpu.md "In the browser".

usage: scripts/view.py FILE.vxt [--level L] [--port P] [--dir DIR] [--no-serve]
  writes DIR (default: a temporary folder) with index.html, viewer.js,
  vxt_pairs_es.glsl, tables.json (the export's layout and the file's facts) and
  tables.f32 (the level's tables, float32, layers x height x width, little-endian),
  then serves DIR on 127.0.0.1:P (default 8765; 0 picks a free port) and prints
  the address.  --no-serve only writes DIR.
The build's Python module must be importable (PYTHONPATH=build/python)."""
import argparse
import functools
import http.server
import json
import os
import shutil
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "build", "python"))
import vxt  # noqa: E402


def export(path, level, out):
    """Write the viewer's files for level `level` of `path` into `out`."""
    with vxt.open(path) as t:
        info = t.info()
        if info["param"] != "pairs":
            raise SystemExit("view: %s has %s tables; the viewer samples face-pair tables" % (path, info["param"]))
        tables, lay = t.export(level)
    lay.update(box_min=info["box_min"], box_max=info["box_max"], world_to_object=info["world_to_object"],
               has_transform=info["has_transform"])
    size = os.path.getsize(path)
    lay["facts"] = "%s: face pairs, %d x %d nodes on face 4, %s, %d levels (showing %d), %d bytes, format %d.%d" % (
        os.path.basename(path), lay["grid"][4][0], lay["grid"][4][1], lay["interp"], info["levels"], level, size,
        *info["format_version"])
    os.makedirs(out, exist_ok=True)
    tables.astype("<f4").tofile(os.path.join(out, "tables.f32"))
    with open(os.path.join(out, "tables.json"), "w") as f:
        json.dump(lay, f)
    for src in ("viewer/index.html", "viewer/viewer.js", "shaders/vxt_pairs_es.glsl"):
        shutil.copy(os.path.join(here, "..", src), out)
    return lay


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("file")
    ap.add_argument("--level", type=int, default=0)
    ap.add_argument("--port", type=int, default=8765)
    ap.add_argument("--dir")
    ap.add_argument("--no-serve", action="store_true")
    a = ap.parse_args()
    out = a.dir or tempfile.mkdtemp(prefix="vxt-view-")
    export(a.file, a.level, out)
    if a.no_serve:
        print("view: wrote %s" % out)
        return
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=out)
    srv = http.server.ThreadingHTTPServer(("127.0.0.1", a.port), handler)
    print("vxt view: http://127.0.0.1:%d/index.html  (Ctrl-C stops)" % srv.server_address[1], flush=True)
    try:
        srv.serve_forever()
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
