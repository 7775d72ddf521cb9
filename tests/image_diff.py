"""Per-pixel differences of premultiplied R, G, B, A images (EXR, read with
OpenImageIO's Python module), and bounds a check asserts on them.
usage: image_diff.py A.exr B.exr [--max KEY=VALUE ...] [--json OUT]
Prints one line of statistics; exits 1 when a bound is exceeded.  Keys:
dl_p99 (|dL| largest over R, G, B, all pixels), dl_cov_p99 and dl_cov_mean (on
the pixels either image covers, alpha > 0.01), da_p99 (|d alpha|)."""
import json
import sys

import numpy as np
import OpenImageIO as oiio


def read(path):
    img = oiio.ImageInput.open(path)
    if img is None:
        sys.exit("image_diff: cannot read %s: %s" % (path, oiio.geterror()))
    spec = img.spec()
    px = np.asarray(img.read_image(format="float")).reshape(spec.height, spec.width, spec.nchannels)
    names = list(spec.channelnames)
    img.close()
    return px[..., [names.index(c) for c in "RGBA"]]


a, b = read(sys.argv[1]), read(sys.argv[2])
if a.shape != b.shape:
    sys.exit("image_diff: %s is %s, %s is %s" % (sys.argv[1], a.shape, sys.argv[2], b.shape))
dl = np.abs(a[..., :3] - b[..., :3]).max(axis=2)
da = np.abs(a[..., 3] - b[..., 3])
cov = np.maximum(a[..., 3], b[..., 3]) > 0.01
s = {"pixels": int(dl.size), "covered": int(cov.sum()), "dl_p99": float(np.percentile(dl, 99)),
     "dl_max": float(dl.max()), "dl_cov_p99": float(np.percentile(dl[cov], 99)) if cov.any() else 0.0,
     "dl_cov_mean": float(dl[cov].mean()) if cov.any() else 0.0, "da_p99": float(np.percentile(da, 99)),
     "da_max": float(da.max()), "l_max": [float(a[..., :3].max()), float(b[..., :3].max())]}
print("%s vs %s: %d pixels (%d covered): |dL| p99 %.4f max %.4f, covered p99 %.4f mean %.4f; |d alpha| p99 %.4f "
      "max %.4f; largest L %.3f / %.3f" % (sys.argv[1], sys.argv[2], s["pixels"], s["covered"], s["dl_p99"],
                                           s["dl_max"], s["dl_cov_p99"], s["dl_cov_mean"], s["da_p99"],
                                           s["da_max"], s["l_max"][0], s["l_max"][1]))
bad = 0
args = sys.argv[3:]
for i, arg in enumerate(args):
    if arg == "--max":
        key, val = args[i + 1].split("=")
        if not s[key] <= float(val):
            print("image_diff: %s = %.4g exceeds %s" % (key, s[key], val))
            bad = 1
    if arg == "--json":
        json.dump(s, open(args[i + 1], "w"))
sys.exit(bad)
