// libvxt's WebGL2 viewer (docs/gpu.md "In the browser").  Loads TABLES.json (the
// export's layout and the file's facts) and TABLES.f32 (the level's tables as
// float32, layers x height x width), uploads them as an R32F 2D texture array and
// draws the volume's transmittance over a ground plane with shaders/vxt_pairs_es.glsl,
// one fragment a pixel, each pixel at the level of detail its footprint resolves.
// Drag to orbit, wheel to zoom.
//
// ?test=1 (what tests/webgl_viewer.py drives in headless Chromium): one fixed view
// (eye, at, fov, size from the query, vxt render's pinhole camera; &footprint=1 the
// level each pixel's cone resolves, as vxt render --footprint) rendered into a
// float target, its transmittance written into #out as base64 float32, then
// ?lines=FILE.f32: tau of each ray of FILE (n origins then n directions, float32)
// appended the same way; document.title says "done" or "error: ...".  A file with
// radiance tables (TABLES.radiance.f32, RG) is drawn lit, background x T + L, at
// level 0, and the test adds "radiance" and "lineradiance" lines (L, RGB
// interleaved); &unlit draws its transmittance alone; &half uploads binary16.  With
// emission tables too (TABLES.emission.f32, RG, the layout's "emission") the
// emitted light is added (VXT_ES_EMISSION).
"use strict";

const q = new URLSearchParams(location.search);
const base = q.get("tables") || "tables";

function fail(msg) {
  document.title = "error: " + msg;
  document.getElementById("facts").textContent = msg;
  throw new Error(msg);
}

async function fetchOk(url, kind) {
  const r = await fetch(url);
  if (!r.ok) fail(url + ": HTTP " + r.status);
  return kind === "json" ? r.json() : kind === "text" ? r.text() : r.arrayBuffer();
}

const VERT = `#version 300 es
in vec2 pos;
out vec2 ndc;
void main() { ndc = pos; gl_Position = vec4(pos, 0.0, 1.0); }`;

