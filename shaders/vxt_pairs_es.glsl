// libvxt's single-precision sampler of face-pair tables (GLSL ES 3.00, so
// WebGL2; the same text compiles as GLSL 4.50 after its #version line): the
// optical depth of a world ray through a texture exported by `vxt export` or
// the Python module's Texture.export (docs/gpu.md "The single-precision
// sampler").  Face pairs only: per-face direction tables need the double
// geometry of shaders/vxt.glsl (an edge decides which face's table answers).
//
// Why float is enough here: a face-pair line is named by its two end points,
// and the tables of two faces that meet at an edge hold the same lines on that
// edge, so which face a ray through an edge is read from changes τ by no more
// than the tables' own continuity.  The entry face is the slab the clip
// entered last and the exit face the slab it left first — no tolerance, no
// double.  Measured against vxt_trace: docs/gpu.md.
//
// Define before including (after #version and the precision lines):
//   uniforms as below, filled from the export's layout; a sampler2DArray of
//   the tables, one channel (R32F or R16F), read with texelFetch only.
//   VXT_ES_RADIANCE: vxt_es_lit, transmittance and radiance in one lookup.
//   VXT_ES_ATLAS: the hardware-filtered layouts.
// Levels of detail: level l's 15 layers are the layers of level 0, its rows
// starting at row vxt_yoff[l] (levels stacked down each layer; scripts/view.py
// writes them so); face f's grid and scale of level l at index 6 l + f.
#ifndef VXT_ES_MAX_LEVELS
#define VXT_ES_MAX_LEVELS 8
#endif

// (VXT_ES_NO_UNIFORMS: the includer declares these itself, e.g. as globals it fills
// from its own uniform block, as tests/test_gpu.c's adapter does in GLSL 4.50)
#ifndef VXT_ES_NO_UNIFORMS
uniform highp sampler2DArray vxt_tables;
uniform vec3 vxt_box_lo, vxt_box_hi;
uniform vec4 vxt_w2o[3];       // rows of the world-to-object map
uniform int vxt_has_transform; // 0: world = object
uniform ivec2 vxt_grid[6 * VXT_ES_MAX_LEVELS];     // nodes J, K of each face, level after level
uniform vec2 vxt_pos_scale[6 * VXT_ES_MAX_LEVELS]; // face coordinates (u, v) to node units
uniform int vxt_yoff[VXT_ES_MAX_LEVELS];           // level l's first row in each layer
uniform int vxt_level_count;                       // levels bound (1: level 0 alone)
uniform float vxt_w2o_scale;                       // cbrt |det| of the world-to-object map (1 without one)
uniform int vxt_cubic;                             // 1: Catmull-Rom with extrapolated borders, 0: quadrilinear
#endif

// Face 2a is the min side of axis a; S and Up per format-spec 3.2.
vec3 vxt_es_S(int f) {
    if (f == 0) return vec3(0.0, 0.0, -1.0);
    if (f == 1) return vec3(0.0, 0.0, 1.0);
    if (f == 2) return vec3(-1.0, 0.0, 0.0);
    if (f == 3) return vec3(1.0, 0.0, 0.0);
    if (f == 4) return vec3(1.0, 0.0, 0.0);
    return vec3(-1.0, 0.0, 0.0);
}
vec3 vxt_es_Up(int f) {
    return f / 2 == 1 ? vec3(0.0, 0.0, 1.0) : vec3(0.0, 1.0, 0.0);
}
// (u, v) of point p on face f, clamped to the face
vec2 vxt_es_uv(int f, vec3 p) {
    vec3 S = vxt_es_S(f), Up = vxt_es_Up(f);
    int a = f / 2;
    vec3 o;
    for (int i = 0; i < 3; i++) {
        if (i == a)
            o[i] = (f & 1) != 0 ? vxt_box_hi[i] : vxt_box_lo[i];
        else if (S[i] != 0.0)
            o[i] = S[i] > 0.0 ? vxt_box_lo[i] : vxt_box_hi[i];
        else
            o[i] = vxt_box_lo[i];
    }
    vec3 ext = vxt_box_hi - vxt_box_lo;
    vec2 uv = vec2(dot(p - o, S), dot(p - o, Up));
    return clamp(uv, vec2(0.0), vec2(dot(abs(S), ext), dot(abs(Up), ext)));
}

