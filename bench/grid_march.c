/* The march's side of the size frontier: a voxel grid box-averaged by k along
 * each axis, stored as u8 and zlib-compressed (the smaller of the values and
 * their 3D Lorenzo residuals, level 9), answered by the exact integral of its
 * trilinear field — against .vxt files on the same lines.  What marching a
 * smaller grid costs in bytes and time for a given accuracy, so the README can
 * say where a table lookup wins and where shipping voxels does.
 *
 * usage: vxt_grid_march VOLUME.nhdr|SCENE [--scale S] [--rays N] [FILE.vxt ...]
 * A scene is voxelized at 32 ... 128 voxels an edge (u8 codes of its largest
 * density at the voxel centres) instead of coarsened.  Also fixed-step
 * midpoint marches of the finest grid at 1, 2 and 4 voxels a step.
 * Lines: vxt eval's (vxt_random_line through the box, seed 1); errors |dT|
 * against the exact integral of the full grid or the scene's closed form;
 * one thread. */
#include "../tools/stats.h"
#include "vxt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

typedef struct lines {
    size_t n;
    double *o, *d, *tau; /* tau: the full grid's exact integral */
} lines;

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* p99 and max |dT| of answers `got` against the lines' reference. */
static void errors(const lines *L, const double *got, double *p99, double *max) {
    double *e = malloc(L->n * sizeof *e);
    for (size_t i = 0; i < L->n; i++)
        e[i] = fabs(exp(-got[i]) - exp(-L->tau[i]));
    qsort(e, L->n, sizeof *e, cmp_double);
    *p99 = e[(size_t)ceil(0.99 * (double)L->n) - 1];
    *max = e[L->n - 1];
    free(e);
}

/* zlib level 9 of n bytes. */
static size_t deflated(const uint8_t *p, size_t n) {
    uLongf m = compressBound(n);
    uint8_t *z = malloc(m);
    if (!z || compress2(z, &m, p, n, 9) != Z_OK) m = 0;
    free(z);
    return m;
}

/* The smaller of the grid's codes deflated and its 3D Lorenzo residuals
 * (v - (a + b + c - ab - ac - bc + abc), modulo 2^(8 bytes)) deflated, `bytes`
 * 1 or 2 a code, stored as byte planes (every low byte, then every high one). */
static size_t grid_bytes(const uint16_t *v, const uint32_t n[3], int bytes) {
    size_t total = (size_t)n[0] * n[1] * n[2], sy = n[0], sz = (size_t)n[0] * n[1];
    uint8_t *raw = malloc(total * bytes), *res = malloc(total * bytes);
    for (uint32_t z = 0; z < n[2]; z++)
        for (uint32_t y = 0; y < n[1]; y++)
            for (uint32_t x = 0; x < n[0]; x++) {
                size_t i = z * sz + y * sy + x;
                int p = 0;
                for (int m = 1; m < 8; m++) {
                    if (((m & 1) && !x) || ((m & 2) && !y) || ((m & 4) && !z)) continue;
                    size_t at = i - ((m & 1) ? 1 : 0) - ((m & 2) ? sy : 0) - ((m & 4) ? sz : 0);
                    p += (__builtin_popcount((unsigned)m) & 1) ? v[at] : -v[at];
                }
                unsigned r = (unsigned)(v[i] - p);
                for (int b = 0; b < bytes; b++) {
                    raw[b * total + i] = (uint8_t)(v[i] >> (8 * b));
                    res[b * total + i] = (uint8_t)(r >> (8 * b));
                }
            }
    size_t a = deflated(raw, total * bytes), b = deflated(res, total * bytes);
    free(raw);
    free(res);
    return a < b ? a : b;
}

