/* Codec 4 (format-spec 6.4): values quantized to a uniform step within an
 * error budget, predicted from their neighbours in all four table axes (the
 * entry grid of the tile and the exit grid of the run), zlib over the
 * residuals.  Made for face-pair tables: neighbouring entry nodes see nearly
 * the same lines, and so do neighbouring exit nodes, so residuals are small.
 *
 * A transmittance budget codes opacity 1 - exp(-tau) (dense regions, where tau
 * is large but opacity flat at 1, cost nothing); a tau budget codes tau. */
#include "codec.h"

#include <math.h>

#define HEAD 24

/* Rounding to the step is off by at most half a step. */
static double quantum_of(double max_error) {
    return 2 * max_error;
}

float vxt__quant_tau(uint64_t k, double quantum, int opacity) {
    double v = (double)k * quantum;
    if (!opacity) return (float)v;
    double T = 1 - v, floor = quantum / 4; /* as codec 3: never an infinite tau */
    return (float)-log(T > floor ? T : floor);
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

/* Over the exit grid: what the entry prediction missed at the exit
 * neighbours before s in its row (bit 0), its column (bit 2) and their
 * corner, added back -- with bits 0-2 set, the 4D Lorenzo predictor, exact
 * for multilinear tables. */
static inline uint32_t predict(const nbrs *n, const uint32_t *cur, size_t s, uint32_t x, uint32_t y, size_t w,
                               int pred) {
    uint32_t p = entry_pred(n, s, pred);
    int left = (pred & 1) && x > 0, up = (pred & 4) && y > 0;
    if (left) p += cur[s - 1] - entry_pred(n, s - 1, pred);
    if (up) p += cur[s - w] - entry_pred(n, s - w, pred);
    if (left && up) p -= cur[s - w - 1] - entry_pred(n, s - w - 1, pred);
    return p;
}

/* Visit every sample of one cell's run, block by block, in storage order. */
#define FOR_RUN(lay, s, x, y, wb)                                                                            \
    for (int bi_ = 0; bi_ < (lay)->count; bi_++)                                                             \
        for (uint32_t y = 0, wb = (lay)->b[bi_].w; y < (lay)->b[bi_].h; y++)                                 \
            for (uint32_t x = 0; x < wb; x++)                                                                \
                for (size_t s = (lay)->b[bi_].off + (size_t)y * wb + x, once_ = 1; once_; once_ = 0)

vxt_result vxt__quant_encode(const vxt__codec_job *job, vxt__buf *out, vxt_diag *diag) {
    size_t cells = job->cells, per = job->per_cell, n = cells * per;
    double q = quantum_of(job->max_error);
    int opacity = job->metric == VXT_ERROR_TRANSMITTANCE;
    uint32_t *k = vxt__malloc(job->a, (n ? n : 1) * sizeof *k), most = 0;
    if (!k) return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory coding a chunk");
    for (size_t c = 0; c < cells; c++) {
        const float *src = job->cell(job->user, c);
        for (size_t s = 0; s < per; s++) {
            double v = opacity ? 1 - exp(-(double)src[s]) : (double)src[s];
            double x = floor(v / q + 0.5);
            if (!(x >= 0) || x > 4294967295.0) {
                vxt__free(job->a, k);
                return vxt__fail(diag, VXT_ERR_LIMIT, "max_error %g is too small for optical depths up to %g",
                                 job->max_error, (double)src[s]);
            }
            k[c * per + s] = (uint32_t)x;
            if (k[c * per + s] > most) most = k[c * per + s];
        }
    }
    int w = most < 65536 ? 2 : 4;
    uint32_t mask = w == 2 ? 0xFFFFu : 0xFFFFFFFFu;
    uint8_t *p = vxt__buf_grow(out, HEAD + n * (size_t)w);
    if (!p) {
        vxt__free(job->a, k);
        return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory coding a chunk");
    }
    vxt__wrf64(p, q);
    vxt__wrf64(p + 8, job->max_error);
    vxt__wr32(p + 16, (uint32_t)job->metric);
    p[20] = (uint8_t)w;
    p[21] = (uint8_t)job->predictor;
    uint8_t *planes = p + HEAD;
    for (size_t c = 0; c < cells; c++) {
        const uint32_t *cur = k + c * per;
        nbrs nb = nbrs_of(k, c, job->nj, per, cells);
        FOR_RUN(job->layout, s, x, y, wb) {
            uint32_t z = zigzag((cur[s] - predict(&nb, cur, s, x, y, wb, job->predictor)) & mask, w);
            for (int b = 0; b < w; b++)
                planes[(size_t)b * n + c * per + s] = (uint8_t)(z >> (8 * b));
        }
    }
    vxt__free(job->a, k);
    return VXT_OK;
}

vxt_result vxt__quant_header(const uint8_t *raw, size_t n, size_t values, vxt__quant_head *h) {
    if (n < HEAD) return VXT_ERR_TRUNCATED;
    h->quantum = vxt__rdf64(raw);
    h->max_error = vxt__rdf64(raw + 8);
    h->metric = vxt__rd32(raw + 16);
    h->word = raw[20];
    h->predictor = raw[21];
    if (!(h->quantum > 0) || h->quantum > 1e30 || !(h->max_error >= 0) || !isfinite(h->max_error) ||
        h->metric > VXT_ERROR_TAU || (h->word != 2 && h->word != 4) || h->predictor > 7 || raw[22] || raw[23])
        return VXT_ERR_CORRUPT;
    if (n != HEAD + values * (size_t)h->word) return VXT_ERR_CORRUPT;
    return VXT_OK;
}

void vxt__quant_decode(const uint8_t *raw, const vxt__quant_head *h, const vxt__tile_out *o,
                       const vxt__run_layout *lay, uint32_t *scratch) {
    int w = h->word, opacity = h->metric == VXT_ERROR_TRANSMITTANCE;
    uint32_t mask = w == 2 ? 0xFFFFu : 0xFFFFFFFFu;
    const uint8_t *planes = raw + HEAD;
    size_t per = o->per_cell, cells = (size_t)o->nj * o->nk, n = cells * per, ring = (size_t)o->nj + 2;
    for (size_t c = 0; c < cells; c++) {
        uint32_t *cur = scratch + (c % ring) * per;
        nbrs nb = nbrs_of(scratch, c, o->nj, per, ring);
        float *dst = o->dst + ((c / o->nj) * o->row_cells + c % o->nj) * per;
        FOR_RUN(lay, s, x, y, wb) {
            uint32_t z = 0;
            for (int b = 0; b < w; b++)
                z |= (uint32_t)planes[(size_t)b * n + c * per + s] << (8 * b);
            cur[s] = (unzigzag(z, w) + predict(&nb, cur, s, x, y, wb, h->predictor)) & mask;
            dst[s] = vxt__quant_tau(cur[s], h->quantum, opacity);
        }
    }
}

void vxt__run_layout_of(const vxt_texture *t, int l, int f, vxt__run_layout *lay) {
    const vxt__level *L = &t->lv[l];
    lay->count = 0;
    if (t->param != VXT_PARAM_PAIRS) {
        lay->b[0].off = 0;
        lay->b[0].w = L->na;
        lay->b[0].h = L->nb;
        lay->count = 1;
        return;
    }
    for (int g = f + 1; g < VXT_FACES; g++) {
        lay->b[lay->count].off = L->exit_off[f][g];
        lay->b[lay->count].w = L->grid[g][0];
        lay->b[lay->count].h = L->grid[g][1];
        lay->count++;
    }
}
