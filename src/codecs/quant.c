/* Codec 4 (format-spec 6.4): values quantized to a uniform step within an
 * error budget, predicted from their neighbours in all four table axes (the
 * entry grid of the tile and the exit grid of the run), zlib over the
 * residuals.  Made for face-pair tables: neighbouring entry nodes see nearly
 * the same lines, and so do neighbouring exit nodes, so residuals are small.
 *
 * A transmittance budget codes opacity 1 - exp(-tau) (dense regions, where tau
 * is large but opacity flat at 1, cost nothing); a tau budget codes tau. */
#include "quant.h"
#include "rangecoder.h"
#include "valuemap.h"

#include <math.h>

#define HEAD 24

/* Rounding to the step is off by at most half a step. */
static double quantum_of(double max_error) {
    return 2 * max_error;
}

float vxt__quant_tau(uint64_t k, double quantum, vxt_error_metric m) {
    return (float)vxt__vmap_tau(m, (double)k * quantum, quantum);
}

/* Residuals mod 2^(8w) as zigzag (0, -1, 1, -2, ... -> 0, 1, 2, 3, ...) in
 * byte planes (every word's low byte, then the next byte): small residuals of
 * either sign leave the high planes near zero, which zlib all but drops. */
static uint32_t zigzag(uint32_t r, int w) {
    uint32_t mask = w == 2 ? 0xFFFFu : 0xFFFFFFFFu, sign = (r >> (8 * w - 1)) & 1;
    return ((r << 1) ^ (sign ? mask : 0)) & mask;
}
static uint32_t unzigzag(uint32_t z, int w) {
    uint32_t mask = w == 2 ? 0xFFFFu : 0xFFFFFFFFu;
    return ((z >> 1) ^ (0u - (z & 1))) & mask;
}

/* The cells a cell is predicted from: before it in its tile row (l), column
 * (u) and their corner (d); NULL where the tile has none. */
typedef struct nbrs {
    const uint32_t *l, *u, *d;
} nbrs;

/* Cell c's neighbours in tile order (nj cells a row); cell i sits at
 * k + (i % ring) * per. */
static nbrs nbrs_of(const uint32_t *k, size_t c, size_t nj, size_t per, size_t ring) {
    size_t j = c % nj;
    nbrs n = {NULL, NULL, NULL};
    if (j > 0) n.l = k + ((c - 1) % ring) * per;
    if (c >= nj) n.u = k + ((c - nj) % ring) * per;
    if (j > 0 && c >= nj) n.d = k + ((c - nj - 1) % ring) * per;
    return n;
}

/* Over the entry grid: planar (l + u - d) with predictor bit 1, else the
 * left cell, or the one above at a row start (mod 2^32). */
static inline uint32_t entry_pred(const nbrs *n, size_t s, int pred) {
    if (n->l && n->u && (pred & 2)) return n->l[s] + n->u[s] - n->d[s];
    if (n->l) return n->l[s];
    if (n->u) return n->u[s];
    return 0;
}

/* One step of a cell's plan: which sample of the run comes next and what it
 * is predicted from.  Predictors 0-7 visit the run in storage order (x, y,
 * w: its block position and width); 8 and 9 visit each block coarse to fine
 * (n: 0 a coarsest sample, 1 a copy of src[0], 2 the midpoint of src[0..1], 4
 * the cubic midpoint of src[0..3]). */
typedef struct step {
    uint32_t s, x, y, w, src[4];
    int n;
} step;

/* Over the exit grid in storage order: what the entry prediction missed at
 * the exit neighbours before s in its row (bit 0), its column (bit 2) and
 * their corner, added back -- with bits 0-2 set, the 4D Lorenzo predictor,
 * exact for multilinear tables. */
static inline uint32_t lorenzo(const nbrs *n, const uint32_t *cur, const step *st, int pred) {
    size_t s = st->s, w = st->w;
    uint32_t p = entry_pred(n, s, pred);
    int left = (pred & 1) && st->x > 0, up = (pred & 4) && st->y > 0;
    if (left) p += cur[s - 1] - entry_pred(n, s - 1, pred);
    if (up) p += cur[s - w] - entry_pred(n, s - w, pred);
    if (left && up) p -= cur[s - w - 1] - entry_pred(n, s - w - 1, pred);
    return p;
}

