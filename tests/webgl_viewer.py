#!/usr/bin/env python3
"""The WebGL2 viewer in a real browser (ctest webgl_viewer): Debian's Chromium,
headless, on SwiftShader's WebGL2, loads viewer/ on the demo cloud's face-pair
export and (1) renders a fixed view, compared pixel for pixel with `vxt render`
of the same view, and (2) traces 100 000 IUR lines and a grazing set of rays in
the fragment shader (shaders/vxt_pairs_es.glsl, binary32 geometry), compared
with vxt_trace on the same (binary32-rounded) rays, (3) the hardware-filtered
paths against the exact integral, (4) a lit bake drawn lit (transmittance and
radiance) against `vxt render --lit` and vxt_trace.  A page whose shader does
not compile fails it (the page's title carries the compiler's message).
Exit 77 (skipped) when Chromium is missing, unless CI is set.
usage: tests/webgl_viewer.py VXT_TOOL SOURCE_DIR WORK_DIR"""
import base64
import functools
import http.server
import os
import re
import shutil
import subprocess
import sys
import threading

import numpy as np

tool, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
sys.path.insert(0, os.path.join(src, "scripts"))
import view  # noqa: E402  (scripts/view.py: the export the viewer reads)
import vxt  # noqa: E402

BOUND = 2e-3  # |dT|, the export's precision for half tables (docs/gpu.md); float tables here
W = H = 64
EYE, AT, FOV = (1.3596, 1.1686, 2.4103), (0.5, 0.5, 0.5), 40

chromium = shutil.which("chromium") or shutil.which("chromium-browser")
if not chromium:
    print("webgl_viewer: chromium not found (Debian package chromium)")
    sys.exit(1 if os.environ.get("CI") else 77)
os.makedirs(work, exist_ok=True)
page = os.path.join(work, "page")
path = os.path.join(work, "cloud12.vxt")
# VXT_WEBGL_SOURCE / VXT_WEBGL_BAKE (space-separated flags) measure another bake (docs/gpu.md)
source = os.environ.get("VXT_WEBGL_SOURCE", os.path.join(src, "examples", "cloud.scene"))
flags = os.environ.get("VXT_WEBGL_BAKE", "--cells 12").split()
subprocess.run([tool, "bake", source, *flags, "-o", path], check=True, capture_output=True)
view.export(path, 0, page)
with vxt.open(path) as t:
    LO, HI = np.array(t.info()["box_min"]), np.array(t.info()["box_max"])
if "VXT_WEBGL_SOURCE" in os.environ:  # a three-quarter view of that box
    c, ext = (LO + HI) / 2, (HI - LO).max()
    AT, EYE = tuple(c), tuple(c + 2.2 * ext * np.array([0.3596, 0.2686, 0.8937]))


def iur(n, rng):
    """Isotropic lines through the box's bounding sphere (misses included)."""
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    a = np.cross(d, [0.36, 0.48, 0.8])
    a /= np.linalg.norm(a, axis=1)[:, None]
    b = np.cross(d, a)
    rad = np.linalg.norm(HI - LO) / 2
    r = rad * np.sqrt(rng.random(n))
    phi = 2 * np.pi * rng.random(n)
    p = (LO + HI) / 2 + a * (r * np.cos(phi))[:, None] + b * (r * np.sin(phi))[:, None]
    return p - 3 * rad * d, d


def grazing(rng):
    """Rays in and next to the face planes, and through edges and corners."""
    o, d = [], []
    for axis in range(3):
        for side in (0.0, 1.0):
            for off in (0.0, 1e-7, -1e-7, 1e-4, -1e-4, 1e-2):
                for _ in range(60):
                    p = rng.random(3)
                    p[axis] = side + (off if side == 0 else -off)
                    t = rng.normal(size=3)
                    t[axis] = 0
                    t /= np.linalg.norm(t)
                    o.append(p - 3 * t)
                    d.append(t)
    for _ in range(1200):  # through a random point of a random edge, any direction
        p = rng.random(3)
        a, b = rng.choice(3, 2, replace=False)
        p[a], p[b] = rng.integers(0, 2), rng.integers(0, 2)
        t = rng.normal(size=3)
        t /= np.linalg.norm(t)
        o.append(p - 3 * t)
        d.append(t)
    ext = HI - LO  # from the unit cube to the box
    return LO + np.array(o) * ext, np.array(d) * ext / np.linalg.norm(np.array(d) * ext, axis=1)[:, None]


