// libvxt's shader sampler (GLSL 4.50): transmittance through a volumetric
// texture exported by `vxt export` (README "GPU export").  The same entry and
// exit faces, table coordinates and interpolation weights as the CPU decoder
// (src/query/lookup.c, src/kinds/kind_pairs.c, src/kinds/kind_face.c), so a shader and
// vxt_trace agree to the precision of the exported samples.
//
// Include this after your #version line; before it you may define
//   VXT_PARAMS_BINDING   the uniform block's binding (default 0)
//   VXT_TABLES_BINDING   the table sampler's binding (default 0)
// Then call vxt_transmittance(origin, dir) (world space, any |dir|), or
// vxt_tau(origin, dir) for the optical depth.  Bind:
//   - a sampler2DArray holding the export's layers: texture width x height x
//     layers, one channel (GL_R16F for half, GL_R32F for float), filtering
//     irrelevant (every sample is read with texelFetch);
//   - the std140 block VxtParams below, filled from the export's attributes
//     (vxtBoxMin, vxtWorldToObject, vxtFace<f>Grid, ..., or the JSON sidecar).
//
// Covered: every table kind libvxt writes (face pairs, hemi-oct, paper),
// bilinear and cubic, one level at a time, rays from outside the box; a ray
// starting inside gets the CPU's estimate (the chord's share ahead of it).
// Not covered: footprint level selection and blending two levels.

#ifndef VXT_PARAMS_BINDING
#define VXT_PARAMS_BINDING 0
#endif
#ifndef VXT_TABLES_BINDING
#define VXT_TABLES_BINDING 0
#endif

// Doubles (core since GLSL 4.00) where the CPU decoder computes in double:
// the transform, the clip, the faces a ray meets and its table coordinates.
// Which face holds a ray that meets an edge decides a per-face lookup, so the
// shader decides it in the same arithmetic as vxt_trace; the kernels' weights
// and sums are float on both sides.
layout(std140, binding = VXT_PARAMS_BINDING) uniform VxtParams {
    dvec4 vxt_box_lo;          // xyz: the box in object space (vxtBoxMin)
    dvec4 vxt_box_hi;          // vxtBoxMax
    dvec4 vxt_w2o[3];          // rows of the world-to-object affine map (vxtWorldToObject)
    dvec4 vxt_face_scale[6];   // per face: xy pos_scale (vxtFace<f>PosScale)
    ivec4 vxt_face_grid[6];    // per face: xy spatial samples J, K (vxtFace<f>Grid)
    ivec4 vxt_mode;            // x: kind (0 hemioct, 1 paper, 2 pairs), y: interp (0 bilinear, 1 cubic),
                               // z: has transform, w: lines once
    ivec4 vxt_dirs;            // x, y: angles na, nb of the level; z: param samples (vxtParamSamples);
                               // w: oblique exits read at the exit end (vxtObliqueExits)
    dvec4 vxt_misc;            // x: pos bias (vxtPosBias), y: dir scale (vxtDirScale)
};
layout(binding = VXT_TABLES_BINDING) uniform sampler2DArray vxt_tables;