static inline int64_t floor_div(int64_t x, int64_t d) {
    return x >= 0 ? x / d : -((-x + d - 1) / d);
}
static inline int64_t floor_div16(int64_t x) {
    return floor_div(x, 16);
}
/* A difference mod 2^32 read as two's complement, without relying on the
 * implementation-defined conversion. */
static inline int64_t as_signed(uint32_t x) {
    return x >> 31 ? (int64_t)x - 4294967296 : (int64_t)x;
}

/* The interpolation a coarse-to-fine step makes from samples already known. */
static inline uint32_t interp(const uint32_t *v, const step *st) {
    const uint32_t *q = st->src;
    if (st->n == 1) return v[q[0]];
    if (st->n == 2) return (uint32_t)(((int64_t)v[q[0]] + v[q[1]] + 1) >> 1);
    return (uint32_t)floor_div16(-(int64_t)v[q[0]] + 9 * (int64_t)v[q[1]] + 9 * (int64_t)v[q[2]] - v[q[3]] +
                                 8);
}

/* Predictors 8 and 9: the coarsest samples from the entry prediction, the
 * rest by interpolation inside the cell -- the prediction draws on fewer and
 * nearer-exact values than Lorenzo's 15 neighbours, whose rounding noise adds
 * up -- and with 9 the neighbouring entry node's own interpolation surplus at
 * that sample added (the same exit grid: neighbouring lines nearly coincide). */
static inline uint32_t predict(const nbrs *n, const uint32_t *cur, const step *st, int pred) {
    if (pred < 8) return lorenzo(n, cur, st, pred);
    if (st->n == 0) return entry_pred(n, st->s, 2);
    uint32_t p = interp(cur, st);
    if (pred == 10 && n->l && n->u) /* both surpluses, averaged: half the rounding noise of one */
        return p + (uint32_t)floor_div(as_signed(n->l[st->s] - interp(n->l, st)) +
                                           as_signed(n->u[st->s] - interp(n->u, st)) + 1,
                                       2);
    const uint32_t *ref = n->l ? n->l : n->u;
    if (pred >= 9 && ref) p += ref[st->s] - interp(ref, st);
    return p;
}

/* The steps along one axis of a block at stride 2h: samples at odd multiples
 * of h between known ones, cubic where four neighbours exist. */
static void interp_step(step *st, uint32_t s, uint32_t at, uint32_t len, uint32_t h, uint32_t stride) {
    st->s = s;
    if (at + h >= len) {
        st->n = 1;
        st->src[0] = s - h * stride;
    } else if (at >= 3 * h && at + 3 * h < len) {
        st->n = 4;
        st->src[0] = s - 3 * h * stride;
        st->src[1] = s - h * stride;
        st->src[2] = s + h * stride;
        st->src[3] = s + 3 * h * stride;
    } else {
        st->n = 2;
        st->src[0] = s - h * stride;
        st->src[1] = s + h * stride;
    }
}

/* A cell's visiting order for predictor `pred` over run layout `lay`; plan
 * holds per_cell steps. */
static void make_plan(const vxt__run_layout *lay, int pred, step *plan) {
    size_t i = 0;
    for (int bi = 0; bi < lay->count; bi++) {
        uint32_t w = lay->b[bi].w, hgt = lay->b[bi].h;
        size_t off = lay->b[bi].off;
        if (pred < 8) {
            for (uint32_t y = 0; y < hgt; y++)
                for (uint32_t x = 0; x < w; x++)
                    plan[i++] = (step){(uint32_t)(off + (size_t)y * w + x), x, y, w, {0, 0, 0, 0}, 0};
            continue;
        }
        uint32_t S = 1;
        while (S < w - 1 || S < hgt - 1)
            S <<= 1;
        for (uint32_t y = 0; y < hgt; y += S)
            for (uint32_t x = 0; x < w; x += S)
                plan[i++] = (step){(uint32_t)(off + (size_t)y * w + x), x, y, w, {0, 0, 0, 0}, 0};
        for (uint32_t s2 = S; s2 >= 2; s2 >>= 1) {
            uint32_t h = s2 / 2;
            for (uint32_t y = 0; y < hgt; y += s2) /* along x, on the rows known so far */
                for (uint32_t x = h; x < w; x += s2)
                    interp_step(&plan[i++], (uint32_t)(off + (size_t)y * w + x), x, w, h, 1);
            for (uint32_t y = h; y < hgt; y += s2) /* along y, every column known now */
                for (uint32_t x = 0; x < w; x += h)
                    interp_step(&plan[i++], (uint32_t)(off + (size_t)y * w + x), y, hgt, h, w);
        }
    }
}

