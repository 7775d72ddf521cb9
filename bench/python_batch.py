#!/usr/bin/env python3
"""Python against C on one batch: 10^6 rays traced by vxt's module (Texture.trace,
one call) and by vxt_trace_batch from C (bench/batch_time.c, the same arrays read
from a file), best of REPEATS each, answers compared bit for bit.
usage: bench/python_batch.py BUILD FILE.vxt [RAYS] [REPEATS]   (bench/python_batch.sh runs it)"""
import os
import subprocess
import sys
import tempfile
import time

build, path = sys.argv[1], sys.argv[2]
n = int(sys.argv[3]) if len(sys.argv) > 3 else 1000000
reps = int(sys.argv[4]) if len(sys.argv) > 4 else 5
sys.path.insert(0, os.path.join(build, "python"))
import numpy as np  # noqa: E402

import vxt  # noqa: E402


def iur(n, lo, hi, rng):
    lo, hi = np.asarray(lo), np.asarray(hi)
    c, r = (lo + hi) / 2, np.linalg.norm(hi - lo) / 2
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    a = np.cross(d, [0.36, 0.48, 0.8])
    a /= np.linalg.norm(a, axis=1)[:, None]
    b = np.cross(d, a)
    rad, phi = r * np.sqrt(rng.random(n)), 2 * np.pi * rng.random(n)
    p = c + a * (rad * np.cos(phi))[:, None] + b * (rad * np.sin(phi))[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):  # slab test: keep the lines that meet the box
        t0, t1 = (lo - p) / d, (hi - p) / d
        near = np.nanmax(np.minimum(t0, t1), axis=1)
        far = np.nanmin(np.maximum(t0, t1), axis=1)
    keep = near < far
    return np.ascontiguousarray((p - 3 * r * d)[keep]), np.ascontiguousarray(d[keep])


def iur_hitting(n, lo, hi, rng):
    """n IUR lines that meet the box (vxt_random_line's definition, drawn in bulk)."""
    o, d = iur(2 * n, lo, hi, rng)
    while len(o) < n:
        o2, d2 = iur(n, lo, hi, rng)
        o, d = np.concatenate([o, o2]), np.concatenate([d, d2])
    return o[:n].copy(), d[:n].copy()


with vxt.open(path) as t:
    info = t.info()
    o, d = iur_hitting(n, info["box_min"], info["box_max"], np.random.default_rng(7))
    with tempfile.TemporaryDirectory() as tmp:
        rays, out = os.path.join(tmp, "rays.f64"), os.path.join(tmp, "tau.f64")
        np.concatenate([o.ravel(), d.ravel()]).tofile(rays)
        c = subprocess.run([os.path.join(build, "vxt_batch_time"), path, rays, out, str(reps)],
                           capture_output=True, text=True, check=True).stdout
        c_s = float(c.split("best of")[1].split(":")[1].split("s,")[0])
        c_tau = np.fromfile(out)
    best = 1e30
    for _ in range(reps):
        t0 = time.perf_counter()
        tau = t.trace(o, d)
        best = min(best, time.perf_counter() - t0)
    same = np.array_equal(tau, c_tau)
print("%s: %d IUR lines, best of %d: C %.1f ns a ray, Python %.1f ns a ray, Python/C %.3f; answers %s" %
      (os.path.basename(path), n, reps, c_s * 1e9 / n, best * 1e9 / n, best / c_s,
       "identical" if same else "DIFFER"))
sys.exit(0 if same else 1)