// mode 0: the view (camera rays); 1: rays from a texture of lines, one a fragment
function fragment(sampler, mode, lit, glow) {
  return `#version 300 es
precision highp float;
precision highp int;
precision highp sampler2DArray;
precision highp sampler2D;
#define VXT_ES_ATLAS
${lit ? "#define VXT_ES_RADIANCE" : ""}
${lit && glow ? "#define VXT_ES_EMISSION" : ""}
${sampler}
uniform vec3 eye, fwd, right, up;
uniform float tanh_half, aspect;
uniform vec2 size;
uniform int show;           // 1: composite over the ground plane (the viewer), 0: transmittance
uniform int footprint;      // 1: each pixel's cone picks its level (vxt render --footprint), 0: level 0
uniform highp sampler2D lines; // mode 1: texel (2i, y) origin, (2i + 1, y) direction
uniform int lit;             // 1: transmittance and radiance (vxt_es_lit, level 0), the file has radiance
uniform int path;            // mode 1: 0 texelFetch, 1 hardware-filtered quadrilinear (4 fetches),
                             // 2 hardware-filtered with Catmull-Rom entry (16 fetches),
                             // 3 Catmull-Rom entry, B-spline exit from the prefiltered atlas (64 fetches)
out vec4 color;
// the background: a sky above, a dark checkered floor just under the box
vec3 ground(vec3 o, vec3 d) {
  vec3 ext = vxt_box_hi - vxt_box_lo;
  float s = max(ext.x, max(ext.y, ext.z));
  vec3 sky = mix(vec3(0.35, 0.5, 0.75), vec3(0.1, 0.2, 0.45), clamp(d.y * 2.0, 0.0, 1.0));
  if (d.y >= 0.0) return sky;
  float t = (vxt_box_lo.y - 0.02 * s - o.y) / d.y;
  vec3 p = (o + t * d) / (0.25 * s);
  float c = mod(floor(p.x) + floor(p.z), 2.0);
  return mix(mix(vec3(0.12), vec3(0.22), c), sky, 1.0 - exp(-0.15 * t / s));
}
void main() {
  vec3 o, d;
  if (${mode} == 1) {
    ivec2 px = ivec2(gl_FragCoord.xy);
    o = texelFetch(lines, ivec2(2 * px.x, px.y), 0).xyz;
    d = texelFetch(lines, ivec2(2 * px.x + 1, px.y), 0).xyz;
#ifdef VXT_ES_RADIANCE
    if (lit == 1) {
      vec4 r = vxt_es_lit(o, d);
      color = vec4(r.w, r.rgb);
      return;
    }
#endif
    float tau = path == 0 ? vxt_es_tau(o, d) : path == 3 ? vxt_es_tau_bspline(o, d)
                                                          : vxt_es_tau_filtered(o, d, path == 2);
    color = vec4(tau, 0.0, 0.0, 1.0);
    return;
  }
  // vxt render's pinhole: pixel centres, row 0 at the top
  vec2 pc = vec2(gl_FragCoord.x, size.y - gl_FragCoord.y);
  float sx = (2.0 * pc.x / size.x - 1.0) * tanh_half * aspect, sy = (1.0 - 2.0 * pc.y / size.y) * tanh_half;
  o = eye;
  d = normalize(fwd + sx * right + sy * up);
#ifdef VXT_ES_RADIANCE
  if (lit == 1) { // the light it scatters over the background it lets through (level 0: radiance has no levels)
    vec4 r = vxt_es_lit(o, d);
    float Tl = exp(-r.w);
    color = show == 1 ? vec4(ground(o, d) * Tl + r.rgb, 1.0) : vec4(Tl, r.rgb);
    return;
  }
#endif
  float T = exp(-(footprint == 1 ? vxt_es_tau_footprint(o, d, 2.0 * tanh_half / size.y) : vxt_es_tau(o, d)));
  if (show == 1) {
    color = vec4(ground(o, d) * T + vec3(1.0 - T), 1.0); // a white cloud: background x T + (1 - T)
  } else {
    color = vec4(T, 0.0, 0.0, 1.0);
  }
}`;
}

function compile(gl, type, src) {
  const s = gl.createShader(type);
  gl.shaderSource(s, src);
  gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) fail("shader: " + gl.getShaderInfoLog(s));
  return s;
}

function program(gl, fsrc) {
  const p = gl.createProgram();
  gl.attachShader(p, compile(gl, gl.VERTEX_SHADER, VERT));
  gl.attachShader(p, compile(gl, gl.FRAGMENT_SHADER, fsrc));
  gl.bindAttribLocation(p, 0, "pos");
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) fail("link: " + gl.getProgramInfoLog(p));
  return p;
}