struct VxtEsAxis {
    int i0, n;
    vec4 w;
};
VxtEsAxis vxt_es_linear(float f, int count) {
    VxtEsAxis a;
    a.w = vec4(0.0);
    a.n = 2;
    float top = float(count - 1);
    f = clamp(f, 0.0, top); // NaN clamps to a border on every GPU we know of; the clip rejects NaN rays anyway
    a.i0 = min(int(f), count - 2);
    float x = f - float(a.i0);
    a.w.xy = vec2(1.0 - x, x);
    return a;
}
VxtEsAxis vxt_es_cubic(float f, int count) {
    if (count < 4) return vxt_es_linear(f, count);
    float top = float(count - 1);
    f = clamp(f, 0.0, top);
    int i = min(int(f), count - 2);
    float x = f - float(i), x2 = x * x, x3 = x2 * x;
    vec4 c = 0.5 * vec4(-x3 + 2.0 * x2 - x, 3.0 * x3 - 5.0 * x2 + 2.0, -3.0 * x3 + 4.0 * x2 + x, x3 - x2);
    VxtEsAxis a;
    a.n = 4;
    if (i == 0) {
        a.i0 = 0;
        a.w = vec4(c.y + 3.0 * c.x, c.z - 3.0 * c.x, c.w + c.x, 0.0);
    } else if (i == count - 2) {
        a.i0 = count - 4;
        a.w = vec4(0.0, c.x + c.w, c.y - 3.0 * c.w, c.z + 3.0 * c.w);
    } else {
        a.i0 = i - 1;
        a.w = c;
    }
    return a;
}
VxtEsAxis vxt_es_axis(int lv, int face, int e, float x) {
    float s = x * vxt_pos_scale[6 * lv + face][e];
    int n = vxt_grid[6 * lv + face][e];
    if (vxt_cubic == 1) return vxt_es_cubic(s, n); // WebGL forbids ?: on structs
    return vxt_es_linear(s, n);
}
int vxt_es_layer(int f, int g) {
    return 5 * f - f * (f - 1) / 2 + (g - f - 1);
}
// tau at level lv of the line from xf on face f to xg on face g, f < g: 16 or 256 texelFetch taps
float vxt_es_pairs(int lv, int f, vec2 xf, int g, vec2 xg) {
    VxtEsAxis a0 = vxt_es_axis(lv, f, 0, xf.x), a1 = vxt_es_axis(lv, f, 1, xf.y);
    VxtEsAxis a2 = vxt_es_axis(lv, g, 0, xg.x), a3 = vxt_es_axis(lv, g, 1, xg.y);
    int layer = vxt_es_layer(f, g), Jf = vxt_grid[6 * lv + f].x, Jg = vxt_grid[6 * lv + g].x, y0 = vxt_yoff[lv];
    float sum = 0.0;
    for (int b = 0; b < a1.n; b++) {
        float sb = 0.0;
        for (int a = 0; a < a0.n; a++) {
            int y = y0 + (a1.i0 + b) * Jf + a0.i0 + a;
            float s = 0.0;
            for (int r = 0; r < a3.n; r++) {
                int x = (a3.i0 + r) * Jg + a2.i0;
                float rs = 0.0;
                for (int c = 0; c < a2.n; c++)
                    rs += a2.w[c] * texelFetch(vxt_tables, ivec3(x + c, y, layer), 0).r;
                s += a3.w[r] * rs;
            }
            sb += a0.w[a] * s;
        }
        sum += a1.w[b] * sb;
    }
    return max(sum, 0.0); // the cubic overshoots below 0 next to sharp edges
}