/* The fine grid box-averaged by k, as u8 codes of the same scale. */
static uint16_t *coarsen(const vxt_volume *v, double scale, int k, uint32_t nc[3]) {
    uint32_t n[3];
    double sp[3], org[3];
    vxt_volume_grid(v, n, sp, org);
    for (int a = 0; a < 3; a++)
        nc[a] = (n[a] + (uint32_t)k - 1) / (uint32_t)k;
    uint16_t *c = malloc((size_t)nc[0] * nc[1] * nc[2] * sizeof *c);
    for (uint32_t Z = 0; Z < nc[2]; Z++)
        for (uint32_t Y = 0; Y < nc[1]; Y++)
            for (uint32_t X = 0; X < nc[0]; X++) {
                double sum = 0;
                int cnt = 0;
                for (uint32_t z = Z * k; z < (Z + 1) * k && z < n[2]; z++)
                    for (uint32_t y = Y * k; y < (Y + 1) * k && y < n[1]; y++)
                        for (uint32_t x = X * k; x < (X + 1) * k && x < n[0]; x++) {
                            double p[3] = {org[0] + x * sp[0], org[1] + y * sp[1], org[2] + z * sp[2]};
                            sum += vxt_volume_density(v, p) / scale * 255; /* the voxel's code */
                            cnt++;
                        }
                c[((size_t)Z * nc[1] + Y) * nc[0] + X] = (uint16_t)lround(sum / cnt);
            }
    return c;
}

/* Exact integrals of every line through src, best of two passes (ns a line). */
static double integrate_all(const vxt_source *src, const lines *L, double *out) {
    double best = INFINITY;
    for (int pass = 0; pass < 2; pass++) {
        double t0 = tool_now_s();
        for (size_t i = 0; i < L->n; i++)
            out[i] = vxt_source_integrate(src, L->o + 3 * i, L->d + 3 * i, 0, INFINITY);
        double el = tool_now_s() - t0;
        best = el < best ? el : best;
    }
    return 1e9 * best / (double)L->n;
}

/* A grid of u8 or u16 codes (bytes 1 or 2) as a volume of `scale`: nc voxels
 * of spacing spc from origin orc. */
static vxt_volume *grid_volume(const uint16_t *c, const uint32_t nc[3], int bytes, const double spc[3],
                               const double orc[3], double scale) {
    size_t total = (size_t)nc[0] * nc[1] * nc[2];
    uint8_t *le = malloc(total * bytes);
    for (size_t i = 0; i < total; i++)
        for (int b = 0; b < bytes; b++)
            le[i * bytes + b] = (uint8_t)(c[i] >> (8 * b));
    vxt_volume_options vo;
    vxt_volume_options_init(&vo);
    vo.scale = scale;
    vxt_volume *cv = NULL;
    vxt_diag dg;
    vxt_voxel_type ty = bytes == 2 ? VXT_VOXEL_U16 : VXT_VOXEL_U8;
    if (vxt_volume_create(nc, ty, 0, le, total * bytes, spc, orc, &vo, &cv, &dg) != VXT_OK) {
        fprintf(stderr, "grid %u x %u x %u: %s\n", nc[0], nc[1], nc[2], dg.message);
        exit(1);
    }
    free(le);
    return cv;
}

/* The rows of one grid: its exact integral, and with `marches` fixed-step
 * midpoint marches at 1, 2 and 4 voxels a step. */
static void grid_rows(const char *what, const uint16_t *c, const uint32_t nc[3], int bytes_per,
                      const double spc[3], const double orc[3], double scale, int marches, const lines *L,
                      double *got) {
    vxt_volume *cv = grid_volume(c, nc, bytes_per, spc, orc, scale);
    vxt_source src;
    vxt_source_from_volume(cv, &src);
    size_t bytes = grid_bytes(c, nc, bytes_per);
    double ns = integrate_all(&src, L, got), p99, max;
    errors(L, got, &p99, &max);
    printf("| %s, exact integral | %u x %u x %u | %zu | %.4f | %.3f | %.0f |\n", what, nc[0], nc[1], nc[2],
           bytes, p99, max, ns);
    for (int m = 0; m < 3 && marches; m++) {
        double step = (1 << m) * fmin(spc[0], fmin(spc[1], spc[2])), best = INFINITY;
        for (int pass = 0; pass < 2; pass++) {
            double t0 = tool_now_s();
            for (size_t i = 0; i < L->n; i++)
                got[i] = vxt_source_march(&src, L->o + 3 * i, L->d + 3 * i, 0, INFINITY, step);
            double el = tool_now_s() - t0;
            best = el < best ? el : best;
        }
        errors(L, got, &p99, &max);
        printf("| %s, march of %d voxel%s a step | %u x %u x %u | %zu | %.4f | %.3f | %.0f |\n", what, 1 << m,
               m ? "s" : "", nc[0], nc[1], nc[2], bytes, p99, max, 1e9 * best / (double)L->n);
    }
    vxt_volume_free(cv);
}

