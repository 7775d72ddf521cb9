"""libvxt from Python: volumetric textures of optical depth.

Bake a NumPy density or a scene into a texture, open and write ``.vxt`` files,
trace millions of rays from NumPy arrays without a Python loop (the library's
batch path, the GIL released), export the tables as arrays.  Errors the
library reports raise :class:`VxtError` with its message (which file, which
field, what was expected) and its ``vxt_result`` code.

>>> import numpy as np, vxt
>>> z, y, x = np.mgrid[-1:1:32j, -1:1:32j, -1:1:32j]
>>> cloud = np.exp(-4 * (x * x + y * y + z * z)).astype(np.float32)
>>> with vxt.bake(cloud, spacing=(1 / 32,) * 3, cells=12) as t:
...     tau = t.trace([[0.5, 0.5, -2.0]], [[0.0, 0.0, 1.0]])
"""

import builtins as _builtins
import os as _os

import numpy as _np

from ._vxt import Texture, VxtError, version as _version
from ._vxt import open as _open

__all__ = ["Texture", "VxtError", "open", "bake", "scene_tau", "verify", "version", "HIT_MISS", "HIT_INSIDE",
           "HIT_EDGE", "HIT_RADIANCE"]

__version__ = _version()[0]

# vxt_hit flags (include/vxt.h)
HIT_MISS, HIT_INSIDE, HIT_EDGE, HIT_COARSER, HIT_NODATA = 1, 2, 4, 8, 16
HIT_ESTIMATE, HIT_PROFILE, HIT_SKETCH, HIT_LIGHT, HIT_RADIANCE = 32, 64, 128, 256, 512


def version():
    """(library version string, (major, minor, patch), (format major, format minor))."""
    return _version()


def open(path, lazy=False, cache_bytes=0, resident="f32"):  # noqa: A001 (the module's verb, as vxt_open_file)
    """Open a ``.vxt`` file, checking every byte it reads.

    ``lazy``: map the file and decode chunks on demand, at most ``cache_bytes``
    of them kept (0: the library's default, 64 MiB).  ``resident``: how a
    face-pair file's tables are held once read, ``"f32"``, ``"f16"`` or ``"q8"``
    (``vxt_texture_hold``; ``info()["resident_max_dt"]`` gives the largest
    change holding made).  Returns a :class:`Texture`; use it as a context
    manager, or call ``close()``.
    """
    return _open(_os.fspath(path), lazy=bool(lazy), cache_bytes=int(cache_bytes), resident=str(resident))


def _options(cells, angles, max_error, levels, threads, param, interp):
    return (int(cells), int(angles), float(max_error), int(levels), int(threads), str(param), str(interp))


def bake(density=None, *, scene=None, file=None, grid=None, spacing=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0),
         axes="zyx", scale=1.0, cells=16, angles=16, max_error=0.0, levels=0, threads=0, param="pairs",
         interp="cubic"):
    """Bake a density array or a scene into a :class:`Texture`.

    ``density``: a 3D array of densities at voxel centres.  ``axes`` names its
    axes in order: ``"zyx"`` (the default: ``density[z, y, x]``, x varying
    fastest as NRRD and raw files store voxels) or ``"xyz"``
    (``density[x, y, z]``, as OpenVDB's ``copyToArray`` gives).  The array may
    be C- or Fortran-ordered and of any real dtype; only its indices matter.
    Voxel ``(i, j, k)`` (along x, y, z) sits at ``origin + (i, j, k) * spacing``,
    and the density is ``scale`` times the value, trilinear between voxels.

    ``scene``: instead, a scene text or the path of a scene file (docs/scene.md).
    ``file``: instead, a volume file, NRRD (``.nhdr``, ``.nrrd``) or OpenVDB
    (``.vdb``; ``grid`` names the grid, else the first float grid), placed as
    the file says; ``scale`` multiplies its normalized values.

    The rest are ``vxt bake``'s options: ``cells`` along the longest edge,
    ``angles`` direction samples per axis (per-face kinds), ``max_error`` a
    table budget in tau (0: flat tables), ``levels`` of detail (0: all),
    ``threads`` (0: every core), ``param`` (``"pairs"``, ``"hemioct"``,
    ``"paper"``) and ``interp`` (``"cubic"``, ``"bilinear"``).
    """
    opts = _options(cells, angles, max_error, levels, threads, param, interp)
    if (density is not None) + (scene is not None) + (file is not None) != 1:
        raise ValueError("vxt.bake: give one of a density array, a scene or a file")
    if file is not None:
        return _vxt_bake_file(_os.fspath(file), None if grid is None else str(grid), float(scale), opts)
    if scene is not None:
        if _os.path.isfile(scene):
            with _builtins.open(scene, encoding="utf-8") as f:
                text, name = f.read(), _os.fspath(scene)
        else:
            text, name = str(scene), "scene"
        return _vxt_bake_scene(text, name, opts)
    a = _np.asarray(density)
    if a.ndim != 3:
        raise ValueError("vxt.bake: density must be a 3D array, not %dD" % a.ndim)
    if a.dtype.kind not in "biuf":
        raise TypeError("vxt.bake: density must hold real numbers, not %s" % a.dtype)
    if axes == "xyz":
        a = a.transpose(2, 1, 0)
    elif axes != "zyx":
        raise ValueError("vxt.bake: axes must be 'zyx' or 'xyz', not %r" % (axes,))
    if not _np.all(_np.isfinite(a)):
        raise ValueError("vxt.bake: density holds NaN or infinite values")
    a = _np.ascontiguousarray(a, dtype=_np.float32)
    sp = tuple(float(s) for s in spacing)
    org = tuple(float(o) for o in origin)
    if len(sp) != 3 or len(org) != 3:
        raise ValueError("vxt.bake: spacing and origin take three numbers each")
    return _vxt_bake_volume(a, sp, org, float(scale), opts)


def scene_tau(scene, origins, dirs):
    """The exact optical depth of a scene (text or file) along (N, 3) rays, s >= 0:
    the closed-form line integrals the tests hold lookups to."""
    if _os.path.isfile(scene):
        with _builtins.open(scene, encoding="utf-8") as f:
            text, name = f.read(), _os.fspath(scene)
    else:
        text, name = str(scene), "scene"
    return _vxt_scene_tau(text, name, origins, dirs)


def verify(path):
    """Check every chunk of a file (as ``vxt verify``): a list of what is wrong, empty if nothing."""
    bad = []
    try:
        t = open(path, lazy=True)
    except VxtError as e:
        return [e.args[0]]
    with t:
        for i in range(t.chunk_count()):
            msg = t.check_chunk(i)
            if msg is not None:
                bad.append(msg)
    return bad


from ._vxt import _bake_file as _vxt_bake_file  # noqa: E402
from ._vxt import _bake_scene as _vxt_bake_scene  # noqa: E402
from ._vxt import _bake_volume as _vxt_bake_volume  # noqa: E402
from ._vxt import _scene_tau as _vxt_scene_tau  # noqa: E402
