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

// (VXT_ES_NO_UNIFORMS: the includer declares these itself, e.g. as globals it fills
// from its own uniform block, as tests/test_gpu.c's adapter does in GLSL 4.50)
#ifndef VXT_ES_NO_UNIFORMS
uniform highp sampler2DArray vxt_tables;
uniform vec3 vxt_box_lo, vxt_box_hi;
uniform vec4 vxt_w2o[3];       // rows of the world-to-object map
uniform int vxt_has_transform; // 0: world = object
uniform ivec2 vxt_grid[6];     // nodes J, K of each face
uniform vec2 vxt_pos_scale[6]; // face coordinates (u, v) to node units
uniform int vxt_cubic;         // 1: Catmull-Rom with extrapolated borders, 0: quadrilinear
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
VxtEsAxis vxt_es_axis(int face, int e, float x) {
    float s = x * vxt_pos_scale[face][e];
    int n = vxt_grid[face][e];
    if (vxt_cubic == 1) return vxt_es_cubic(s, n); // WebGL forbids ?: on structs
    return vxt_es_linear(s, n);
}
int vxt_es_layer(int f, int g) {
    return 5 * f - f * (f - 1) / 2 + (g - f - 1);
}
// tau of the line from xf on face f to xg on face g, f < g: 16 or 256 texelFetch taps
float vxt_es_pairs(int f, vec2 xf, int g, vec2 xg) {
    VxtEsAxis a0 = vxt_es_axis(f, 0, xf.x), a1 = vxt_es_axis(f, 1, xf.y);
    VxtEsAxis a2 = vxt_es_axis(g, 0, xg.x), a3 = vxt_es_axis(g, 1, xg.y);
    int layer = vxt_es_layer(f, g), Jf = vxt_grid[f].x, Jg = vxt_grid[g].x;
    float sum = 0.0;
    for (int b = 0; b < a1.n; b++) {
        float sb = 0.0;
        for (int a = 0; a < a0.n; a++) {
            int y = (a1.i0 + b) * Jf + a0.i0 + a;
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

// Optical depth along the world ray origin + s dir, s >= 0 (from inside the box:
// the chord's share of its length ahead of the origin, as vxt_trace without a sketch).
float vxt_es_tau(vec3 origin, vec3 dir) {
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
            if (o[a] < vxt_box_lo[a] || o[a] > vxt_box_hi[a]) return 0.0;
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
    if (!(t1 > t0) || !(t1 > 0.0) || fin == fout) return 0.0;
    vec3 p = o + t0 * d, q = o + t1 * d;
    vec2 xin = vxt_es_uv(fin, p), xout = vxt_es_uv(fout, q);
    float chord = fin < fout ? vxt_es_pairs(fin, xin, fout, xout) : vxt_es_pairs(fout, xout, fin, xin);
    return t0 < 0.0 ? chord * (t1 / (t1 - t0)) : chord;
}