/* Predictors 11-16 (format-spec 6.4): the tile's four axes at once -- exit
 * x and y, entry j and k -- coarse to fine, each sample interpolated along one
 * axis from samples already known on it.  Predictors 8-10 interpolate over
 * the exit grid only and carry a neighbouring entry node's surplus, whose
 * rounding noise the prediction inherits; here every level of every axis
 * draws on two or four values.  One traversal codes and decodes. */
typedef struct hcoder {
    vxt__rc_enc *enc; /* NULL when decoding */
    vxt__rc_dec *dec;
    vxt__rc_model *m;
    uint32_t *k;  /* the tile's values: cell c's run at c * per */
    uint8_t *len; /* their residuals' bit lengths */
    uint32_t mask;
    int w, before, bad;
} hcoder;

typedef struct hblock {
    size_t base, str[4]; /* strides of x, y (exit), j, k (entry) */
    uint32_t d[4];
} hblock;

static inline void hier_code(hcoder *h, size_t i, uint32_t pred, int e_nbr) {
    int ctx = vxt__rc_ctx(h->before, e_nbr);
    uint32_t z;
    if (h->enc) {
        z = zigzag((h->k[i] - pred) & h->mask, h->w);
        vxt__rc_put(h->enc, h->m, ctx, z);
    } else {
        int64_t v = vxt__rc_get(h->dec, h->m, ctx);
        if (v < 0 || v > h->mask || h->dec->over) {
            h->bad = 1;
            v = 0;
        }
        z = (uint32_t)v;
        h->k[i] = (unzigzag(z, h->w) + pred) & h->mask;
    }
    h->before = h->len[i] = (uint8_t)vxt__bitlen(z);
}

/* The coarsest lattice: 4D Lorenzo over the neighbours S before on each axis. */
static uint32_t hier_lorenzo(const uint32_t *k, size_t i, const uint32_t c[4], uint32_t S,
                             const size_t str[4]) {
    uint32_t p = 0;
    for (int m = 1; m < 16; m++) {
        size_t at = i;
        int terms = 0, ok = 1;
        for (int x = 0; x < 4; x++)
            if (m >> x & 1) {
                ok &= c[x] >= S;
                at -= ok ? S * str[x] : 0;
                terms++;
            }
        if (ok) p += terms & 1 ? k[at] : 0u - k[at];
    }
    return p;
}

/* Along axis a at coordinate x (an odd multiple of h), as predictors 8/9
 * interpolate: cubic from +-h and +-3h, the mean of +-h, or a copy of -h. */
static uint32_t hier_interp(const uint32_t *k, size_t i, size_t s, uint32_t x, uint32_t len, uint32_t h,
                            int cubic) {
    if (x + h >= len) return k[i - h * s];
    if (cubic && x >= 3 * h && x + 3 * h < len)
        return (uint32_t)floor_div16(-(int64_t)k[i - 3 * h * s] + 9 * (int64_t)k[i - h * s] +
                                     9 * (int64_t)k[i + h * s] - k[i + 3 * h * s] + 8);
    return (uint32_t)(((int64_t)k[i - h * s] + k[i + h * s] + 1) >> 1);
}

/* Predictors 13-16: what the interpolation along a missed at the lattice
 * neighbours before i on the other axes (coded already), their mean -- whole
 * (15, 16) or half (13, 14), rounded.  The neighbouring lines' detail, as
 * predictor 10 carries it over the entry grid; a mean of up to three damps
 * its rounding noise, and half of it more (coarse budgets). */