static void coarse_row(const vxt_volume *v, double scale, int k, const lines *L, double *got) {
    uint32_t nc[3], n[3];
    double sp[3], org[3], spc[3], orc[3];
    vxt_volume_grid(v, n, sp, org);
    uint16_t *c = coarsen(v, scale, k, nc);
    for (int a = 0; a < 3; a++) {
        spc[a] = k * sp[a];
        orc[a] = org[a] + 0.5 * (k - 1) * sp[a]; /* the centre of the block */
    }
    char what[64];
    snprintf(what, sizeof what, "voxels / %d, u8", k);
    grid_rows(what, c, nc, 1, spc, orc, scale, k == 1, L, got);
    free(c);
}

/* The scene sampled at the centres of N voxels along the box's longest edge
 * (proportionally on the others), u8 or u16 codes of its largest sampled density. */
static void scene_row(const vxt_scene *s, const double lo[3], const double hi[3], int N, int bytes,
                      int marches, const lines *L, double *got) {
    double e = fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2])), h = e / N, sp[3], org[3], top = 0;
    uint32_t n[3];
    for (int a = 0; a < 3; a++) {
        n[a] = (uint32_t)fmax(1, lround((hi[a] - lo[a]) / h));
        sp[a] = (hi[a] - lo[a]) / n[a];
        org[a] = lo[a] + 0.5 * sp[a];
    }
    size_t total = (size_t)n[0] * n[1] * n[2];
    double *rho = malloc(total * sizeof *rho);
    uint16_t *c = malloc(total * sizeof *c);
    double top_code = bytes == 2 ? 65535 : 255;
    for (size_t i = 0; i < total; i++) {
        size_t x = i % n[0], y = i / n[0] % n[1], z = i / ((size_t)n[0] * n[1]);
        double p[3] = {org[0] + x * sp[0], org[1] + y * sp[1], org[2] + z * sp[2]};
        rho[i] = vxt_scene_density(s, p);
        top = fmax(top, rho[i]);
    }
    for (size_t i = 0; i < total; i++)
        c[i] = (uint16_t)lround(top_code * rho[i] / top);
    char what[64];
    snprintf(what, sizeof what, "voxelized at %d, u%d", N, 8 * bytes);
    grid_rows(what, c, n, bytes, sp, org, top, marches, L, got);
    free(rho);
    free(c);
}

static void file_row(const char *path, const lines *L, double *got) {
    vxt_texture *t = NULL;
    vxt_diag dg;
    if (vxt_open_file(path, NULL, &t, &dg) != VXT_OK) {
        fprintf(stderr, "%s\n", dg.message);
        exit(1);
    }
    double best = INFINITY;
    for (int pass = 0; pass < 3; pass++) {
        double t0 = tool_now_s();
        for (size_t i = 0; i < L->n; i++)
            got[i] = vxt_trace(t, L->o + 3 * i, L->d + 3 * i, NULL);
        double el = tool_now_s() - t0;
        best = el < best ? el : best;
    }
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    double p99, max;
    errors(L, got, &p99, &max);
    FILE *f = fopen(path, "rb");
    long bytes = -1;
    if (f && fseek(f, 0, SEEK_END) == 0) bytes = ftell(f);
    if (f) fclose(f);
    const char *base = strrchr(path, '/');
    printf("| %s (%s, %u x %u on face 4) | | %ld | %.4f | %.3f | %.0f |\n", base ? base + 1 : path,
           vxt_param_name(in.param), in.faces[4].grid[0], in.faces[4].grid[1], bytes, p99, max,
           1e9 * best / (double)L->n);
    vxt_texture_free(t);
}

