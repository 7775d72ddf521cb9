import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import vxt

# a cloud of three Gaussian puffs on a 64^3 grid over the unit box, density[z, y, x]
z, y, x = np.mgrid[0:1:64j, 0:1:64j, 0:1:64j]
puffs = [(0.5, 0.45, 0.5, 0.18, 6), (0.32, 0.5, 0.45, 0.1, 9), (0.68, 0.55, 0.55, 0.12, 8)]
density = sum(k * np.exp(-((x - a) ** 2 + (y - b) ** 2 + (z - c) ** 2) / (2 * s * s)) for a, b, c, s, k in puffs)

with vxt.bake(density, spacing=(1 / 63,) * 3, cells=16) as t:
    t.write("numpy-cloud.vxt")
    # a pinhole camera at z = -1.5 looking at the box centre: one ray per pixel
    n = 256
    v, u = np.mgrid[1:-1:n * 1j, -1:1:n * 1j] * 0.5
    dirs = np.stack([u, v, np.ones_like(u)], axis=-1).reshape(-1, 3)
    eye = np.tile([0.5, 0.5, -1.5], (n * n, 1))
    tau, T = t.trace(eye, dirs, transmittance=True)  # 65 536 rays, one call, no Python loop

plt.imsave(sys.argv[1] if len(sys.argv) > 1 else "cloud.png", T.reshape(n, n), cmap="gray", vmin=0, vmax=1)
print("max tau %.3f, mean transmittance %.3f" % (tau.max(), T.mean()))