static uint32_t hier_surplus(const uint32_t *k, const hblock *b, size_t i, const uint32_t c[4],
                             const uint32_t stp[4], int a, uint32_t h, int cubic, int surplus) {
    int64_t sum = 0, cnt = 0;
    for (int x = 0; x < 4 && surplus; x++)
        if (x != a && c[x] >= stp[x]) {
            size_t at = i - stp[x] * b->str[x];
            sum += as_signed(k[at] - hier_interp(k, at, b->str[a], c[a], b->d[a], h, cubic));
            cnt++;
        }
    if (!cnt) return 0;
    return (uint32_t)(surplus == 2 ? floor_div(2 * sum + cnt, 2 * cnt) : floor_div(sum + cnt, 2 * cnt));
}

/* One pass: the lattice from st0 by stp on each axis; a < 0 is the coarsest
 * (step S), else the samples refined along axis a at half-step h. */
static void hier_pass(hcoder *hc, const hblock *b, const uint32_t st0[4], const uint32_t stp[4], int a,
                      uint32_t h, int cubic, int surplus) {
    uint32_t c[4];
    const size_t *str = b->str;
    for (c[3] = st0[3]; c[3] < b->d[3]; c[3] += stp[3])
        for (c[2] = st0[2]; c[2] < b->d[2]; c[2] += stp[2])
            for (c[1] = st0[1]; c[1] < b->d[1]; c[1] += stp[1])
                for (c[0] = st0[0]; c[0] < b->d[0]; c[0] += stp[0]) {
                    size_t i = b->base + c[0] * str[0] + c[1] * str[1] + c[2] * str[2] + c[3] * str[3];
                    int e = 0;
                    for (int x = 0; x < 4; x++) /* the lattice neighbours before it, coded already */
                        if (x != a && c[x] >= stp[x] && hc->len[i - stp[x] * str[x]] > e)
                            e = hc->len[i - stp[x] * str[x]];
                    uint32_t pred;
                    if (a < 0) {
                        pred = hier_lorenzo(hc->k, i, c, stp[0], str);
                    } else {
                        if (c[a] >= 3 * h && hc->len[i - 2 * h * str[a]] > e) e = hc->len[i - 2 * h * str[a]];
                        pred = hier_interp(hc->k, i, str[a], c[a], b->d[a], h, cubic) +
                               hier_surplus(hc->k, b, i, c, stp, a, h, cubic, surplus);
                    }
                    hier_code(hc, i, pred, e);
                    if (hc->bad) return;
                }
}

/* Every block of the tile's runs (one per exit face), coarse to fine; at
 * each level x, then y, then j, then k.  Odd predictors (11, 13, 15)
 * interpolate the entry axes linearly (the Disney cloud: its voxels are finer
 * than the entry grid, and a cubic there rings), even ones cubically. */
static void hier_tile(hcoder *hc, size_t nj, size_t nk, size_t per, const vxt__run_layout *lay, int pred) {
    int cubic_entry = (pred - 11) & 1, surplus = (pred - 11) >> 1;
    for (int bi = 0; bi < lay->count && !hc->bad; bi++) {
        uint32_t w = lay->b[bi].w, hgt = lay->b[bi].h;
        hblock b = {lay->b[bi].off, {1, w, per, nj * per}, {w, hgt, (uint32_t)nj, (uint32_t)nk}};
        uint32_t most = 0, S = 1;
        for (int x = 0; x < 4; x++)
            if (b.d[x] > most) most = b.d[x];
        while (S + 1 < most)
            S <<= 1;
        const uint32_t zero[4] = {0, 0, 0, 0}, coarse[4] = {S, S, S, S};
        hier_pass(hc, &b, zero, coarse, -1, 0, 0, 0);
        for (uint32_t s2 = S; s2 >= 2 && !hc->bad; s2 >>= 1)
            for (int a = 0; a < 4 && !hc->bad; a++) {
                uint32_t st0[4], stp[4];
                for (int x = 0; x < 4; x++) {
                    st0[x] = x == a ? s2 / 2 : 0;
                    stp[x] = x == a ? s2 : x < a ? s2 / 2 : s2;
                }
                hier_pass(hc, &b, st0, stp, a, s2 / 2, a < 2 || cubic_entry, surplus);
            }
    }
}