// ---- box geometry (src/base/faces.c): face 2a is the min side of axis a, N = +e_a ----
dvec3 vxt_face_N(int f) {
    dvec3 n = dvec3(0.0);
    n[f / 2] = (f & 1) != 0 ? -1.0 : 1.0;
    return n;
}
dvec3 vxt_face_Up(int f) {
    dvec3 u = dvec3(0.0);
    u[f / 2 == 1 ? 2 : 1] = 1.0;
    return u;
}
dvec3 vxt_face_S(int f) {
    return cross(vxt_face_Up(f), vxt_face_N(f));
}
// (u, v) of point p on face f, clamped to the face
dvec2 vxt_face_uv(int f, dvec3 p) {
    int a = f / 2;
    dvec3 Up = vxt_face_Up(f), S = vxt_face_S(f), o;
    for (int i = 0; i < 3; i++) {
        if (i == a)
            o[i] = (f & 1) != 0 ? vxt_box_hi[i] : vxt_box_lo[i];
        else if (S[i] != 0.0)
            o[i] = S[i] > 0.0 ? vxt_box_lo[i] : vxt_box_hi[i];
        else
            o[i] = vxt_box_lo[i];
    }
    dvec3 ext = vxt_box_hi.xyz - vxt_box_lo.xyz;
    dvec2 uv = dvec2(dot(p - o, S), dot(p - o, Up)); // one non-zero term each: exact as the CPU's
    return clamp(uv, dvec2(0.0), dvec2(dot(abs(S), ext), dot(abs(Up), ext)));
}
// face-local direction (d.S, d.Up, d.N)
dvec3 vxt_face_local(int f, dvec3 d) {
    return dvec3(dot(d, vxt_face_S(f)), dot(d, vxt_face_Up(f)), dot(d, vxt_face_N(f)));
}
// Of the faces p lies on, the one unit direction dn enters least obliquely
// (on an edge the other face is nearly tangent); if rounding put p on none,
// the slab of ray o + s d entered last (vxt__entry_at).
int vxt_entry_face(dvec3 p, dvec3 dn, dvec3 o, dvec3 d) {
    int best = -1;
    double best_cos = -1.0;
    for (int f = 0; f < 6; f++) {
        int a = f / 2;
        double plane = (f & 1) != 0 ? vxt_box_hi[a] : vxt_box_lo[a];
        if (abs(p[a] - plane) > 1e-9LF * (vxt_box_hi[a] - vxt_box_lo[a])) continue;
        double c = (f & 1) != 0 ? -dn[a] : dn[a];
        if (c <= 0.0) continue;
        if (c > best_cos) {
            best_cos = c;
            best = f;
        }
    }
    if (best >= 0) return best;
    double bt = -1.0 / 0.0;
    for (int a = 0; a < 3; a++) {
        if (d[a] == 0.0) continue;
        double ta = ((d[a] > 0.0 ? vxt_box_lo[a] : vxt_box_hi[a]) - o[a]) / d[a];
        if (ta > bt) {
            bt = ta;
            best = 2 * a + (d[a] < 0.0 ? 1 : 0);
        }
    }
    return max(best, 0);
}

