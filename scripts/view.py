#!/usr/bin/env python3
"""Open a face-pair texture in the browser: export a level's tables for the WebGL2
viewer (viewer/, shaders/vxt_pairs_es.glsl) and serve them from localhost.
docs/gpu.md "In the browser".

usage: scripts/view.py FILE.vxt [--level L] [--port P] [--dir DIR] [--no-serve]
  writes DIR (default: a temporary folder) with index.html, viewer.js,
  vxt_pairs_es.glsl, tables.json (the export's layout, each level's grids, scales
  and first row, the file's facts) and tables.f32 (levels L .. the coarsest, at
  most 8, stacked down the rows of 15 layers: float32, layers x rows x width,
  little-endian), and for a file with radiance tables (exported from level 0)
  tables.radiance.f32 (15 layers of level 0's rows, two values a texel: the light
  toward the pair's face f, toward g; the page draws the lit cloud),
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

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "build", "python"))
import vxt  # noqa: E402


def export(path, first, out):
    """Write the viewer's files for levels `first` .. the coarsest of `path` into `out`:
    each level's 15 layers stacked down the rows of one 15-layer array (level l from
    row yoff[l]), as shaders/vxt_pairs_es.glsl reads them."""
    with vxt.open(path) as t:
        info = t.info()
        if info["param"] != "pairs":
            raise SystemExit("view: %s has %s tables; the viewer samples face-pair tables" % (path, info["param"]))
        parts = [t.export(level) for level in range(first, info["levels"])][:8]  # VXT_ES_MAX_LEVELS
        # radiance tables (level 0 only): S toward the pair's face f and toward g, RG
        rad = t.export_radiance()[0] if info["radiance"] and first == 0 else None
        # emission tables (with radiance, level 0): the light emitted toward f and toward g, RG
        emis = t.export_emission()[0] if rad is not None and info["emission"] else None
    lay = dict(parts[0][1])
    width, height = max(p[1]["width"] for p in parts), sum(p[1]["height"] for p in parts)
    tables = np.zeros((15, height, width), dtype="<f4")
    levels, y = [], 0
    for tab, L in parts:
        tables[:, y:y + L["height"], :L["width"]] = tab
        levels.append(dict(grid=L["grid"], pos_scale=L["pos_scale"], yoff=y))
        y += L["height"]
    m = info["world_to_object"]
    det = (m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8])
           + m[2] * (m[4] * m[9] - m[5] * m[8]))
    lay.update(width=width, height=height, levels=levels, box_min=info["box_min"], box_max=info["box_max"],
               world_to_object=m, has_transform=info["has_transform"], w2o_scale=abs(det) ** (1 / 3) or 1)
    if rad is not None:
        lay.update(radiance=True, rad_width=rad.shape[2], rad_height=rad.shape[1], light_dir=info["light_dir"],
                   light_rgb=[c * a for c, a in zip(info["light_color"], info["albedo"])], phase_g=info["phase_g"],
                   emission=emis is not None, emission_rgb=list(info["emission_color"]))
    size = os.path.getsize(path)
    lay["facts"] = ("%s: face pairs, %d x %d nodes on face 4, %s, levels %d-%d of %d (picked by footprint), "
                    "%d bytes, format %d.%d%s") % (os.path.basename(path), lay["grid"][4][0], lay["grid"][4][1],
                                                   lay["interp"], first, first + len(parts) - 1, info["levels"], size,
                                                   *info["format_version"],
                                                   (", lit (radiance%s, level 0)" % (" and emission" if emis is not None
                                                                                    else "")) if rad is not None
                                                   else "")
    os.makedirs(out, exist_ok=True)
    tables.tofile(os.path.join(out, "tables.f32"))
    if rad is not None:
        rad.astype("<f4").tofile(os.path.join(out, "tables.radiance.f32"))
    elif os.path.exists(os.path.join(out, "tables.radiance.f32")):
        os.unlink(os.path.join(out, "tables.radiance.f32"))
    if emis is not None:
        emis.astype("<f4").tofile(os.path.join(out, "tables.emission.f32"))
    elif os.path.exists(os.path.join(out, "tables.emission.f32")):
        os.unlink(os.path.join(out, "tables.emission.f32"))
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