/* The residual lengths of the spatial samples before c in its tile row (el)
 * and column (eu), NULL where there are none; lengths of cell i sit at
 * e + (i % ring) * per. */
static void length_nbrs(const uint8_t *e, size_t c, size_t nj, size_t per, size_t ring, const uint8_t **el,
                        const uint8_t **eu) {
    *el = c % nj ? e + ((c - 1) % ring) * per : NULL;
    *eu = c >= nj ? e + ((c - nj) % ring) * per : NULL;
}

/* The context's second half: the larger residual length of the two
 * neighbouring spatial samples at this plan position. */
static inline int nbr_len(const uint8_t *el, const uint8_t *eu, size_t i) {
    int a = el ? el[i] : 0, b = eu ? eu[i] : 0;
    return a > b ? a : b;
}

/* K = round(v / q) for every value of the tile (v opacity or tau); *most the
 * largest. */
static vxt_result quantize(const vxt__codec_job *job, double q, uint32_t *k, uint32_t *most, vxt_diag *diag) {
    size_t per = job->per_cell;
    *most = 0;
    for (size_t c = 0; c < job->cells; c++) {
        const float *src = job->cell(job->user, c);
        for (size_t s = 0; s < per; s++) {
            double v = vxt__vmap_code(job->metric, (double)src[s]);
            double x = floor(v / q + 0.5);
            if (!(x >= 0) || x > 4294967295.0)
                return vxt__fail(diag, VXT_ERR_LIMIT, "max_error %g is too small for optical depths up to %g",
                                 job->max_error, (double)src[s]);
            k[c * per + s] = (uint32_t)x;
            if (k[c * per + s] > *most) *most = k[c * per + s];
        }
    }
    return VXT_OK;
}

/* Predictors 0-10: cell by cell, each along its plan. */
static int plan_encode(const vxt__codec_job *job, const uint32_t *k, uint32_t mask, int w, vxt__rc_enc *rc,
                       vxt__rc_model *m) {
    size_t per = job->per_cell, ering = job->nj + 1;
    step *plan = vxt__malloc(job->a, (per ? per : 1) * sizeof *plan);
    uint8_t *elen =
        vxt__calloc(job->a, (per ? per : 1) * ering, 1); /* residual lengths of the cells before */
    if (plan && elen) {
        make_plan(job->layout, job->predictor, plan);
        for (size_t c = 0; c < job->cells; c++) {
            const uint32_t *cur = k + c * per;
            nbrs nb = nbrs_of(k, c, job->nj, per, job->cells);
            int before = 0;
            uint8_t *ec = elen + (c % ering) * per;
            const uint8_t *el, *eu;
            length_nbrs(elen, c, job->nj, per, ering, &el, &eu);
            for (size_t i = 0; i < per; i++) {
                uint32_t z = zigzag((cur[plan[i].s] - predict(&nb, cur, &plan[i], job->predictor)) & mask, w);
                vxt__rc_put(rc, m, vxt__rc_ctx(before, nbr_len(el, eu, i)), z);
                before = ec[i] = (uint8_t)vxt__bitlen(z);
            }
        }
    }
    int ok = plan && elen;
    vxt__free(job->a, plan);
    vxt__free(job->a, elen);
    return ok;
}

/* Predictors 11-16: the tile's four axes. */
static int hier_encode(const vxt__codec_job *job, uint32_t *k, uint32_t mask, int w, vxt__rc_enc *rc,
                       vxt__rc_model *m) {
    size_t n = job->cells * job->per_cell;
    uint8_t *len = vxt__malloc(job->a, n ? n : 1);
    hcoder hc = {rc, NULL, m, k, len, mask, w, 0, 0};
    if (len) hier_tile(&hc, job->nj, job->cells / job->nj, job->per_cell, job->layout, job->predictor);
    vxt__free(job->a, len);
    return len != NULL;
}

