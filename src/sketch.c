/* The density sketch (format-spec 14): baking it, the share of a chord it
 * gives a segment, and its block's bytes. */
#include "sketch.h"

#include "bytes.h"
#include "texture.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#define SUB 4 /* points a node's mean takes along each axis */

int vxt__sketch_dims(const double lo[3], const double hi[3], int cells, uint32_t n[3]) {
    if (cells < 1 || cells > VXT__SKETCH_MAX_NODES - 1) return 0;
    double ext = 0;
    for (int k = 0; k < 3; k++)
        ext = hi[k] - lo[k] > ext ? hi[k] - lo[k] : ext;
    for (int k = 0; k < 3; k++) {
        double c = ceil(cells * (hi[k] - lo[k]) / ext - 1e-9);
        n[k] = 1 + (uint32_t)(c < 1 ? 1 : c > cells ? cells : c);
    }
    return 1;
}

/* Node geometry from the counts and the box. */
static void sketch_frame(vxt__sketch *s, const double lo[3], const double hi[3]) {
    s->step = INFINITY;
    for (int k = 0; k < 3; k++) {
        s->lo[k] = lo[k];
        s->inv[k] = (s->n[k] - 1) / (hi[k] - lo[k]);
        double h = (hi[k] - lo[k]) / (s->n[k] - 1);
        s->step = h < s->step ? h : s->step;
    }
    s->stride[0] = 1;
    s->stride[1] = s->n[0];
    s->stride[2] = s->n[0] * s->n[1];
}

static vxt__sketch *sketch_new(const uint32_t n[3], const double lo[3], const double hi[3],
                               const vxt_allocator *a) {
    vxt__sketch *s = vxt__calloc(a, 1, sizeof *s);
    if (!s) return NULL;
    memcpy(s->n, n, sizeof s->n);
    size_t count = (size_t)n[0] * n[1] * n[2];
    s->code = vxt__malloc(a, count);
    s->rho = vxt__malloc(a, count * sizeof *s->rho);
    if (!s->code || !s->rho) {
        vxt__sketch_free(s, a);
        return NULL;
    }
    sketch_frame(s, lo, hi);
    return s;
}

void vxt__sketch_free(vxt__sketch *s, const vxt_allocator *a) {
    if (!s) return;
    vxt__free(a, s->code);
    vxt__free(a, s->rho);
    vxt__free(a, s);
}

/* The square-root code keeps relative precision where the density is thin,
 * which is where a share is most sensitive (the chord's faint ends). */
static void decode_codes(vxt__sketch *s) {
    size_t count = (size_t)s->n[0] * s->n[1] * s->n[2];
    for (size_t i = 0; i < count; i++) {
        double c = s->code[i] / 255.0;
        s->rho[i] = (float)(s->scale * c * c);
    }
}

/* ---- baking -------------------------------------------------------------------- */

typedef struct sketch_job {
    const vxt_source *src;
    vxt__sketch *s;
    double lo[3], hi[3];
    double *mean; /* per node */
    uint32_t z0, z1;
} sketch_job;

/* The mean of SUB^3 points over the node's cell, clipped to the box: a
 * grid coarser than the source's voxels then holds their average, not
 * whichever voxel a node happens to hit. */
static double node_mean(const sketch_job *j, const uint32_t ix[3]) {
    double c[SUB][3], sum = 0;
    for (int k = 0; k < 3; k++) {
        double h = (j->hi[k] - j->lo[k]) / (j->s->n[k] - 1), x = j->lo[k] + ix[k] * h;
        for (int i = 0; i < SUB; i++) {
            double v = x + ((i + 0.5) / SUB - 0.5) * h;
            c[i][k] = v < j->lo[k] ? j->lo[k] : v > j->hi[k] ? j->hi[k] : v;
        }
    }
    for (int a = 0; a < SUB; a++)
        for (int b = 0; b < SUB; b++)
            for (int d = 0; d < SUB; d++) {
                double p[3] = {c[d][0], c[b][1], c[a][2]};
                double r = j->src->density(j->src->user, p);
                sum += r > 0 && isfinite(r) ? r : 0;
            }
    return sum / (SUB * SUB * SUB);
}