function setTables(gl, p, lay) {
  gl.useProgram(p);
  const u = (n) => gl.getUniformLocation(p, n);
  gl.uniform3fv(u("vxt_box_lo"), lay.box_min);
  gl.uniform3fv(u("vxt_box_hi"), lay.box_max);
  const m = lay.world_to_object;
  for (let r = 0; r < 3; r++) gl.uniform4f(u(`vxt_w2o[${r}]`), m[4 * r], m[4 * r + 1], m[4 * r + 2], m[4 * r + 3]);
  gl.uniform1i(u("vxt_has_transform"), lay.has_transform);
  gl.uniform1f(u("vxt_w2o_scale"), lay.w2o_scale);
  gl.uniform1i(u("vxt_level_count"), lay.levels.length);
  lay.levels.forEach((L, l) => {
    gl.uniform1i(u(`vxt_yoff[${l}]`), L.yoff);
    for (let f = 0; f < 6; f++) {
      gl.uniform2i(u(`vxt_grid[${6 * l + f}]`), L.grid[f][0], L.grid[f][1]);
      gl.uniform2f(u(`vxt_pos_scale[${6 * l + f}]`), L.pos_scale[f][0], L.pos_scale[f][1]);
    }
  });
  gl.uniform1i(u("vxt_cubic"), lay.interp === "cubic" && q.get("interp") !== "linear" ? 1 : 0);
  gl.uniform1i(u("vxt_tables"), 0);
  gl.uniform1i(u("lines"), 1);
  gl.uniform1i(u("vxt_atlas"), 3);
  gl.uniform2f(u("vxt_atlas_size"), lay.atlas[0], lay.atlas[1]);
  gl.uniform1i(u("vxt_atlas_bs"), 4);
  gl.uniform1i(u("lit"), lay.radiance && q.get("unlit") === null ? 1 : 0);
  if (lay.radiance) {
    gl.uniform1i(u("vxt_radiance"), 5);
    gl.uniform3fv(u("vxt_light_dir"), lay.light_dir);
    gl.uniform3fv(u("vxt_light_rgb"), lay.light_rgb);
    gl.uniform1f(u("vxt_phase_g"), lay.phase_g);
    if (lay.emission) {
      gl.uniform1i(u("vxt_emission"), 6);
      gl.uniform3fv(u("vxt_emission_rgb"), lay.emission_rgb || [1, 1, 1]);
    }
  }
  gl.uniform2f(u("vxt_atlas_bs_size"), lay.atlas_bs[0], lay.atlas_bs[1]);
  gl.uniform1i(u("path"), { fetch: 0, filtered: 1, "filtered-cubic": 2, "filtered-bspline": 3 }[q.get("path") ||
    "fetch"]);
}

function camera(eye, at, fov, w, h) {
  const sub = (a, b) => a.map((x, i) => x - b[i]);
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => { const l = Math.hypot(...a); return a.map((x) => x / l); };
  const fwd = norm(sub(at, eye)), right = norm(cross(fwd, [0, 1, 0])), up = cross(right, fwd);
  return { eye, fwd, right, up, tanh: Math.tan(0.5 * fov * Math.PI / 180), w, h };
}

function draw(gl, p, cam, show, footprint) {
  gl.useProgram(p);
  const u = (n) => gl.getUniformLocation(p, n);
  gl.uniform3fv(u("eye"), cam.eye);
  gl.uniform3fv(u("fwd"), cam.fwd);
  gl.uniform3fv(u("right"), cam.right);
  gl.uniform3fv(u("up"), cam.up);
  gl.uniform1f(u("tanh_half"), cam.tanh);
  gl.uniform1f(u("aspect"), cam.w / cam.h);
  gl.uniform2f(u("size"), cam.w, cam.h);
  gl.uniform1i(u("show"), show);
  gl.uniform1i(u("footprint"), footprint);
  gl.viewport(0, 0, cam.w, cam.h);
  gl.drawArrays(gl.TRIANGLES, 0, 6);
}

// A w x h float target; returns its framebuffer (needs EXT_color_buffer_float).
function floatTarget(gl, w, h) {
  if (!gl.getExtension("EXT_color_buffer_float")) fail("no EXT_color_buffer_float: float targets unavailable");
  const tex = gl.createTexture();
  gl.activeTexture(gl.TEXTURE2);
  gl.bindTexture(gl.TEXTURE_2D, tex);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, w, h, 0, gl.RGBA, gl.FLOAT, null);
  const fb = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, tex, 0);
  if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) fail("float target incomplete");
  return fb;
}

function readRed(gl, w, h) {
  return readChannels(gl, w, h)[0];
}

// [channel 0, channels 1-3 interleaved] of a w x h float target
function readChannels(gl, w, h) {
  const px = new Float32Array(4 * w * h), red = new Float32Array(w * h), rgb = new Float32Array(3 * w * h);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.FLOAT, px);
  for (let i = 0; i < w * h; i++) {
    red[i] = px[4 * i];
    for (let c = 0; c < 3; c++) rgb[3 * i + c] = px[4 * i + 1 + c];
  }
  return [red, rgb];
}

function b64(f32) {
  const b = new Uint8Array(f32.buffer);
  let s = "";
  for (let i = 0; i < b.length; i += 0x8000) s += String.fromCharCode.apply(null, b.subarray(i, i + 0x8000));
  return btoa(s);
}