rng = np.random.default_rng(3)
o1, d1 = iur(100000, rng)
o2, d2 = grazing(rng)
o = np.concatenate([o1, o2]).astype(np.float32)
d = np.concatenate([d1, d2]).astype(np.float32)
np.concatenate([o.ravel(), d.ravel()]).tofile(os.path.join(page, "lines.f32"))

class Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


handler = functools.partial(Quiet, directory=page)
srv = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
threading.Thread(target=srv.serve_forever, daemon=True).start()


def page_run(query):
    """The page's #out lines for one ?test=1 query (exit 1 if it did not finish)."""
    url = "http://127.0.0.1:%d/index.html?test=1&w=%d&h=%d&%s" % (srv.server_address[1], W, H, query)
    r = subprocess.run([chromium, "--headless=new", "--no-sandbox", "--use-angle=swiftshader",
                        "--enable-unsafe-swiftshader", "--virtual-time-budget=120000", "--dump-dom", url],
                       capture_output=True, text=True, timeout=600)
    title = re.search(r"<title>(.*?)</title>", r.stdout, re.S)
    if not title or title.group(1).strip() != "done":
        print("webgl_viewer: the page did not finish: %s" % (title.group(1).strip() if title else r.stderr[-2000:]))
        sys.exit(1)
    return re.search(r'<pre id="out">(.*?)</pre>', r.stdout, re.S).group(1).split("\n")


def view_q(eye, at, fov):
    return "eye=%s&at=%s&fov=%g" % (",".join(map(str, eye)), ",".join(map(str, at)), fov)


out = page_run(view_q(EYE, AT, FOV) + "&lines=lines.f32")
# a distant view (the cloud a few pixels across) at the level each pixel's cone resolves
FAR_EYE, FAR_FOV = tuple(np.array(AT) + 30 * (np.array(EYE) - np.array(AT)) / np.linalg.norm(np.array(EYE) - AT)), 30
far = page_run(view_q(FAR_EYE, AT, FAR_FOV) + "&footprint=1")
img = np.frombuffer(base64.b64decode(out[0].split()[3]), dtype=np.float32).reshape(H, W)
far_img = np.frombuffer(base64.b64decode(far[0].split()[3]), dtype=np.float32).reshape(H, W)
gpu_tau = np.frombuffer(base64.b64decode(out[1].split()[2]), dtype=np.float32)

fails = 0
import OpenImageIO as oiio  # noqa: E402


def render(name, eye, fov, *extra):
    """vxt render's image of that view (a float EXR, read by OpenImageIO)."""
    ref = os.path.join(work, name + ".exr")
    subprocess.run([tool, "render", path, "-o", ref, "--size", str(W), str(H), "--eye", *map(str, eye), "--at",
                    *map(str, AT), "--fov", str(fov), "--threads", "1", *extra], check=True, capture_output=True)
    return oiio.ImageInput.open(ref).read_image(format="float")[:, :, 0]


# (1) the views against vxt render's images of them
for name, got, cpu in (("view", img, render("ref", EYE, FOV)),
                       ("distant footprint view", far_img, render("far", FAR_EYE, FAR_FOV, "--footprint"))):
    dimg = np.abs(got - cpu)
    print("webgl_viewer: %s %dx%d against vxt render: max |dT| %.3g, mean %.3g (bound %g)"
          % (name, W, H, dimg.max(), dimg.mean(), BOUND))
    fails += not (dimg.max() <= BOUND) or not (cpu.min() < 0.8)  # the cloud is in the picture
# (2) lines: the shader's tau against vxt_trace on the same binary32 rays
with vxt.open(path) as t:
    cpu_tau = t.trace(o.astype(np.float64), d.astype(np.float64))