// A ray's chord through the box: entry and exit faces and face coordinates,
// the ray parameters of both ends; 0 if it misses.
struct VxtEsChord {
    int fin, fout;
    vec2 xin, xout;
    float t0, t1, cin, cout; // cosines of the unit direction with the entry and exit normals
    vec3 dn;                 // the unit direction, object space
};
bool vxt_es_chord(vec3 origin, vec3 dir, out VxtEsChord c) {
    vec3 o = origin, d = dir;
    if (vxt_has_transform != 0) {
        for (int r = 0; r < 3; r++) {
            o[r] = dot(vxt_w2o[r].xyz, origin) + vxt_w2o[r].w;
            d[r] = dot(vxt_w2o[r].xyz, dir);
        }
    }
    float t0 = -3.4e38, t1 = 3.4e38;
    int fin = 0, fout = 1;
    for (int a = 0; a < 3; a++) {
        if (d[a] == 0.0) {
            if (o[a] < vxt_box_lo[a] || o[a] > vxt_box_hi[a]) return false;
            continue;
        }
        float inv = 1.0 / d[a];
        float ta = (vxt_box_lo[a] - o[a]) * inv, tb = (vxt_box_hi[a] - o[a]) * inv;
        float tn = min(ta, tb), tf = max(ta, tb);
        if (tn > t0) {
            t0 = tn;
            fin = 2 * a + (d[a] < 0.0 ? 1 : 0); // entered through the min side moving +
        }
        if (tf < t1) {
            t1 = tf;
            fout = 2 * a + (d[a] > 0.0 ? 1 : 0);
        }
    }
    if (!(t1 > t0) || !(t1 > 0.0) || fin == fout) return false;
    vec3 dn = normalize(d);
    c.fin = fin;
    c.fout = fout;
    c.xin = vxt_es_uv(fin, o + t0 * d);
    c.xout = vxt_es_uv(fout, o + t1 * d);
    c.t0 = t0;
    c.t1 = t1;
    c.cin = abs(dn[fin / 2]);
    c.cout = abs(dn[fout / 2]);
    c.dn = dn;
    return true;
}
float vxt_es_chord_tau(int lv, VxtEsChord c) {
    return c.fin < c.fout ? vxt_es_pairs(lv, c.fin, c.xin, c.fout, c.xout)
                          : vxt_es_pairs(lv, c.fout, c.xout, c.fin, c.xin);
}
// The chord's share ahead of an origin inside the box (vxt_trace without a sketch).
float vxt_es_share(VxtEsChord c, float chord) {
    return c.t0 < 0.0 ? chord * (c.t1 / (c.t1 - c.t0)) : chord;
}

// Optical depth along the world ray origin + s dir, s >= 0, from level 0 (from
// inside the box: the chord's share of its length ahead of the origin).
float vxt_es_tau(vec3 origin, vec3 dir) {
    VxtEsChord c;
    if (!vxt_es_chord(origin, dir, c)) return 0.0;
    return vxt_es_share(c, vxt_es_chord_tau(0, c));
}

// The level a cone resolves at one end (vxt_trace_footprint's rule, lookup.c):
// its width w (object units) over the face's level-0 node spacing, less one octave.
float vxt_es_footprint(int face, float w, float cosi) {
    vec2 ps = vxt_pos_scale[face];
    float wf = w / max(cosi, 0.25), l = wf * sqrt(ps.x * ps.y);
    return l > 0.0 ? max(log2(l) - 1.0, 0.0) : 0.0;
}
// A ray cone of zero width at the origin growing by `spread` a unit length (a
// pinhole camera's pixel: 2 tan(fov / 2) / height): the coarsest level that
// resolves it at both ends, two levels blended in transmittance, as
// vxt_trace_footprint answers.
float vxt_es_tau_footprint(vec3 origin, vec3 dir, float spread) {
    VxtEsChord c;
    if (!vxt_es_chord(origin, dir, c)) return 0.0;
    float dl = length(dir) * vxt_w2o_scale, t0 = max(c.t0, 0.0);
    float w0 = spread * t0 * dl, w1 = w0 + spread * (c.t1 - t0) * dl;
    float lam = max(vxt_es_footprint(c.fin, w0, c.cin), vxt_es_footprint(c.fout, w1, c.cout));
    lam = min(lam, float(vxt_level_count - 1));
    int l0 = int(lam);
    float frac = lam - float(l0), v0 = vxt_es_chord_tau(l0, c);
    if (frac > 0.0 && l0 + 1 < vxt_level_count) {
        float v1 = vxt_es_chord_tau(l0 + 1, c);
        float T = (1.0 - frac) * exp(-v0) + frac * exp(-v1);
        v0 = T > 0.0 ? -log(T) : min(v0, v1);
    }
    return vxt_es_share(c, v0);
}