vxt_result vxt__quant_encode(const vxt__codec_job *job, vxt__buf *out, vxt_diag *diag) {
    size_t n = job->cells * job->per_cell;
    double q = quantum_of(job->max_error);
    uint32_t *k = vxt__malloc(job->a, (n ? n : 1) * sizeof *k), most = 0;
    vxt__rc_model *m = vxt__malloc(job->a, sizeof *m);
    uint8_t *p = vxt__buf_grow(out, HEAD);
    vxt_result r = k && m && p ? quantize(job, q, k, &most, diag)
                               : vxt__fail(diag, VXT_ERR_NOMEM, "out of memory coding a chunk");
    if (r == VXT_OK) {
        int w = most < 65536 ? 2 : 4;
        uint32_t mask = w == 2 ? 0xFFFFu : 0xFFFFFFFFu;
        vxt__wrf64(p, q);
        vxt__wrf64(p + 8, job->max_error);
        vxt__wr32(p + 16, (uint32_t)job->metric);
        p[20] = (uint8_t)w;
        p[21] = (uint8_t)job->predictor;
        p[22] = 1; /* range-coded: codec 5 */
        p[23] = 0;
        vxt__rc_enc rc;
        memset(&rc, 0, sizeof rc);
        vxt__rc_enc_init(&rc, out);
        vxt__rc_model_init(m);
        int ok = job->predictor >= 11 ? hier_encode(job, k, mask, w, &rc, m)
                                      : plan_encode(job, k, mask, w, &rc, m);
        vxt__rc_enc_flush(&rc);
        if (!ok || out->failed) r = vxt__fail(diag, VXT_ERR_NOMEM, "out of memory coding a chunk");
    }
    vxt__free(job->a, k);
    vxt__free(job->a, m);
    return r;
}

vxt_result vxt__quant_header(const uint8_t *raw, size_t n, size_t values, vxt__quant_head *h) {
    if (n < HEAD) return VXT_ERR_TRUNCATED;
    h->quantum = vxt__rdf64(raw);
    h->max_error = vxt__rdf64(raw + 8);
    h->metric = vxt__rd32(raw + 16);
    h->word = raw[20];
    h->predictor = raw[21];
    h->entropy = raw[22];
    if (!(h->quantum > 0) || h->quantum > 1e30 || !(h->max_error >= 0) || !isfinite(h->max_error) ||
        h->metric > VXT_ERROR_SCALES || (h->word != 2 && h->word != 4) ||
        h->predictor > VXT__QUANT_PREDICTOR_MAX || h->entropy > 1 || (h->predictor > 9 && !h->entropy) ||
        raw[23])
        return VXT_ERR_CORRUPT;
    if (!h->entropy && n != HEAD + values * (size_t)h->word) return VXT_ERR_CORRUPT;
    return VXT_OK;
}

size_t vxt__quant_scratch_words(const vxt__quant_head *h, size_t nj, size_t nk, size_t per) {
    return (h->predictor >= 11 ? nj * nk : nj + 2) * per;
}

/* Predictors 11-16: the whole tile, then its values. */
static vxt_result hier_decode(vxt__rc_dec *rc, vxt__rc_model *m, const vxt__quant_head *h,
                              const vxt__tile_out *o, const vxt__run_layout *lay, uint32_t *k,
                              const vxt_allocator *a) {
    size_t per = o->per_cell, n = (size_t)o->nj * o->nk * per;
    uint8_t *len = vxt__malloc(a, n ? n : 1);
    if (!len) return VXT_ERR_NOMEM;
    hcoder hc = {NULL, rc, m, k, len, h->word == 2 ? 0xFFFFu : 0xFFFFFFFFu, h->word, 0, 0};
    hier_tile(&hc, o->nj, o->nk, per, lay, h->predictor);
    vxt__free(a, len);
    if (hc.bad) return VXT_ERR_CORRUPT;
    for (size_t c = 0; c < (size_t)o->nj * o->nk; c++) {
        float *dst = o->dst + ((c / o->nj) * o->row_cells + c % o->nj) * per;
        for (size_t s = 0; s < per; s++)
            dst[s] = vxt__quant_tau(k[c * per + s], h->quantum, (vxt_error_metric)h->metric);
    }
    return VXT_OK;
}