// ---- kernel axes (src/kinds/kind.h, src/kinds/kind_face.c) ----
// `n` weights on consecutive samples from i0; the fraction is taken in double
// and the weights computed in float, as on the CPU.
struct VxtAxis {
    int i0, n;
    vec4 w;
};
// linear, clamped to the table (NaN clamps low)
VxtAxis vxt_axis_linear(double f, int count) {
    VxtAxis a;
    a.w = vec4(0.0);
    if (count < 2) {
        a.i0 = 0;
        a.n = 1;
        a.w.x = 1.0;
        return a;
    }
    a.n = 2;
    double top = double(count - 1);
    if (!(f > 0.0)) f = 0.0;
    if (f >= top) {
        a.i0 = count - 2;
        a.w.y = 1.0;
        return a;
    }
    a.i0 = int(f);
    float x = float(f - double(a.i0));
    a.w.xy = vec2(1.0 - x, x);
    return a;
}
vec4 vxt_catmull_rom(float x) {
    float x2 = x * x, x3 = x2 * x;
    return 0.5 * vec4(-x3 + 2.0 * x2 - x, 3.0 * x3 - 5.0 * x2 + 2.0, -3.0 * x3 + 4.0 * x2 + x, x3 - x2);
}
// Catmull-Rom, the missing border neighbour extrapolated (face pairs)
VxtAxis vxt_axis_cubic_extrap(double f, int count) {
    if (count < 4) return vxt_axis_linear(f, count);
    double top = double(count - 1);
    if (!(f > 0.0)) f = 0.0;
    if (f > top) f = top;
    int i = min(int(f), count - 2);
    vec4 c = vxt_catmull_rom(float(f - double(i))); // wm, w0, w1, w2
    VxtAxis a;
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

// ---- face pairs (src/kinds/kind_pairs.c) ----
int vxt_pair_layer(int f, int g) {
    return 5 * f - f * (f - 1) / 2 + (g - f - 1);
}
VxtAxis vxt_pair_axis(int face, int e, double x) {
    double s = x * vxt_face_scale[face][e];
    int n = vxt_face_grid[face][e];
    return vxt_mode.y == 1 ? vxt_axis_cubic_extrap(s, n) : vxt_axis_linear(s, n);
}
// tau of the line from xf on face f to xg on face g, f < g: 16 or 256 taps
float vxt_pairs_lookup(int f, dvec2 xf, int g, dvec2 xg) {
    VxtAxis a0 = vxt_pair_axis(f, 0, xf.x), a1 = vxt_pair_axis(f, 1, xf.y);
    VxtAxis a2 = vxt_pair_axis(g, 0, xg.x), a3 = vxt_pair_axis(g, 1, xg.y);
    int layer = vxt_pair_layer(f, g), Jf = vxt_face_grid[f].x, Jg = vxt_face_grid[g].x;
    float sum = 0.0;
    for (int b = 0; b < a1.n; b++) {
        if (a1.w[b] == 0.0) continue;
        float sb = 0.0;
        for (int a = 0; a < a0.n; a++) {
            if (a0.w[a] == 0.0) continue;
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
// The exit end of a line leaving at q along dn, entered through face f: of the
// faces q lies on, the one the reversed ray enters least obliquely, never f.
int vxt_exit_face(dvec3 q, dvec3 dn, int f) {
    int g = vxt_entry_face(q, -dn, q, -dn);
    if (g != f) return g;
    for (int h = 0; h < 6; h++) {
        int a = h / 2;
        double plane = (h & 1) != 0 ? vxt_box_hi[a] : vxt_box_lo[a];
        if (h != f && abs(q[a] - plane) <= 1e-9LF * (vxt_box_hi[a] - vxt_box_lo[a])) return h;
    }
    return f ^ 1;
}

// ---- per-face direction tables (src/kinds/kind_face.c, src/base/param.c) ----
// atan in double (GLSL's is float only): |z| <= 1 halved four times by
// atan z = 2 atan(z / (1 + sqrt(1 + z^2))), then its series to z^13
double vxt_atan1(double z) {
    for (int i = 0; i < 4; i++)
        z = z / (1.0 + sqrt(1.0 + z * z));
    double z2 = z * z, s = 1.0 / 13.0;
    for (int k = 11; k >= 1; k -= 2)
        s = 1.0 / double(k) - z2 * s;
    return 16.0 * z * s;
}
// atan2(y, x) for x >= 0, as C's
double vxt_atan2(double y, double x) {
    const double half_pi = 1.5707963267948966LF;
    if (x == 0.0) return y > 0.0 ? half_pi : y < 0.0 ? -half_pi : 0.0LF;
    double z = y / x;
    if (abs(z) <= 1.0) return vxt_atan1(z);
    return (z > 0.0 ? half_pi : -half_pi) - vxt_atan1(1.0 / z);
}
// table coordinates of a face-local direction (level 0's samples)
dvec2 vxt_param_from_dir(dvec3 d) {
    d.z = max(d.z, 0.0LF);
    double scale = vxt_dirs.z > 1 ? double(vxt_dirs.z - 1) : 0.0LF;
    if (vxt_mode.x == 1) { // the paper's angles
        const double half_pi = 1.5707963267948966LF;
        dvec2 ab = dvec2(vxt_atan2(d.x, d.z), vxt_atan2(d.y, d.z));
        return (ab + half_pi) / (2.0 * half_pi) * scale;
    }
    double l1 = abs(d.x) + abs(d.y) + d.z; // hemi-octahedral
    if (!(l1 > 0.0)) return dvec2(0.5LF * scale);
    double px = d.x / l1, py = d.y / l1;
    return dvec2((px + py + 1.0) * 0.5 * scale, (px - py + 1.0) * 0.5 * scale);
}
// clamped Catmull-Rom along a direction axis: indices and weights
void vxt_dir_cubic(double f, int n, out ivec4 idx, out vec4 w) {
    double top = double(n - 1);
    if (!(f > 0.0)) f = 0.0;
    if (f > top) f = top;
    int i = min(int(f), n - 2);
    w = vxt_catmull_rom(float(f - double(i)));
    idx = ivec4(max(i - 1, 0), i, i + 1, min(i + 2, n - 1));
}
// positions bilinear; directions bilinear or Catmull-Rom
float vxt_face_lookup(int face, dvec2 uv, dvec2 fab) {
    int J = vxt_face_grid[face].x, K = vxt_face_grid[face].y, na = vxt_dirs.x, nb = vxt_dirs.y;
    dvec2 fp = uv * vxt_face_scale[face].xy + vxt_misc.x;
    VxtAxis pj = vxt_axis_linear(fp.x, J), pk = vxt_axis_linear(fp.y, K);
    fab *= vxt_misc.y;
    ivec4 ia, ib;
    vec4 wa, wb;
    int nd = 4;
    if (vxt_mode.y == 1) {
        vxt_dir_cubic(fab.x, na, ia, wa);
        vxt_dir_cubic(fab.y, nb, ib, wb);
    } else {
        VxtAxis xa = vxt_axis_linear(fab.x, na), xb = vxt_axis_linear(fab.y, nb);
        ia = ivec4(xa.i0, min(xa.i0 + 1, na - 1), 0, 0);
        ib = ivec4(xb.i0, min(xb.i0 + 1, nb - 1), 0, 0);
        wa = xa.w;
        wb = xb.w;
        nd = 2;
    }
    float sum = 0.0;
    for (int k = 0; k < pk.n; k++)
        for (int j = 0; j < pj.n; j++) {
            float wc = pj.w[j] * pk.w[k];
            if (wc == 0.0) continue;
            int y = (pk.i0 + k) * J + pj.i0 + j;
            float s = 0.0;
            for (int b = 0; b < nd; b++) {
                float rs = 0.0;
                for (int a = 0; a < nd; a++)
                    rs += wa[a] * texelFetch(vxt_tables, ivec3(ib[b] * na + ia[a], y, face), 0).r;
                s += wb[b] * rs;
            }
            sum += wc * s;
        }
    return vxt_mode.y == 1 ? max(sum, 0.0) : sum;
}

// ---- the trace (src/query/lookup.c) ----
// Optical depth along the world-space ray origin + s dir, s >= 0.
float vxt_tau(vec3 origin, vec3 dir) {
    precise dvec3 o = dvec3(origin), d = dvec3(dir);
    if (vxt_mode.z != 0) {
        dvec3 wo = o, wd = d;
        for (int r = 0; r < 3; r++) {
            o[r] = vxt_w2o[r].x * wo.x + vxt_w2o[r].y * wo.y + vxt_w2o[r].z * wo.z + vxt_w2o[r].w;
            d[r] = vxt_w2o[r].x * wd.x + vxt_w2o[r].y * wd.y + vxt_w2o[r].z * wd.z;
        }
    }
    precise double t0 = -1.0 / 0.0, t1 = 1.0 / 0.0;
    for (int a = 0; a < 3; a++) { // vxt__clip_box
        if (d[a] == 0.0) {
            if (o[a] < vxt_box_lo[a] || o[a] > vxt_box_hi[a]) return 0.0;
            continue;
        }
        double inv = 1.0 / d[a];
        double ta = (vxt_box_lo[a] - o[a]) * inv, tb = (vxt_box_hi[a] - o[a]) * inv;
        t0 = max(t0, min(ta, tb));
        t1 = min(t1, max(ta, tb));
    }
    double dl = sqrt(dot(d, d));
    if (!(dl > 0.0) || !(t0 <= t1) || !(t1 > t0) || !(t1 > 0.0)) return 0.0;
    precise dvec3 p = o + t0 * d, q = o + t1 * d;
    dvec3 dn = d / dl;
    int fin = vxt_entry_face(p, dn, o, d);
    float chord;
    if (vxt_mode.x == 2) {
        int fout = vxt_exit_face(q, dn, fin);
        dvec2 xin = vxt_face_uv(fin, p), xout = vxt_face_uv(fout, q);
        chord = fin < fout ? vxt_pairs_lookup(fin, xin, fout, xout) : vxt_pairs_lookup(fout, xout, fin, xin);
    } else {
        // lines once: a line with d.x < 0 is stored where it leaves; oblique
        // exits: one leaving within 10 degrees of its exit face's plane, more
        // obliquely than it entered, is read there (format-spec 7.1, 7.3)
        bool reversed = vxt_mode.w != 0 && dn.x < 0.0;
        dvec3 lin = vxt_face_local(fin, dn);
        int fout = reversed || vxt_dirs.w != 0 ? vxt_entry_face(q, -dn, q, -d) : fin;
        dvec3 lout = vxt_face_local(fout, -dn);
        if (reversed || (vxt_dirs.w != 0 && lout.z < 0.17364817766693033LF && lout.z < lin.z))
            chord = vxt_face_lookup(fout, vxt_face_uv(fout, q), vxt_param_from_dir(lout));
        else
            chord = vxt_face_lookup(fin, vxt_face_uv(fin, p), vxt_param_from_dir(lin));
    }
    return t0 < 0.0 ? float(double(chord) * (t1 / (t1 - t0))) : chord;
}

float vxt_transmittance(vec3 origin, vec3 dir) {
    return exp(-vxt_tau(origin, dir));
}