static void *sketch_slab(void *arg) {
    sketch_job *j = arg;
    const vxt__sketch *s = j->s;
    for (uint32_t z = j->z0; z < j->z1; z++)
        for (uint32_t y = 0; y < s->n[1]; y++)
            for (uint32_t x = 0; x < s->n[0]; x++) {
                uint32_t ix[3] = {x, y, z};
                j->mean[((size_t)z * s->n[1] + y) * s->n[0] + x] = node_mean(j, ix);
            }
    return NULL;
}

/* Slabs of z on up to `threads` threads; the caller takes the first.  Each
 * node is computed alone, so any thread count gives the same bytes. */
static void sketch_sample(const vxt_source *src, vxt__sketch *s, const vxt_texture *t, double *mean,
                          int threads) {
    enum { MAXT = 64 };
    sketch_job jobs[MAXT];
    pthread_t tid[MAXT];
    int started[MAXT] = {0};
    int n = threads < 1 ? 1 : threads > MAXT ? MAXT : threads;
    if ((uint32_t)n > s->n[2]) n = (int)s->n[2];
    for (int i = 0; i < n; i++) {
        jobs[i] = (sketch_job){src,
                               s,
                               {t->lo[0], t->lo[1], t->lo[2]},
                               {t->hi[0], t->hi[1], t->hi[2]},
                               mean,
                               (uint32_t)((uint64_t)s->n[2] * i / n),
                               (uint32_t)((uint64_t)s->n[2] * (i + 1) / n)};
        if (i) started[i] = pthread_create(&tid[i], NULL, sketch_slab, &jobs[i]) == 0;
    }
    sketch_slab(&jobs[0]);
    for (int i = 1; i < n; i++)
        if (started[i])
            pthread_join(tid[i], NULL);
        else
            sketch_slab(&jobs[i]); /* no thread: the caller takes its slab */
}

vxt_result vxt__sketch_bake(const vxt_source *src, vxt_texture *t, int cells, int threads, vxt_diag *diag) {
    uint32_t n[3];
    VXT__FAIL_IF(!vxt__sketch_dims(t->lo, t->hi, cells, n), diag, VXT_ERR_INVALID_ARG,
                 "sketch_cells = %d: expected 1 .. %d", cells, VXT__SKETCH_MAX_NODES - 1);
    if (threads <= 0) {
        long c = sysconf(_SC_NPROCESSORS_ONLN);
        threads = c < 1 ? 1 : c > 64 ? 64 : (int)c;
    }
    vxt__sketch *s = sketch_new(n, t->lo, t->hi, t->ap);
    size_t count = (size_t)n[0] * n[1] * n[2];
    double *mean = s ? vxt__malloc(t->ap, count * sizeof *mean) : NULL;
    if (!mean) {
        vxt__sketch_free(s, t->ap);
        return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for a %u x %u x %u sketch", n[0], n[1], n[2]);
    }
    sketch_sample(src, s, t, mean, threads);
    double top = 0;
    for (size_t i = 0; i < count; i++)
        top = mean[i] > top ? mean[i] : top;
    s->scale = top;
    for (size_t i = 0; i < count; i++)
        s->code[i] = top > 0 ? (uint8_t)lround(255 * sqrt(mean[i] / top)) : 0;
    vxt__free(t->ap, mean);
    decode_codes(s);
    vxt__sketch_free(t->sketch, t->ap);
    t->sketch = s;
    return VXT_OK;
}

/* ---- lookups --------------------------------------------------------------------- */

/* Integral of the piecewise-linear r over [0, u] of one interval of width h. */
static inline double part_of(double r0, double r1, double u, double h) {
    return h * u * (r0 + 0.5 * (r1 - r0) * u);
}