#ifdef VXT_ES_RADIANCE
// ---- radiance (format-spec 16; docs/gpu.md "Radiance") ----
// vxt_radiance: vxt_export_radiance's tables, level 0's layout, two channels
// (RG32F or RG16F): R the light scattered toward the pair's face f, G toward g,
// for unit colour, albedo and phase.  A lit lookup blends them with tau's own
// weights and applies the ray's phase, colour and albedo, as vxt_trace does.
#ifndef VXT_ES_NO_UNIFORMS
uniform highp sampler2DArray vxt_radiance;
uniform vec3 vxt_light_dir; // toward the light, object space, unit (vxt_info.light_dir)
uniform vec3 vxt_light_rgb; // light colour x albedo, per channel
uniform float vxt_phase_g;  // Henyey-Greenstein g (vxt_info.phase_g)
#ifdef VXT_ES_EMISSION
// vxt_emission: vxt_export_emission's tables, the same layout (RG: the light
// emitted along the line reaching f, then g), added to every channel times
// vxt_emission_rgb, its colour (vxt_info.emission_color; 1, 1, 1: white)
uniform highp sampler2DArray vxt_emission;
uniform vec3 vxt_emission_rgb;
#endif
#endif
float vxt_es_phase_hg(float g, float mu) {
    float d = 1.0 + g * g - 2.0 * g * mu;
    return (1.0 - g * g) / (d * sqrt(d));
}
// tau and both ends' S of the line from xf on f to xg on g, f < g, level 0: the
// taps of vxt_es_pairs on both textures (a separate loop, so that tau-only
// lookups fetch nothing more); em both ends' emission (0 without VXT_ES_EMISSION)
vec3 vxt_es_pairs_lit(int f, vec2 xf, int g, vec2 xg, out vec2 em) {
    VxtEsAxis a0 = vxt_es_axis(0, f, 0, xf.x), a1 = vxt_es_axis(0, f, 1, xf.y);
    VxtEsAxis a2 = vxt_es_axis(0, g, 0, xg.x), a3 = vxt_es_axis(0, g, 1, xg.y);
    int layer = vxt_es_layer(f, g), Jf = vxt_grid[f].x, Jg = vxt_grid[g].x;
    vec3 sum = vec3(0.0);
    vec2 esum = vec2(0.0);
    for (int b = 0; b < a1.n; b++) {
        vec3 sb = vec3(0.0);
        vec2 eb = vec2(0.0);
        for (int a = 0; a < a0.n; a++) {
            int y = (a1.i0 + b) * Jf + a0.i0 + a;
            vec3 s = vec3(0.0);
            vec2 e = vec2(0.0);
            for (int r = 0; r < a3.n; r++) {
                int x = (a3.i0 + r) * Jg + a2.i0;
                vec3 rs = vec3(0.0);
                vec2 re = vec2(0.0);
                for (int c = 0; c < a2.n; c++) {
                    ivec3 at = ivec3(x + c, y, layer);
                    rs += a2.w[c] * vec3(texelFetch(vxt_tables, at, 0).r, texelFetch(vxt_radiance, at, 0).rg);
#ifdef VXT_ES_EMISSION
                    re += a2.w[c] * texelFetch(vxt_emission, at, 0).rg;
#endif
                }
                s += a3.w[r] * rs;
                e += a3.w[r] * re;
            }
            sb += a0.w[a] * s;
            eb += a0.w[a] * e;
        }
        sum += a1.w[b] * sb;
        esum += a1.w[b] * eb;
    }
    em = max(esum, vec2(0.0));
    return max(sum, vec3(0.0));
}
// The world ray origin + s dir, s >= 0, at level 0: rgb the light scattered
// toward its origin, w its tau.  Radiance for a ray from outside the box only (0
// from inside, as vxt_trace answers): colour x albedo x phase x min(S, 1 - T) of
// the end it enters by, plus (VXT_ES_EMISSION) the emission toward that end.
// The picture over a background B is B T + rgb.
vec4 vxt_es_lit(vec3 origin, vec3 dir) {
    VxtEsChord c;
    if (!vxt_es_chord(origin, dir, c)) return vec4(0.0);
    bool ff = c.fin < c.fout; // entered by the pair's face f
    vec2 em;
    vec3 r = ff ? vxt_es_pairs_lit(c.fin, c.xin, c.fout, c.xout, em)
                : vxt_es_pairs_lit(c.fout, c.xout, c.fin, c.xin, em);
    float tau = vxt_es_share(c, r.x);
    if (c.t0 < 0.0) return vec4(vec3(0.0), tau);
    float S = min(ff ? r.y : r.z, 1.0 - exp(-r.x));
    vec3 L = vxt_light_rgb * (vxt_es_phase_hg(vxt_phase_g, dot(vxt_light_dir, c.dn)) * S);
#ifdef VXT_ES_EMISSION
    L += vxt_emission_rgb * (ff ? em.x : em.y);
#endif
    return vec4(L, tau);
}
#endif

