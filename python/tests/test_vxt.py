"""The Python module against the C tool on the same files and rays, the axis
order of a NumPy bake against a NRRD file of the same voxels, bad arguments,
threads and reference counts.  Run by ctest (the `python` test) with
PYTHONPATH=build/python, VXT_TOOL the tool, VXT_WORK a scratch directory."""

import gc
import os
import subprocess
import sys
import threading

import numpy as np
import pytest

import vxt

TOOL = os.environ.get("VXT_TOOL", "vxt")
SRC = os.environ.get("VXT_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
WORK = os.environ.get("VXT_WORK", "/tmp/vxt-python-work")
SCENE = os.path.join(SRC, "examples", "cloud.scene")
DISNEY = os.path.join(SRC, "..", "shared", "data", "wdas_cloud", "wdas_cloud_sixteenth_126x86x154_uint8")
os.makedirs(WORK, exist_ok=True)


def tool(*args, stdin=None):
    r = subprocess.run([TOOL, *args], input=stdin, capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stderr
    return r.stdout


def tool_trace(path, o, d, *flags):
    text = "".join("%.17g %.17g %.17g %.17g %.17g %.17g\n" % (*a, *b) for a, b in zip(o, d))
    return [line.split() for line in tool("trace", path, *flags, stdin=text).splitlines()]


def iur_lines(n, lo, hi, seed=1):
    """Isotropic uniform random lines through the box [lo, hi] (as vxt_random_line)."""
    rng = np.random.default_rng(seed)
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    c, r = (lo + hi) / 2, np.linalg.norm(hi - lo) / 2
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    e1 = np.cross(d, [0.577, 0.577, 0.577] + rng.normal(scale=0.01, size=3))
    e1 /= np.linalg.norm(e1, axis=1)[:, None]
    e2 = np.cross(d, e1)
    rad, phi = r * np.sqrt(rng.random(n)), 2 * np.pi * rng.random(n)
    p = c + e1 * (rad * np.cos(phi))[:, None] + e2 * (rad * np.sin(phi))[:, None]
    return p - 3 * r * d, d


@pytest.fixture(scope="module")
def cloud():
    """The demo cloud baked by the module at 8 cells, and its file."""
    path = os.path.join(WORK, "cloud8.vxt")
    t = vxt.bake(scene=SCENE, cells=8)
    t.write(path)
    yield t, path
    t.close()


def test_trace_equals_tool(cloud):
    t, path = cloud
    o, d = iur_lines(200, (0, 0, 0), (1, 1, 1))
    tau, T = t.trace(o, d, transmittance=True)
    rows = tool_trace(path, o, d)
    assert len(rows) == 200
    want = np.array([[float(x) for x in r[:2]] for r in rows])
    assert np.allclose(tau, want[:, 0], rtol=1e-8, atol=1e-9)  # the tool prints 9 digits
    assert np.allclose(T, want[:, 1], rtol=1e-8, atol=1e-9)
    assert (tau > 0).sum() > 80 and np.allclose(T, np.exp(-tau), rtol=1e-15, atol=0)


def test_resident_forms_equal_tool(cloud):
    t, path = cloud
    o, d = iur_lines(300, (0, 0, 0), (1, 1, 1), seed=3)
    f32 = t.trace(o, d)
    for form in ("f16", "q8"):
        with vxt.open(path, resident=form) as h:
            info = h.info()
            assert info["resident"] == form and 0 < info["resident_max_dt"] < 0.01
            got = h.trace(o, d)
            want = np.array([float(r[0]) for r in tool_trace(path, o, d, "--resident", form)])
            assert np.allclose(got, want, rtol=1e-8, atol=1e-9)  # the tool prints 9 digits
            # a lookup moves by at most the kernel's weight sum (1.25^4) times a value's change
            assert np.max(np.abs(got - f32)) <= 2.45 * info["resident_max_dtau"] and np.any(got != f32)
    assert vxt.open(path).info()["resident"] == "f32"
    with pytest.raises(ValueError, match="'q4' is not"):
        vxt.open(path, resident="q4")


def test_bake_equals_tool_bake(cloud):
    t, _ = cloud
    path = os.path.join(WORK, "cloud8-tool.vxt")
    tool("bake", SCENE, "--cells", "8", "-o", path)
    with vxt.open(path) as u:
        o, d = iur_lines(500, (0, 0, 0), (1, 1, 1), seed=2)
        assert np.array_equal(t.trace(o, d), u.trace(o, d))  # one baker: the same bits
        assert u.info()["value_count"] == t.info()["value_count"]


def test_hits_equal_tool(cloud):
    t, path = cloud
    o = np.array([[0.5, 0.5, -2.0], [0.3, 0.6, -2.0], [3.0, 3.0, 3.0], [0.5, 0.5, 0.5]])
    d = np.array([[0.0, 0.0, 1.0], [0.1, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    h = t.hits(o, d)
    rows = tool_trace(path, o, d, "--hit")
    for i, r in enumerate(rows):
        kv = dict(x.split("=") for x in r[2:])
        assert h["face"][i] == int(kv["face"]) and h["flags"][i] == int(kv["flags"])
        assert abs(h["tau"][i] - float(r[0])) <= 1e-8 * (1 + float(r[0]))
        if h["face"][i] >= 0:
            assert abs(h["u"][i] - float(kv["u"])) < 1e-6 and abs(h["v"][i] - float(kv["v"])) < 1e-6
    assert h["flags"][2] & vxt.HIT_MISS and h["face"][2] == -1 and h["tau"][2] == 0
    assert h["flags"][3] & vxt.HIT_INSIDE and 0 < h["tau"][3] < h["tau_chord"][3]
    assert h["radiance"].shape == (4, 3) and np.all(h["radiance"] == 0)


def test_segments(cloud):
    t, _ = cloud
    o, d = iur_lines(300, (0, 0, 0), (1, 1, 1), seed=3)
    a, b = o, o + 10 * d  # the whole chord: as the ray
    assert np.allclose(t.trace_segment(a, b), t.trace(o, d), rtol=1e-12, atol=1e-12)
    half = t.trace_segment(a, o + 3 * np.sqrt(3) / 2 * d)  # up to the line's point nearest the centre
    assert np.all(half <= t.trace(o, d) + 1e-12) and half.sum() > 0


def read_raw():
    with open(DISNEY + ".raw", "rb") as f:
        return np.frombuffer(f.read(), dtype=np.uint8).reshape(154, 86, 126)  # z, y, x: x fastest


@pytest.mark.skipif(not os.path.exists(DISNEY + ".nhdr"), reason="../shared/data not beside the clone")
def test_numpy_axes_against_nrrd():
    """A NumPy bake of the Disney cloud's voxels answers as `vxt bake` of its NRRD file,
    whatever the array's memory order, and only with the axes named rightly."""
    path = os.path.join(WORK, "disney8.vxt")
    tool("bake", DISNEY + ".nhdr", "--scale", "0.05", "--cells", "8", "-o", path)
    raw = read_raw()
    sp = (3.3333333,) * 3
    with vxt.open(path) as ref:
        info = ref.info()
        o, d = iur_lines(400, info["box_min"], info["box_max"], seed=4)
        want = ref.trace(o, d)
        assert want.max() > 1
        zyx = raw.astype(np.float32) / 255
        variants = {
            "zyx, C order": dict(density=zyx),
            "zyx, Fortran order": dict(density=np.asfortranarray(zyx)),
            "xyz, C order": dict(density=np.ascontiguousarray(zyx.transpose(2, 1, 0)), axes="xyz"),
            "uint8 with scale 1/255": dict(density=raw, scale=1 / 255),
        }
        for name, kw in variants.items():
            kw.setdefault("scale", 1.0)
            kw["scale"] *= 0.05
            with vxt.bake(spacing=sp, cells=8, **kw) as t:
                assert t.info()["box_max"] == pytest.approx(info["box_max"], rel=1e-9), name
                got = t.trace(o, d)
                assert np.allclose(got, want, rtol=2e-5, atol=1e-6), name
        # the file itself, NRRD and OpenVDB, as the tool reads it
        with vxt.bake(file=DISNEY + ".nhdr", scale=0.05, cells=8) as t:
            assert np.array_equal(t.trace(o, d), want)
        vdb = os.path.join(os.path.dirname(DISNEY), "wdas_cloud_sixteenth.vdb")
        tool("bake", vdb, "--scale", "0.05", "--cells", "8", "-o", path + ".vdb.vxt")
        with vxt.bake(file=vdb, scale=0.05, cells=8) as t, vxt.open(path + ".vdb.vxt") as u:
            assert np.array_equal(t.trace(o, d), u.trace(o, d))
        with pytest.raises(vxt.VxtError, match="nope"):
            vxt.bake(file=vdb, grid="nope")
        # the same array with its axes misnamed is another cloud
        with vxt.bake(zyx.transpose(2, 1, 0).copy(), spacing=sp, cells=8, scale=0.05) as wrong:
            assert wrong.info()["box_max"] != pytest.approx(info["box_max"], rel=1e-3)


def test_bad_arguments(cloud):
    t, _ = cloud
    o = np.zeros((4, 3))
    o[:, 2] = -2
    d = np.tile([0.0, 0.0, 1.0], (4, 1))
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        t.trace(np.zeros((4, 2)), d)
    with pytest.raises(ValueError, match="shape"):
        t.trace(np.zeros((4, 3, 1)), d)
    with pytest.raises(ValueError, match="has 3 rows, the first array 4"):
        t.trace(o, d[:3])
    with pytest.raises(TypeError, match="real numbers"):
        t.trace(o.astype(complex), d)
    with pytest.raises(TypeError, match="real numbers"):
        t.trace([["a", "b", "c"]], [[0, 0, 1]])
    bad = o.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match=r"origins\[2, 1\] is nan"):
        t.trace(bad, d)
    with pytest.raises(ValueError, match=r"dirs\[0, 2\] is infinite"):
        t.trace(o, np.where(d == 1, np.inf, d))
    with pytest.raises(TypeError):
        t.trace(o)
    # a view with strides, integers, one (3,) ray: converted, the same answers
    wide = np.zeros((4, 6))
    wide[:, ::2] = o
    assert np.array_equal(t.trace(wide[:, ::2], d), t.trace(o, d))
    assert np.array_equal(t.trace(o.astype(np.int64), d.astype(np.int32)), t.trace(o, d))
    assert np.array_equal(t.trace(o[0], d[0]), t.trace(o[:1], d[:1]))
    assert t.trace(np.zeros((0, 3)), np.zeros((0, 3))).shape == (0,)
    with pytest.raises(ValueError, match="density must be a 3D array"):
        vxt.bake(np.zeros((4, 4)))
    with pytest.raises(ValueError, match="NaN or infinite"):
        vxt.bake(np.full((4, 4, 4), np.nan))
    with pytest.raises(ValueError, match="axes"):
        vxt.bake(np.zeros((4, 4, 4)), axes="yxz")
    with pytest.raises(ValueError, match="one of a density array, a scene or a file"):
        vxt.bake()
    with pytest.raises(ValueError, match="one of"):
        vxt.bake(np.ones((4, 4, 4)), scene=SCENE)
    with pytest.raises(vxt.VxtError, match="cells = 0: expected 1 .. 65536"):
        vxt.bake(np.ones((4, 4, 4)), cells=0)
    with pytest.raises(ValueError, match="param"):
        vxt.bake(scene=SCENE, param="spiral")


def test_library_errors():
    with pytest.raises(vxt.VxtError) as e:
        vxt.open(os.path.join(WORK, "missing.vxt"))
    assert "missing.vxt" in e.value.args[0] and e.value.args[1] == 3  # VXT_ERR_IO
    with pytest.raises(vxt.VxtError) as e:
        vxt.bake(scene="box 0 0 0 1 1 1\ngaussian 0.5 0.5 oops 0.1 1\n")
    assert e.value.args[1] == 13 and "scene" in e.value.args[0]  # VXT_ERR_PARSE, naming the line
    path = os.path.join(WORK, "damaged.vxt")
    good = os.path.join(WORK, "cloud8.vxt")
    data = bytearray(open(good, "rb").read())
    data[len(data) - 100] ^= 0x40  # inside the last chunk
    open(path, "wb").write(bytes(data))
    with pytest.raises(vxt.VxtError) as e:
        vxt.open(path)
    assert e.value.args[1] == 8 and "damaged.vxt" in e.value.args[0]  # VXT_ERR_CRC
    assert vxt.verify(good) == []
    bad = vxt.verify(path)
    assert len(bad) == 1 and "CRC" in bad[0].upper()


def test_closed_texture(cloud):
    _, path = cloud
    with vxt.open(path) as t:
        assert not t.closed
        assert t.info()["param"] == "pairs"
    assert t.closed
    for call in (lambda: t.trace([[0, 0, -2]], [[0, 0, 1]]), t.info, lambda: t.export(0),
                 lambda: t.write(os.path.join(WORK, "x.vxt"))):
        with pytest.raises(ValueError, match="closed"):
            call()
    t.close()  # twice is harmless
    with pytest.raises(ValueError, match="closed"):
        with t:
            pass


def test_export(cloud):
    t, _ = cloud
    tables, lay = t.export(0)
    assert tables.dtype == np.float32 and tables.shape == (15, lay["height"], lay["width"])
    assert lay["layer_faces"][0] == (0, 1) and lay["layers"] == 15
    assert np.all(np.isfinite(tables)) and tables.max() > 1
    half, _ = t.export(0, half=True)
    assert half.dtype == np.float16
    assert np.allclose(half.astype(np.float32), tables, rtol=2e-3, atol=1e-4)
    with pytest.raises(vxt.VxtError, match="level 99 out of range"):
        t.export(99)


def test_export_radiance(cloud):
    t, _ = cloud
    with pytest.raises(vxt.VxtError, match="no radiance tables"):
        t.export_radiance()
    path = os.path.join(WORK, "lit.vxt")
    tool("bake", SCENE, "--cells", "6", "--light", "0", "1", "0", "--radiance", "--albedo", "0.8", "-o", path)
    with vxt.open(path) as lit:
        info = lit.info()
        assert info["radiance"] and info["light_dir"] == (0.0, 1.0, 0.0) and info["albedo"] == (0.8, 0.8, 0.8)
        assert info["emission"] == 0 and info["emission_name"] == ""
        rad, lay = lit.export_radiance()
        tables, _ = lit.export(0)
        assert rad.dtype == np.float32 and rad.shape == tables.shape + (2,)
        # S <= 1 - T of the line, both ends; lit lines, and the two ends differ
        cap = -np.expm1(-tables.astype(np.float64))
        assert np.all(rad >= 0) and np.all(rad <= cap[..., None] + 1e-3)
        assert rad.max() > 0.05 and np.abs(rad[..., 0] - rad[..., 1]).max() > 0.01
        half, _ = lit.export_radiance(half=True)
        assert half.dtype == np.float16 and np.allclose(half.astype(np.float32), rad, rtol=2e-3, atol=1e-6)
    # vxt export writes them as the EXR's part "radiance", channels radiance.f and radiance.g, the same halves
    import OpenImageIO as oiio

    exr = os.path.join(WORK, "lit.exr")
    tool("export", path, "-o", exr)
    img = oiio.ImageInput.open(exr)
    assert img.seek_subimage(1, 0) and img.spec().getattribute("name") == "radiance"
    names = img.spec().channelnames
    assert sorted(names) == ["radiance.f", "radiance.g"]  # OpenImageIO may order them either way
    assert img.spec().getattribute("vxtPhaseG") == 0.0
    px = img.read_image(format="float")  # (rows = layers x height, width, 2)
    img.close()
    px = px[..., [names.index("radiance.f"), names.index("radiance.g")]]
    assert np.array_equal(px.reshape(half.shape), half.astype(np.float32))


def test_export_emission(cloud):
    """A glowing file's emission tables in the radiance's layout: non-negative, both ends
    differ, a lit trace adds them (the same light with the emission grid's own scale)."""
    t, _ = cloud
    with pytest.raises(vxt.VxtError, match="no emission"):
        t.export_emission()
    path = os.path.join(WORK, "glow.vxt")
    fire = os.path.join(SRC, "examples", "fire.scene")
    tool("bake", SCENE, "--cells", "6", "--light", "0", "1", "0", "--radiance", "--emission", fire,
         "--emission-scale", "0.5", "-o", path)
    with vxt.open(path) as glow:
        info = glow.info()
        assert info["emission"] == 1 and info["emission_scale"] == 0.5 and info["emission_name"] == "fire.scene"
        assert info["emission_color"] == (1.0, 1.0, 1.0)
        em, lay = glow.export_emission()
        rad, _ = glow.export_radiance()
        assert em.dtype == np.float32 and em.shape == rad.shape
        assert np.all(em >= 0) and em.max() > 0.05 and np.abs(em[..., 0] - em[..., 1]).max() > 0.01
        assert not np.array_equal(em, rad)  # its own tables
        half, _ = glow.export_emission(half=True)
        assert half.dtype == np.float16 and np.allclose(half.astype(np.float32), em, rtol=2e-3, atol=1e-6)


def test_threads_trace_one_texture(cloud):
    t, _ = cloud
    o, d = iur_lines(20000, (0, 0, 0), (1, 1, 1), seed=5)
    want = t.trace(o, d)
    got = [None] * 4

    def work(i):
        got[i] = t.trace(o, d)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert all(np.array_equal(g, want) for g in got)


def rss_kb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def test_no_leak_over_many_calls(cloud):
    """10^5 calls of each entry point: no Python object and no memory left behind
    (a leak of 3 bytes a call would show; the file's metadata once leaked 4.7)."""
    t, _ = cloud
    o, d = iur_lines(8, (0, 0, 0), (1, 1, 1), seed=6)

    def bad_shape():
        with pytest.raises(ValueError):
            t.trace(o, d[:3])

    calls = {"trace": lambda: t.trace(o, d), "trace T": lambda: t.trace(o, d, transmittance=True),
             "segment": lambda: t.trace_segment(o, d), "hits": lambda: t.hits(o, d), "info": t.info,
             "bad shape": bad_shape}
    refs = sys.getrefcount(o), sys.getrefcount(d), sys.getrefcount(t)
    for name, call in calls.items():
        for _ in range(2000):  # warm up free lists and the allocator
            call()
        gc.collect()
        blocks, rss = sys.getallocatedblocks(), rss_kb()
        for _ in range(100000):
            call()
        gc.collect()
        assert sys.getallocatedblocks() - blocks < 100, name
        assert rss_kb() - rss < 300, name
    assert (sys.getrefcount(o), sys.getrefcount(d), sys.getrefcount(t)) == refs


def test_version():
    s, lib, fmt = vxt.version()
    assert s == vxt.__version__ and lib[0] == 1 and fmt == (1, 9)
    assert tool("--version").split()[1] == s


def test_readme_example():
    """The README's Python example is examples/python_cloud.py, and it runs: the
    picture it saves is the transmittance the module answers."""
    ex = os.path.join(SRC, "examples", "python_cloud.py")
    readme = open(os.path.join(SRC, "README.md"), encoding="utf-8").read()
    block = readme.split("```python\n", 1)[1].split("```", 1)[0]
    assert block == open(ex, encoding="utf-8").read(), "README's Python block differs from examples/python_cloud.py"
    png = os.path.join(WORK, "example.png")
    env = dict(os.environ, MPLCONFIGDIR=os.path.join(WORK, "mpl"))
    r = subprocess.run([sys.executable, ex, png], cwd=WORK, capture_output=True, text=True, env=env, check=False)
    assert r.returncode == 0, r.stderr
    words = r.stdout.split()
    assert float(words[2].rstrip(",")) > 3 and 0.5 < float(words[-1]) < 1
    import matplotlib.image

    img = matplotlib.image.imread(png)[:, :, 0]  # grey: R = G = B = T, 8 bits
    with vxt.open(os.path.join(WORK, "numpy-cloud.vxt")) as t:
        centre = t.trace([[0.5, 0.5, -1.5]], [[0.5 / 255, -0.5 / 255, 1.0]], transmittance=True)[1][0]
        corner = t.trace([[0.5, 0.5, -1.5]], [[-0.5, 0.5, 1.0]], transmittance=True)[1][0]
    assert abs(img[128, 128] - centre) < 2 / 255 and centre < 0.2
    assert abs(img[0, 0] - corner) < 2 / 255 and corner > 0.99