/* The trilinear sketch at node coordinates g, clamped to the grid (NaN to the
 * first node): the walk's inner step and vxt_sketch_density, in float (node
 * units stay below 2^10). */
static inline float sketch_node(const vxt__sketch *s, const float g[3]) {
    size_t off = 0;
    float f[3];
    for (int k = 0; k < 3; k++) {
        float top = (float)(s->n[k] - 1), x = g[k] > 0 ? g[k] : 0; /* NaN: 0 */
        x = x < top ? x : top;
        uint32_t i = (uint32_t)x;
        i = i < s->n[k] - 2 ? i : s->n[k] - 2;
        f[k] = x - (float)i;
        off += (size_t)i * s->stride[k];
    }
    const float *c = s->rho + off;
    size_t sy = s->stride[1], sz = s->stride[2];
    float x00 = c[0] + (c[1] - c[0]) * f[0], x10 = c[sy] + (c[sy + 1] - c[sy]) * f[0];
    float x01 = c[sz] + (c[sz + 1] - c[sz]) * f[0], x11 = c[sz + sy] + (c[sz + sy + 1] - c[sz + sy]) * f[0];
    float y0 = x00 + (x10 - x00) * f[1], y1 = x01 + (x11 - x01) * f[1];
    return y0 + (y1 - y0) * f[2];
}

double vxt_sketch_density(const vxt_texture *t, const double p[3]) {
    if (!t || !t->sketch) return 0;
    const vxt__sketch *s = t->sketch;
    float g[3];
    for (int k = 0; k < 3; k++)
        g[k] = (float)((p[k] - s->lo[k]) * s->inv[k]);
    return sketch_node(s, g);
}

double vxt__sketch_share(const vxt__sketch *s, const double p[3], const double dn[3], double len, double fa,
                         double fb) {
    double steps = ceil(len / s->step);
    /* a chord crosses at most n0 + n1 + n2 cells; the cap only guards NaN and
     * degenerate lengths */
    double most = 2.0 * (s->n[0] + s->n[1] + s->n[2]);
    int n = !(steps >= 1) ? 1 : steps > most ? (int)most : (int)steps;
    float g0[3], dg[3], g[3];
    for (int k = 0; k < 3; k++) {
        g0[k] = (float)((p[k] - s->lo[k]) * s->inv[k]);
        dg[k] = (float)(dn[k] * (len / n) * s->inv[k]);
    }
    /* the samples' sum is the whole chord's integral in units of h; the two
     * partial integrals take the interval each end falls in from its ends */
    double xa = fa * n, xb = fb * n, below_a = 0, below_b = 0;
    int ia = xa < n ? (int)xa : n, ib = xb < n ? (int)xb : n;
    /* the trapezoids up to sample i, in units of h: r_1 + ... + r_i + (r_0 - r_i) / 2 */
    float first = sketch_node(s, g0), r0 = first, sum = 0;
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < 3; k++)
            g[k] = g0[k] + (float)(i + 1) * dg[k];
        float r1 = sketch_node(s, g);
        if (i == ia || i == ib) {
            double at = sum + 0.5 * ((double)first - r0);
            if (i == ia) below_a = at + part_of(r0, r1, xa - i, 1);
            if (i == ib) below_b = at + part_of(r0, r1, xb - i, 1);
        }
        sum += r1;
        r0 = r1;
    }
    double whole = sum + 0.5 * ((double)first - r0);
    if (ia >= n) below_a = whole;
    if (ib >= n) below_b = whole;
    double share = whole > 0 ? (below_b - below_a) / whole : fb - fa;
    return share < 0 ? 0 : share > 1 ? 1 : share;
}

/* ---- the dens block ------------------------------------------------------------- */