#ifdef VXT_ES_ATLAS
// ---- hardware filtering (docs/gpu.md "Hardware filtering") ----
// The atlas layout: layer vxt_es_layer(f, g) holds, for every entry node (j, k) of
// f, the exit-node grid of g as a J_g x K_g tile at texel (j J_g, k K_g), so
// texel (j J_g + j', k K_g + k') is the line from (j, k) to (j', k').  Bound with
// LINEAR filtering (R16F is filterable in WebGL2 without an extension), one
// texture() inside a tile blends the 2 x 2 exit nodes around the exit point:
// the exit side of a quadrilinear lookup in one fetch.  Exit coordinates stay
// within the tile's outer texel centres, so no tile bleeds into its neighbour.
// Level 0 only.
uniform highp sampler2DArray vxt_atlas;
uniform vec2 vxt_atlas_size; // texels across and down a layer

// tau of the line from xf on f to xg on g, f < g: the entry side linear (4
// fetches) or Catmull-Rom (16 fetches), the exit side bilinear in hardware.
float vxt_es_pairs_filtered(int f, vec2 xf, int g, vec2 xg, bool cubic_entry) {
    VxtEsAxis a0, a1;
    if (cubic_entry) {
        a0 = vxt_es_cubic(xf.x * vxt_pos_scale[f].x, vxt_grid[f].x);
        a1 = vxt_es_cubic(xf.y * vxt_pos_scale[f].y, vxt_grid[f].y);
    } else {
        a0 = vxt_es_linear(xf.x * vxt_pos_scale[f].x, vxt_grid[f].x);
        a1 = vxt_es_linear(xf.y * vxt_pos_scale[f].y, vxt_grid[f].y);
    }
    ivec2 G = vxt_grid[g];
    vec2 e = clamp(xg * vxt_pos_scale[g], vec2(0.0), vec2(G - 1));
    float layer = float(vxt_es_layer(f, g)), sum = 0.0;
    for (int b = 0; b < a1.n; b++) {
        float sb = 0.0;
        for (int a = 0; a < a0.n; a++) {
            vec2 tile = vec2(float((a0.i0 + a) * G.x), float((a1.i0 + b) * G.y));
            sb += a0.w[a] * texture(vxt_atlas, vec3((tile + e + 0.5) / vxt_atlas_size, layer)).r;
        }
        sum += a1.w[b] * sb;
    }
    return max(sum, 0.0);
}