async function test(gl, view, lines, lay) {
  const w = +(q.get("w") || 64), h = +(q.get("h") || 64);
  const num = (k, d) => (q.get(k) || d).split(",").map(Number);
  const cam = camera(num("eye", "1.3596,1.1686,2.4103"), num("at", "0.5,0.5,0.5"), +(q.get("fov") || 40), w, h);
  floatTarget(gl, w, h);
  draw(gl, view, cam, 0, q.get("footprint") ? 1 : 0);
  // image rows bottom up in GL; flip to the image's top-down order
  const [raw, rawL] = readChannels(gl, w, h), img = new Float32Array(w * h), L = new Float32Array(3 * w * h);
  for (let y = 0; y < h; y++) {
    img.set(raw.subarray((h - 1 - y) * w, (h - y) * w), y * w);
    L.set(rawL.subarray(3 * (h - 1 - y) * w, 3 * (h - y) * w), 3 * y * w);
  }
  let text = "image " + w + " " + h + " " + b64(img) + "\n";
  if (lay.radiance) text += "radiance " + w + " " + h + " " + b64(L) + "\n";
  if (q.get("lines")) {
    const buf = new Float32Array(await fetchOk(q.get("lines"), "bin"));
    const n = buf.length / 6, W = 256, H = Math.ceil(n / W);
    const texel = new Float32Array(4 * 2 * W * H);
    for (let i = 0; i < n; i++)
      for (let k = 0; k < 3; k++) {
        texel[4 * (2 * i) + k] = buf[3 * i + k];
        texel[4 * (2 * i + 1) + k] = buf[3 * n + 3 * i + k];
      }
    gl.activeTexture(gl.TEXTURE1);
    gl.bindTexture(gl.TEXTURE_2D, gl.createTexture());
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, 2 * W, H, 0, gl.RGBA, gl.FLOAT, texel);
    floatTarget(gl, W, H);
    gl.useProgram(lines);
    gl.viewport(0, 0, W, H);
    gl.drawArrays(gl.TRIANGLES, 0, 6);
    const [tau, Ll] = readChannels(gl, W, H);
    text += "lines " + n + " " + b64(tau.subarray(0, n)) + "\n";
    if (lay.radiance) text += "lineradiance " + n + " " + b64(Ll.subarray(0, 3 * n)) + "\n";
  }
  document.getElementById("out").textContent = text;
  document.title = "done";
}

function orbit(gl, view, lay) {
  const canvas = gl.canvas, c = lay.box_min.map((x, i) => 0.5 * (x + lay.box_max[i]));
  const ext = Math.max(...lay.box_max.map((x, i) => x - lay.box_min[i]));
  let yaw = 0.5, pitch = 0.35, dist = 2.6 * ext, drag = null;
  const redraw = () => {
    const eye = [c[0] + dist * Math.cos(pitch) * Math.sin(yaw), c[1] + dist * Math.sin(pitch),
      c[2] + dist * Math.cos(pitch) * Math.cos(yaw)];
    draw(gl, view, camera(eye, c, 40, canvas.width, canvas.height), 1, 1);
  };
  canvas.onmousedown = (e) => { drag = [e.clientX, e.clientY]; };
  window.onmouseup = () => { drag = null; };
  window.onmousemove = (e) => {
    if (!drag) return;
    yaw -= 0.01 * (e.clientX - drag[0]);
    pitch = Math.max(-1.4, Math.min(1.4, pitch + 0.01 * (e.clientY - drag[1])));
    drag = [e.clientX, e.clientY];
    redraw();
  };
  canvas.onwheel = (e) => { e.preventDefault(); dist *= Math.exp(0.001 * e.deltaY); redraw(); };
  redraw();
}