for name, sl in (("100000 IUR lines", slice(0, len(o1))), ("%d grazing and edge rays" % len(o2),
                                                           slice(len(o1), len(o)))):
    dT = np.abs(np.exp(-gpu_tau[sl].astype(np.float64)) - np.exp(-cpu_tau[sl]))
    print("webgl_viewer: %s: max |dT| %.3g, p99 %.3g, mean %.3g" % (name, dT.max(), np.percentile(dT, 99),
                                                                    dT.mean()))
    fails += not (dT.max() <= BOUND)
# (2b) the same rays with binary16 tables (R16F), as an engine would ship them: within BOUND
res = page_run(view_q(EYE, AT, FOV) + "&lines=lines.f32&half=1")
half_tau = np.frombuffer(base64.b64decode(res[1].split()[2]), dtype=np.float32)
for name, sl in (("100000 IUR lines", slice(0, len(o1))), ("%d grazing and edge rays" % len(o2),
                                                           slice(len(o1), len(o)))):
    dT = np.abs(np.exp(-half_tau[sl].astype(np.float64)) - np.exp(-cpu_tau[sl]))
    print("webgl_viewer: binary16 tables, %s: max |dT| %.3g, p99 %.3g, mean %.3g" % (name, dT.max(),
                                                                                   np.percentile(dT, 99), dT.mean()))
    fails += not (dT.max() <= BOUND) or not (dT.max() > 0)  # binary16 does round: the upload took effect
# (3) hardware filtering: the same lines through the filtered layout, against the scene's exact tau
if "VXT_WEBGL_SOURCE" not in os.environ:
    exact = vxt.scene_tau(source, o[: len(o1)].astype(np.float64), d[: len(o1)].astype(np.float64))
    paths = {"texelFetch Catmull-Rom (256 fetches)": gpu_tau,
             "texelFetch quadrilinear (16)": None, "filtered quadrilinear (4)": None,
             "filtered, Catmull-Rom entry (16)": None, "filtered, B-spline exit (64)": None}
    for name, query in (("texelFetch quadrilinear (16)", "&interp=linear"), ("filtered quadrilinear (4)",
                        "&path=filtered"), ("filtered, Catmull-Rom entry (16)", "&path=filtered-cubic"),
                        ("filtered, B-spline exit (64)", "&path=filtered-bspline")):
        res = page_run(view_q(EYE, AT, FOV) + "&lines=lines.f32" + query)
        paths[name] = np.frombuffer(base64.b64decode(res[1].split()[2]), dtype=np.float32)
    p99 = {}
    for name, tau in paths.items():
        dT = np.abs(np.exp(-tau[: len(o1)].astype(np.float64)) - np.exp(-exact))
        p99[name] = np.percentile(dT, 99)
        print("webgl_viewer: %-36s vs the exact integral on the IUR lines: p99 |dT| %.4g, mean %.3g, max %.3g"
              % (name, p99[name], dT.mean(), dT.max()))
    lin, filt = paths["texelFetch quadrilinear (16)"], paths["filtered quadrilinear (4)"]
    dT = np.abs(np.exp(-lin.astype(np.float64)) - np.exp(-filt.astype(np.float64)))
    print("webgl_viewer: filtered quadrilinear against texelFetch quadrilinear: max |dT| %.3g" % dT.max())
    fails += not (p99["filtered quadrilinear (4)"] <= 1.1 * p99["texelFetch quadrilinear (16)"])
    fails += not (dT.max() <= BOUND)
    fails += not (p99["filtered, B-spline exit (64)"] <= 1.1 * p99["texelFetch Catmull-Rom (256 fetches)"])
    # a different interpolant, so different answers: the page did take the B-spline path
    dT = np.abs(np.exp(-paths["filtered, B-spline exit (64)"][: len(o1)].astype(np.float64))
                - np.exp(-gpu_tau[: len(o1)].astype(np.float64)))
    print("webgl_viewer: B-spline exit against texelFetch Catmull-Rom: max |dT| %.3g" % dT.max())
    fails += not (dT.max() > 1e-3)
