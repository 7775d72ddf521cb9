/* Codecs 2 and 3: per-face direction tables as quadtrees within an error
 * budget (format-spec 6.2, 6.3; the trees themselves are quadtree.c): a
 * 24-byte header -- quantum, budget, metric -- then one tree per spatial
 * sample, zlib-compressed.  Codec 3 codes the metric's map of tau (opacity,
 * or metric 2's scaled opacity), codec 2 tau itself. */
#include "codec.h"
#include "quadtree.h"
#include "reader.h"

#include <math.h>

/* A quadtree stream's size varies: bound it by the most a tree can hold. */
static vxt_result qt_check(const vxt__codec_entry *e) {
    reader *R = e->R;
    VXT__FORWARD(vxt__codec_check_common(e, 0, 1));
    FAIL_IF(!e->direction_tables || vxt__qt_levels(e->L->na) < 0, VXT_ERR_CORRUPT,
            "INDX[%u].codec = %u: quadtree tables need 2^L + 1 angles, not %u", e->index, e->codec, e->L->na);
    uint64_t most = 24 + e->cells * (40 + 11 * (uint64_t)e->per_cell);
    FAIL_IF(e->raw_size < 24 || e->raw_size > most, VXT_ERR_CORRUPT,
            "INDX[%u].raw_size = %llu: expected 24 .. %llu", e->index, (unsigned long long)e->raw_size,
            (unsigned long long)most);
    return VXT_OK;
}

/* The scratch trees of n x n tables. */
static vxt_result qt_scratch(vxt__qt_scratch *sc, uint32_t *have, uint32_t n, const vxt_allocator *a) {
    if (*have == n) return VXT_OK;
    vxt__qt_scratch_free(sc);
    memset(sc, 0, sizeof *sc);
    *have = 0;
    if (vxt__qt_scratch_init(sc, n, a) != VXT_OK) return VXT_ERR_NOMEM;
    *have = n;
    return VXT_OK;
}

/* The stream header's budget, the same in every chunk of a file. */
static vxt_result qt_header(reader *R, vxt_texture *t, const uint8_t *raw, const vxt_chunk_info *c, size_t ci,
                            double *quantum, uint32_t *metric) {
    double tol = vxt__rdf64(raw + 8);
    *quantum = vxt__rdf64(raw);
    *metric = vxt__rd32(raw + 16);
    FAIL_IF(!(*quantum > 0) || *quantum > 1e30 || !(tol >= 0) || !isfinite(tol) || *metric > VXT_ERROR_SCALES,
            VXT_ERR_CORRUPT, "chunk %zu: quadtree header (quantum %g, max_error %g, metric %u) invalid", ci,
            *quantum, tol, *metric);
    FAIL_IF(c->codec == VXT__CODEC_QT_OPACITY && *metric == VXT_ERROR_TAU, VXT_ERR_CORRUPT,
            "chunk %zu: codec 3 (opacity) with metric 1: expected 0 or 2 (transmittance)", ci);
    if (t->max_error == 0) {
        t->max_error = tol;
        t->error_metric = (vxt_error_metric)*metric;
    } else if (t->max_error != tol || t->error_metric != (vxt_error_metric)*metric) {
        return FAIL(VXT_ERR_CORRUPT, "chunk %zu: quadtree budget differs from the first chunk's", ci);
    }
    return VXT_OK;
}