// The hardware-filtered layouts (shaders/vxt_pairs_es.glsl, VXT_ES_ATLAS) of level 0,
// re-tiled from the texelFetch layout: texel (j J_g + j', k K_g + k') of pair
// layer (f, g) is the line from entry (j, k) to exit (j', k'); and the B-spline
// atlas, tiles of (J_g + 2) x (K_g + 2) coefficients.  R16F, LINEAR.
function atlases(gl, lay, f) {
  const G = lay.levels[0].grid, W = lay.width, H = lay.height;
  let aw = 1, ah = 1, bw = 1, bh = 1;
  const pairs = [];
  for (let a = 0; a < 6; a++)
    for (let b = a + 1; b < 6; b++) {
      pairs.push([a, b]);
      aw = Math.max(aw, G[a][0] * G[b][0]);
      ah = Math.max(ah, G[a][1] * G[b][1]);
      bw = Math.max(bw, G[a][0] * (G[b][0] + 2));
      bh = Math.max(bh, G[a][1] * (G[b][1] + 2));
    }
  const out = new Float32Array(aw * ah * 15), bs = new Float32Array(bw * bh * 15);
  pairs.forEach(([a, b], p) => {
    const [Ja, Ka] = G[a], [Jb, Kb] = G[b];
    for (let k = 0; k < Ka; k++)
      for (let j = 0; j < Ja; j++) {
        const row = (p * H + k * Ja + j) * W;
        for (let kk = 0; kk < Kb; kk++)
          for (let jj = 0; jj < Jb; jj++)
            out[(p * ah + k * Kb + kk) * aw + j * Jb + jj] = f[row + kk * Jb + jj];
        const c = splineTile(f.subarray(row, row + Jb * Kb), Jb, Kb);
        for (let kk = 0; kk < Kb + 2; kk++)
          for (let jj = 0; jj < Jb + 2; jj++)
            bs[(p * bh + k * (Kb + 2) + kk) * bw + j * (Jb + 2) + jj] = c[kk * (Jb + 2) + jj];
      }
  });
  lay.atlas = [aw, ah];
  lay.atlas_bs = [bw, bh];
  upload(gl, gl.TEXTURE3, aw, ah, out);
  upload(gl, gl.TEXTURE4, bw, bh, bs);
}

function upload(gl, unit, w, h, data) {
  gl.activeTexture(unit);
  gl.bindTexture(gl.TEXTURE_2D_ARRAY, gl.createTexture());
  gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
  gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
  gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
  gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  gl.texImage3D(gl.TEXTURE_2D_ARRAY, 0, gl.R16F, w, h, 15, 0, gl.RED, gl.FLOAT, data);
  gl.activeTexture(gl.TEXTURE0);
}

// In place: the samples v[o], v[o + s], ... (n of them) become the coefficients of
// the natural cubic spline through them in the B-spline basis: c(0) = v(0),
// c(n - 1) = v(n - 1), c(k - 1) + 4 c(k) + c(k + 1) = 6 v(k) between (Thomas).
function naturalSpline(v, o, s, n) {
  const m = n - 2;
  if (m < 1) return;
  const cp = new Float64Array(m), d = new Float64Array(m);
  for (let k = 0; k < m; k++) d[k] = 6 * v[o + (k + 1) * s];
  d[0] -= v[o];
  d[m - 1] -= v[o + (n - 1) * s];
  cp[0] = 0.25;
  d[0] *= 0.25;
  for (let k = 1; k < m; k++) {
    const den = 4 - cp[k - 1];
    cp[k] = 1 / den;
    d[k] = (d[k] - d[k - 1]) / den;
  }
  for (let k = m - 2; k >= 0; k--) d[k] -= cp[k] * d[k + 1];
  for (let k = 0; k < m; k++) v[o + (k + 1) * s] = d[k];
}