# (4) radiance: a lit bake of the cloud (light colour, albedo, phase g), drawn lit by the page
# (vxt_es_lit) against vxt render --lit of the same view, and the lines' radiance against
# vxt_trace's, with float and with binary16 textures; (5) the same for a glowing bake (the
# emission tables too, VXT_ES_EMISSION), whose emitted light the page must add to match.


def check_lit(name, bake_flags):
    """Bake `name` with the flags, export it to the page, compare; the number of failures."""
    bad = 0
    lit_path, lit_dir = os.path.join(work, name + ".vxt"), os.path.join(work, name + "page")
    subprocess.run([tool, "bake", source, "--cells", "12", "--light", "0.3", "0.9", "0.3", "--radiance", *bake_flags,
                    "-o", lit_path], check=True, capture_output=True)
    view.export(lit_path, 0, lit_dir)
    for ext in os.listdir(lit_dir):
        if ext.startswith("tables."):
            shutil.copy(os.path.join(lit_dir, ext), os.path.join(page, name + ext[len("tables"):]))
    ref = os.path.join(work, name + ".exr")
    subprocess.run([tool, "render", lit_path, "--lit", "-o", ref, "--size", str(W), str(H), "--eye", *map(str, EYE),
                    "--at", *map(str, AT), "--fov", str(FOV), "--threads", "1"], check=True, capture_output=True)
    cpu = oiio.ImageInput.open(ref).read_image(format="float")  # R, G, B radiance, A = 1 - T
    with vxt.open(lit_path) as t:
        h = t.hits(o[: len(o1)].astype(np.float64), d[: len(o1)].astype(np.float64))
        emitted = t.export_emission()[0].max() if t.info()["emission"] else 0
    for half in ("", "&half=1"):
        res = page_run(view_q(EYE, AT, FOV) + "&tables=" + name + "&lines=lines.f32" + half)
        got = {ln.split()[0]: np.frombuffer(base64.b64decode(ln.split()[-1]), dtype=np.float32)
               for ln in res if ln.strip()}
        T, L = got["image"].reshape(H, W), got["radiance"].reshape(H, W, 3)
        dT, dL = np.abs(T - (1 - cpu[:, :, 3])), np.abs(L - cpu[:, :, :3])
        lL = got["lineradiance"].reshape(-1, 3)[: len(o1)]
        dl = np.abs(lL - h["radiance"])
        print("webgl_viewer: %s view (%s textures) against vxt render --lit: max |dT| %.3g, max |dL| %.3g "
              "(L up to %.3f%s); 100000 IUR lines' radiance against vxt_trace: max |dL| %.3g, p99 %.3g"
              % (name, "binary16" if half else "float", dT.max(), dL.max(), cpu[:, :, :3].max(),
                 ", emission tables up to %.3f" % emitted if emitted else "", dl.max(), np.percentile(dl, 99)))
        bad += not (dT.max() <= BOUND and dL.max() <= BOUND and dl.max() <= BOUND)
        bad += not (cpu[:, :, :3].max() > 0.1 and (h["radiance"][:, 1] > 0.01).sum() > 10000)  # a lit picture
        if not half and not emitted:
            # the colour is applied: the channels keep the ratios of colour x albedo (1, 0.9, 0.8)
            lit_px = cpu[:, :, 0] > 0.05
            bad += not np.allclose(L[lit_px, 1] / L[lit_px, 0], 0.9, atol=1e-3)
    return bad


if "VXT_WEBGL_SOURCE" not in os.environ:
    fails += check_lit("lit", ["--light-color", "1", "0.9", "0.8", "--albedo", "0.9", "--phase-g", "0.4"])
    # emission well above the bound: a page that did not add it would miss by that much
    fails += check_lit("glow", ["--emission", os.path.join(src, "examples", "fire.scene"), "--emission-scale", "0.5",
                                "--emission-color", "1", "0.6", "0.3"])
srv.shutdown()
hits = (cpu_tau[: len(o1)] > 0).sum()
fails += hits < 50000  # most lines cross the cloud: the comparison is not of zeros
sys.exit(1 if fails else 0)