int main(int argc, char **argv) {
    const char *vol = NULL;
    double scale = 1;
    size_t n = 100000;
    int first_file = argc;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--scale") && i + 1 < argc)
            scale = atof(argv[++i]);
        else if (!strcmp(argv[i], "--rays") && i + 1 < argc)
            n = (size_t)atol(argv[++i]);
        else if (!vol)
            vol = argv[i];
        else {
            first_file = i;
            break;
        }
    }
    if (!vol || !(scale > 0) || n == 0) {
        fprintf(stderr, "usage: vxt_grid_march VOLUME.nhdr [--scale S] [--rays N] [FILE.vxt ...]\n");
        return 2;
    }
    vxt_volume *v = NULL;
    vxt_scene *sc = NULL;
    vxt_diag dg;
    const char *dot = strrchr(vol, '.');
    if (dot && !strcmp(dot, ".scene")) {
        if (vxt_scene_create(NULL, &sc) != VXT_OK || vxt_scene_load(sc, vol, &dg) != VXT_OK) {
            fprintf(stderr, "%s\n", dg.message);
            return 1;
        }
    } else {
        vxt_volume_options vo;
        vxt_volume_options_init(&vo);
        vo.scale = scale;
        if (vxt_volume_load_nrrd(vol, &vo, &v, &dg) != VXT_OK) {
            fprintf(stderr, "%s\n", dg.message);
            return 1;
        }
    }
    lines L = {n, malloc(3 * n * sizeof(double)), malloc(3 * n * sizeof(double)), malloc(n * sizeof(double))};
    double *got = malloc(n * sizeof(double));
    vxt_source src;
    if (sc)
        vxt_source_from_scene(sc, &src);
    else
        vxt_source_from_volume(v, &src);
    uint64_t rng = 1 * 0x9E3779B97F4A7C15ull + 12345; /* vxt eval --seed 1 */
    for (size_t i = 0; i < n; i++)
        vxt_random_line(&rng, src.box_min, src.box_max, L.o + 3 * i, L.d + 3 * i);
    double ns_ref = integrate_all(&src, &L, L.tau);
    if (sc)
        printf("%s: %zu random lines (vxt eval's), |dT| against the closed form, one thread\n\n", vol, n);
    else
        printf(
            "%s, scale %g: %zu random lines (vxt eval's), |dT| against the full grid's exact integral, one "
            "thread\n\n",
            vol, scale, n);
    printf("| answer | grid | bytes | p99 \\|dT\\| | max \\|dT\\| | ns/line |\n|---|---|---|---|---|---|\n");
    printf("| the reference (%s) | | | 0 | 0 | %.0f |\n", sc ? "closed form" : "exact integral of the grid",
           ns_ref);
    if (sc) {
        static const int Ns[] = {32, 48, 64, 96, 128};
        for (int bytes = 1; bytes <= 2; bytes++)
            for (size_t i = 0; i < sizeof Ns / sizeof *Ns; i++)
                scene_row(sc, src.box_min, src.box_max, Ns[i], bytes, Ns[i] == 128, &L, got);
    } else {
        static const int ks[] = {1, 2, 3, 4, 5, 6, 8}; /* 1: the grid itself, re-coded (a check: p99 0) */
        for (size_t i = 0; i < sizeof ks / sizeof *ks; i++)
            coarse_row(v, scale, ks[i], &L, got);
    }
    for (int i = first_file; i < argc; i++)
        file_row(argv[i], &L, got);
    free(L.o);
    free(L.d);
    free(L.tau);
    free(got);
    vxt_volume_free(v);
    vxt_scene_free(sc);
    return 0;
}