// one exit grid (J x K samples, j fastest) -> its (J + 2) x (K + 2) coefficients,
// the border the natural spline's linear extension c(-1) = 2 c(0) - c(1)
function splineTile(t, J, K) {
  const w = J + 2, c = new Float64Array(w * (K + 2));
  for (let k = 0; k < K; k++)
    for (let j = 0; j < J; j++) c[(k + 1) * w + j + 1] = t[k * J + j];
  for (let k = 1; k <= K; k++) naturalSpline(c, k * w + 1, 1, J);
  for (let j = 1; j <= J; j++) naturalSpline(c, w + j, w, K);
  for (let k = 1; k <= K; k++) {
    c[k * w] = 2 * c[k * w + 1] - c[k * w + 2];
    c[k * w + J + 1] = 2 * c[k * w + J] - c[k * w + J - 1];
  }
  for (let j = 0; j < w; j++) {
    c[j] = 2 * c[w + j] - c[2 * w + j];
    c[(K + 1) * w + j] = 2 * c[K * w + j] - c[(K - 1) * w + j];
  }
  return c;
}

// Level 0's radiance (or emission) tables, two values a texel (toward f, toward
// g), as an RG texture array on `unit`.
async function uploadRG(gl, url, unit, lay, half) {
  const r = new Float32Array(await fetchOk(url, "bin"));
  if (r.length !== 2 * lay.rad_width * lay.rad_height * lay.layers) fail(url + ": " + r.length +
    " values, the layout says " + 2 * lay.rad_width * lay.rad_height * lay.layers);
  gl.activeTexture(unit);
  gl.bindTexture(gl.TEXTURE_2D_ARRAY, gl.createTexture());
  gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  gl.texImage3D(gl.TEXTURE_2D_ARRAY, 0, half ? gl.RG16F : gl.RG32F, lay.rad_width, lay.rad_height, lay.layers, 0,
    gl.RG, gl.FLOAT, r);
  gl.activeTexture(gl.TEXTURE0);
}

async function main() {
  const canvas = document.getElementById("view");
  const gl = canvas.getContext("webgl2", { antialias: false, preserveDrawingBuffer: true });
  if (!gl) fail("no WebGL2 in this browser");
  const [lay, tables, sampler] = await Promise.all([fetchOk(base + ".json", "json"), fetchOk(base + ".f32", "bin"),
    fetchOk("vxt_pairs_es.glsl", "text")]);
  const half = q.get("half") !== null; // binary16 textures (R16F, RG16F), as an engine would ship them
  if (lay.param !== "pairs") fail("the viewer samples face-pair textures; this one is " + lay.param);
  const f = new Float32Array(tables);
  if (f.length !== lay.width * lay.height * lay.layers) fail(base + ".f32: " + f.length + " values, the layout says " +
    lay.width * lay.height * lay.layers);
  gl.activeTexture(gl.TEXTURE0);
  gl.bindTexture(gl.TEXTURE_2D_ARRAY, gl.createTexture());
  gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  gl.texImage3D(gl.TEXTURE_2D_ARRAY, 0, half ? gl.R16F : gl.R32F, lay.width, lay.height, lay.layers, 0, gl.RED,
    gl.FLOAT, f);
  if (lay.radiance) await uploadRG(gl, base + ".radiance.f32", gl.TEXTURE5, lay, half);
  if (lay.radiance && lay.emission) await uploadRG(gl, base + ".emission.f32", gl.TEXTURE6, lay, half);
  const quad = gl.createBuffer();
  gl.bindBuffer(gl.ARRAY_BUFFER, quad);
  gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 1, -1, -1, 1, -1, 1, 1, -1, 1, 1]), gl.STATIC_DRAW);
  gl.enableVertexAttribArray(0);
  gl.vertexAttribPointer(0, 2, gl.FLOAT, false, 0, 0);
  atlases(gl, lay, f);
  const view = program(gl, fragment(sampler, 0, lay.radiance, lay.emission));
  const lines = program(gl, fragment(sampler, 1, lay.radiance, lay.emission));
  setTables(gl, view, lay);
  setTables(gl, lines, lay);
  document.getElementById("facts").textContent = lay.facts;
  if (q.get("test")) await test(gl, view, lines, lay);
  else orbit(gl, view, lay);
}

main().catch((e) => { if (!document.title.startsWith("error")) document.title = "error: " + e.message; });