// The B-spline atlas: the same tiles, each (J_g + 2) x (K_g + 2) texels, holding
// the exit grid's cubic B-spline coefficients c(-1 .. J_g, -1 .. K_g) (a natural
// spline through the nodes: c(0) = f(0), c(-1) = 2 c(0) - c(1), at both ends of
// both axes), coefficient (j', k') at tile texel (j' + 1, k' + 1).  A cubic
// B-spline's weights are all positive, so each axis's four taps fold into two
// linear fetches (Sigg and Hadwiger, GPU Gems 2 ch. 20) and the exit side of a
// cubic lookup costs 4 fetches: 64 with the Catmull-Rom entry.  Fetches stay
// within a tile's outer texel centres.
uniform highp sampler2DArray vxt_atlas_bs;
uniform vec2 vxt_atlas_bs_size;

struct VxtEsBs {
    vec2 p, g; // the two fetch positions in coefficient indices, their weights
};
VxtEsBs vxt_es_bspline(float u, int count) {
    u = clamp(u, 0.0, float(count - 1));
    int i = min(int(u), count - 2);
    float t = u - float(i), s = 1.0 - t, t2 = t * t, t3 = t2 * t;
    float w0 = s * s * s / 6.0, w1 = (4.0 - 6.0 * t2 + 3.0 * t3) / 6.0;
    float w2 = (1.0 + 3.0 * t + 3.0 * t2 - 3.0 * t3) / 6.0, w3 = t3 / 6.0;
    VxtEsBs b;
    b.g = vec2(w0 + w1, w2 + w3); // each >= 1/6: no division by zero
    b.p = vec2(float(i) - 1.0 + w1 / b.g.x, float(i) + 1.0 + w3 / b.g.y);
    return b;
}
// tau of the line from xf on f to xg on g, f < g: Catmull-Rom entry (16 tiles),
// cubic B-spline exit in 4 bilinear fetches a tile
float vxt_es_pairs_bspline(int f, vec2 xf, int g, vec2 xg) {
    VxtEsAxis a0 = vxt_es_cubic(xf.x * vxt_pos_scale[f].x, vxt_grid[f].x);
    VxtEsAxis a1 = vxt_es_cubic(xf.y * vxt_pos_scale[f].y, vxt_grid[f].y);
    ivec2 G = vxt_grid[g];
    vec2 e = xg * vxt_pos_scale[g];
    VxtEsBs bx = vxt_es_bspline(e.x, G.x), by = vxt_es_bspline(e.y, G.y);
    vec2 T = vec2(G + 2);
    float layer = float(vxt_es_layer(f, g)), sum = 0.0;
    for (int b = 0; b < a1.n; b++) {
        float sb = 0.0;
        for (int a = 0; a < a0.n; a++) {
            vec2 tile = vec2(float(a0.i0 + a), float(a1.i0 + b)) * T + 1.5; // + 1: the border, + 0.5: texel centres
            float v = 0.0;
            for (int r = 0; r < 2; r++) {
                float row = 0.0;
                for (int c = 0; c < 2; c++)
                    row += bx.g[c] * texture(vxt_atlas_bs, vec3((tile + vec2(bx.p[c], by.p[r])) / vxt_atlas_bs_size,
                                                                layer)).r;
                v += by.g[r] * row;
            }
            sb += a0.w[a] * v;
        }
        sum += a1.w[b] * sb;
    }
    return max(sum, 0.0);
}
float vxt_es_tau_bspline(vec3 origin, vec3 dir) {
    VxtEsChord c;
    if (!vxt_es_chord(origin, dir, c)) return 0.0;
    float chord = c.fin < c.fout ? vxt_es_pairs_bspline(c.fin, c.xin, c.fout, c.xout)
                                 : vxt_es_pairs_bspline(c.fout, c.xout, c.fin, c.xin);
    return vxt_es_share(c, chord);
}
float vxt_es_tau_filtered(vec3 origin, vec3 dir, bool cubic_entry) {
    VxtEsChord c;
    if (!vxt_es_chord(origin, dir, c)) return 0.0;
    float chord = c.fin < c.fout ? vxt_es_pairs_filtered(c.fin, c.xin, c.fout, c.xout, cubic_entry)
                                 : vxt_es_pairs_filtered(c.fout, c.xout, c.fin, c.xin, cubic_entry);
    return vxt_es_share(c, chord);
}
#endif