void vxt__sketch_put(const vxt__sketch *s, vxt__buf *b) {
    size_t count = (size_t)s->n[0] * s->n[1] * s->n[2];
    uLongf z = compressBound((uLong)count);
    uint8_t *h = vxt__buf_grow(b, VXT__SKETCH_HEAD + (size_t)z);
    if (!h) return;
    for (int k = 0; k < 3; k++)
        vxt__wr32(h + 4 * k, s->n[k]);
    vxt__wr32(h + 12, VXT__SKETCH_CODE_SQRT);
    vxt__wrf64(h + 16, s->scale);
    if (compress2(h + VXT__SKETCH_HEAD, &z, s->code, (uLong)count, 9) != Z_OK) {
        b->failed = 1;
        return;
    }
    b->len -= (size_t)(compressBound((uLong)count) - z);
}

vxt_result vxt__sketch_parse(const uint8_t *p, uint64_t len, const double lo[3], const double hi[3],
                             uint64_t max_bytes, const vxt_allocator *a, vxt__sketch **out, vxt_diag *diag) {
    *out = NULL;
    VXT__FAIL_IF(len < VXT__SKETCH_HEAD + 8, diag, VXT_ERR_CORRUPT,
                 "block dens: length %llu, expected at least %d", (unsigned long long)len,
                 VXT__SKETCH_HEAD + 8);
    uint32_t n[3] = {vxt__rd32(p), vxt__rd32(p + 4), vxt__rd32(p + 8)}, enc = vxt__rd32(p + 12);
    for (int k = 0; k < 3; k++)
        VXT__FAIL_IF(n[k] < VXT__SKETCH_MIN_NODES || n[k] > VXT__SKETCH_MAX_NODES, diag, VXT_ERR_CORRUPT,
                     "dens.nodes[%d] = %u: expected %d .. %d", k, n[k], VXT__SKETCH_MIN_NODES,
                     VXT__SKETCH_MAX_NODES);
    VXT__FAIL_IF(enc != VXT__SKETCH_CODE_SQRT, diag, VXT_ERR_UNSUPPORTED,
                 "dens.encoding = %u: this reader decodes 1 (square-root bytes)", enc);
    double scale = vxt__rdf64(p + 16);
    VXT__FAIL_IF(!(scale >= 0) || !isfinite(scale), diag, VXT_ERR_CORRUPT,
                 "dens.scale = %g: expected a finite density >= 0", scale);
    uint64_t count = (uint64_t)n[0] * n[1] * n[2];
    VXT__FAIL_IF(count * (1 + sizeof(float)) > max_bytes, diag, VXT_ERR_LIMIT,
                 "dens: %u x %u x %u nodes decode past max_decoded_bytes %llu", n[0], n[1], n[2],
                 (unsigned long long)max_bytes);
    vxt__sketch *s = sketch_new(n, lo, hi, a);
    VXT__FAIL_IF(!s, diag, VXT_ERR_NOMEM, "out of memory for a %u x %u x %u sketch", n[0], n[1], n[2]);
    z_stream z;
    memset(&z, 0, sizeof z);
    int rc = inflateInit(&z);
    if (rc == Z_OK) {
        z.next_in = (Bytef *)(p + VXT__SKETCH_HEAD);
        z.avail_in = (uInt)(len - VXT__SKETCH_HEAD);
        z.next_out = s->code;
        z.avail_out = (uInt)count;
        rc = inflate(&z, Z_FINISH);
    }
    int whole = rc == Z_STREAM_END && z.total_out == count && z.avail_in == 0;
    unsigned long got = z.total_out;
    inflateEnd(&z);
    if (!whole) {
        vxt__sketch_free(s, a);
        return vxt__fail(diag, VXT_ERR_INFLATE,
                         "dens: the zlib stream %s (%lu bytes out, %u x %u x %u nodes expected; zlib %d)",
                         rc == Z_STREAM_END ? "has bytes after its end or ends short" : "is damaged", got,
                         n[0], n[1], n[2], rc);
    }
    s->scale = scale;
    decode_codes(s);
    *out = s;
    return VXT_OK;
}