/* Predictors 0-10, range-coded (rc) or byte planes (rc NULL): cell by cell
 * along its plan, through a ring of nj + 2 cells. */
static vxt_result plan_decode(const uint8_t *planes, vxt__rc_dec *rc, vxt__rc_model *m,
                              const vxt__quant_head *h, const vxt__tile_out *o, const vxt__run_layout *lay,
                              uint32_t *scratch, const vxt_allocator *a) {
    int w = h->word;
    uint32_t mask = w == 2 ? 0xFFFFu : 0xFFFFFFFFu;
    size_t per = o->per_cell, cells = (size_t)o->nj * o->nk, n = cells * per, ring = (size_t)o->nj + 2;
    size_t ering = (size_t)o->nj + 1;
    step *plan = vxt__malloc(a, (per ? per : 1) * sizeof *plan);
    uint8_t *elen = rc ? vxt__calloc(a, (per ? per : 1) * ering, 1) : NULL;
    vxt_result r = plan && (!rc || elen) ? VXT_OK : VXT_ERR_NOMEM;
    if (r == VXT_OK) make_plan(lay, h->predictor, plan);
    for (size_t c = 0; c < cells && r == VXT_OK; c++) {
        uint32_t *cur = scratch + (c % ring) * per;
        nbrs nb = nbrs_of(scratch, c, o->nj, per, ring);
        float *dst = o->dst + ((c / o->nj) * o->row_cells + c % o->nj) * per;
        int before = 0;
        uint8_t *ec = rc ? elen + (c % ering) * per : NULL;
        const uint8_t *el = NULL, *eu = NULL;
        if (rc) length_nbrs(elen, c, o->nj, per, ering, &el, &eu);
        for (size_t i = 0; i < per && r == VXT_OK; i++) {
            uint32_t z = 0, s = plan[i].s;
            if (rc) {
                int64_t v = vxt__rc_get(rc, m, vxt__rc_ctx(before, nbr_len(el, eu, i)));
                r = v < 0 || v > mask || rc->over ? VXT_ERR_CORRUPT : VXT_OK;
                z = (uint32_t)(r == VXT_OK ? v : 0);
                before = ec[i] = (uint8_t)vxt__bitlen(z);
            } else {
                for (int b = 0; b < w; b++)
                    z |= (uint32_t)planes[(size_t)b * n + c * per + i] << (8 * b);
            }
            cur[s] = (unzigzag(z, w) + predict(&nb, cur, &plan[i], h->predictor)) & mask;
            dst[s] = vxt__quant_tau(cur[s], h->quantum, (vxt_error_metric)h->metric);
        }
    }
    vxt__free(a, plan);
    vxt__free(a, elen);
    return r;
}

vxt_result vxt__quant_decode(const uint8_t *raw, size_t raw_n, const vxt__quant_head *h,
                             const vxt__tile_out *o, const vxt__run_layout *lay, uint32_t *scratch,
                             const vxt_allocator *a) {
    if (h->entropy != 1) return plan_decode(raw + HEAD, NULL, NULL, h, o, lay, scratch, a);
    vxt__rc_model *m = vxt__malloc(a, sizeof *m);
    if (!m) return VXT_ERR_NOMEM;
    vxt__rc_dec rc;
    memset(&rc, 0, sizeof rc);
    vxt__rc_dec_init(&rc, raw + HEAD, raw + raw_n);
    vxt__rc_model_init(m);
    vxt_result r = h->predictor >= 11 ? hier_decode(&rc, m, h, o, lay, scratch, a)
                                      : plan_decode(NULL, &rc, m, h, o, lay, scratch, a);
    /* a decoder reads exactly the bytes the encoder wrote: a stream it
     * exhausted early, or one with more after it, is damaged */
    if (r == VXT_OK && (rc.over != 0 || rc.p != rc.end)) r = VXT_ERR_CORRUPT;
    vxt__free(a, m);
    return r;
}