static vxt_result qt_decode(const vxt__codec_decode *d) {
    reader *R = d->R;
    const vxt_chunk_info *c = d->c;
    const vxt__level *L = &d->t->lv[c->level];
    vxt__qt_scratch *sc = &d->cs->qt;
    FAIL_IF(qt_scratch(sc, &d->cs->qt_n, L->na, R->a) != VXT_OK, VXT_ERR_NOMEM,
            "out of memory for quadtree decoding");
    double quantum;
    uint32_t metric;
    VXT__FORWARD(qt_header(R, d->t, d->cs->raw, c, d->index, &quantum, &metric));
    vxt_error_metric map = c->codec == VXT__CODEC_QT_OPACITY ? (vxt_error_metric)metric : VXT_ERROR_TAU;
    const uint8_t *p = d->cs->raw + 24, *end = d->cs->raw + d->raw_size;
    vxt__qt_chunk_begin(sc);
    for (uint32_t k = 0; k < c->nk; k++)
        for (uint32_t j = 0; j < c->nj; j++) {
            float *out = d->dst + ((size_t)k * d->row_cells + j) * d->per_cell;
            vxt_result r = vxt__qt_decode_cell(&p, end, L->na, quantum, map, sc, out);
            FAIL_IF(r != VXT_OK, r, "chunk %zu (level %u face %u) cell (%u,%u): quadtree stream %s", d->index,
                    c->level, c->face, c->j0 + j, c->k0 + k,
                    r == VXT_ERR_TRUNCATED ? "ends early" : "holds an invalid split flag or value");
            for (size_t s = 0; s < d->per_cell; s++)
                FAIL_IF(!(out[s] >= 0) || !isfinite(out[s]), VXT_ERR_CORRUPT,
                        "chunk %zu (level %u face %u) cell (%u,%u): decoded tau %g: expected finite and >= 0",
                        d->index, c->level, c->face, c->j0 + j, c->k0 + k, (double)out[s]);
        }
    FAIL_IF(p != end, VXT_ERR_CORRUPT, "chunk %zu: %zu bytes after the last quadtree", d->index,
            (size_t)(end - p));
    return VXT_OK;
}

/* Each spatial sample's tree (quadtree.c) after the header; codec 3 unless
 * the budget is in tau. */
static vxt_result qt_encode(const vxt__codec_encode *e, vxt__coded *out, vxt_diag *diag) {
    const vxt_texture *t = e->t;
    const vxt__level *L = &t->lv[e->level];
    size_t per_cell = L->per_cell[e->face];
    VXT__FAIL_IF(qt_scratch(e->qt, e->qt_n, L->na, t->ap) != VXT_OK, diag, VXT_ERR_INVALID_ARG,
                 "quadtree tables need 2^L + 1 angles, not %u", L->na);
    uint8_t *care = vxt__malloc(t->ap, per_cell);
    VXT__FAIL_IF(!care, diag, VXT_ERR_NOMEM, "out of memory coding a quadtree chunk");
    vxt__care_mask(t, (int)e->level, (int)e->face, care);
    vxt__qt_budget bud = {t->error_metric, t->max_error, t->max_error * 1.5, care,
                          t->error_metric != VXT_ERROR_TAU};
    vxt__buf buf = {NULL, 0, 0, t->ap, 0};
    uint8_t head[24];
    vxt__wrf64(head, bud.quantum);
    vxt__wrf64(head + 8, bud.tol);
    vxt__wr32(head + 16, (uint32_t)bud.metric);
    vxt__wr32(head + 20, 0);
    vxt__buf_put(&buf, head, sizeof head);
    vxt__qt_chunk_begin(e->qt);
    out->codec = bud.mapped ? VXT__CODEC_QT_OPACITY : VXT__CODEC_QUADTREE;
    out->filter = VXT__FILTER_NONE;
    vxt_result r = VXT_OK;
    for (uint32_t k = e->k0; k < e->k0 + e->nk && r == VXT_OK; k++)
        for (uint32_t j = e->j0; j < e->j0 + e->nj && r == VXT_OK; j++) {
            const float *src = L->tab[e->face] + ((size_t)k * L->grid[e->face][0] + j) * per_cell;
            r = vxt__qt_encode_cell(src, L->na, &bud, e->qt, &buf, NULL);
            if (r == VXT_ERR_LIMIT)
                r = vxt__fail(diag, r, "max_error %g is too small for optical depths up to %g", t->max_error,
                              (double)src[0]);
            else if (r != VXT_OK)
                r = vxt__fail(diag, r, "quadtree coding failed (face %u cell %u,%u)", e->face, j, k);
        }
    if (r == VXT_OK && buf.failed)
        r = vxt__fail(diag, VXT_ERR_NOMEM, "out of memory coding a quadtree chunk");
    if (r == VXT_OK) {
        out->raw_size = buf.len;
        r = vxt__coded_deflate(t, out, buf.p, 9, diag);
    }
    vxt__free(t->ap, buf.p);
    vxt__free(t->ap, care);
    return r;
}

const vxt__codec vxt__codec_quadtree = {VXT__CODEC_QUADTREE, "quadtree", 1, 0, qt_check,
                                        qt_decode,           qt_encode};
const vxt__codec vxt__codec_qt_opacity = {
    VXT__CODEC_QT_OPACITY, "quadtree, opacity", 1, 0, qt_check, qt_decode, qt_encode};
