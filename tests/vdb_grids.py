"""Write the OpenVDB grids test_vdb_sampler checks libvxt's import against, with
OpenVDB's own Python module (Debian python3-openvdb), not with our code.
usage: vdb_grids.py OUT_DIR"""
import math
import random
import sys

import pyopenvdb as vdb

out = sys.argv[1]
random.seed(7)


def blob(grid, n=(9, 7, 6), at=(0, 0, 0)):
    """Random positive voxels on an n box from index `at`, the rest background."""
    acc = grid.getAccessor()
    for i in range(n[0]):
        for j in range(n[1]):
            for k in range(n[2]):
                acc.setValueOn((at[0] + i, at[1] + j, at[2] + k), 0.2 + 1.8 * random.random())


def save(name, grids, half=False):
    for g in grids:
        g.saveFloatAsHalf = half
    vdb.write("%s/%s.vdb" % (out, name), grids=grids)


# per-axis voxel sizes (a scan with thick slices) and a translation
g = vdb.FloatGrid()
g.name = "density"
g.transform = vdb.createLinearTransform([[0.5, 0, 0, 0], [0, 0.7, 0, 0], [0, 0, 0.3, 0], [1, 2, 3, 1]])
blob(g, at=(-3, 2, 5))
save("aniso", [g])

# a rotation about z by 30 degrees with per-axis sizes, and a translation
c, s = math.cos(math.pi / 6), math.sin(math.pi / 6)
g = vdb.FloatGrid()
g.name = "density"
g.transform = vdb.createLinearTransform(
    [[0.4 * c, 0.4 * s, 0, 0], [-0.6 * s, 0.6 * c, 0, 0], [0, 0, 0.5, 0], [-1, 0.5, 2, 1]])
blob(g)
save("rotated", [g])

# a grid with tiles: a filled 16^3 block (tiles of 8^3 voxels) beside loose voxels
g = vdb.FloatGrid()
g.name = "density"
g.transform = vdb.createLinearTransform(0.25)
g.fill((0, 0, 0), (15, 15, 15), 0.8, True)
blob(g, n=(5, 4, 3), at=(16, 3, 4))
save("tiles", [g])

# two grids, the float one stored as half: --grid picks by name
t = vdb.FloatGrid()
t.name = "temperature"
t.transform = vdb.createLinearTransform(0.5)
blob(t, n=(4, 4, 4))
d = vdb.FloatGrid()
d.name = "density"
d.transform = vdb.createLinearTransform(0.5)
blob(d)
save("two-half", [t, d], half=True)

# a sheared index space: refused
g = vdb.FloatGrid()
g.name = "density"
g.transform = vdb.createLinearTransform([[0.5, 0, 0, 0], [0.3, 0.5, 0, 0], [0, 0, 0.5, 0], [0, 0, 0, 1]])
blob(g)
save("shear", [g])
