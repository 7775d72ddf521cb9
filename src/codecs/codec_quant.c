/* Codecs 4 and 5: a tile's values quantized within an error budget and
 * predicted over all four table axes (format-spec 6.4), as zlib'd byte planes
 * (4, read only) or range-coded (5); the stream itself is quant.c.  Chunks
 * code independently, so the writer codes them on all cores. */
#include "codec.h"
#include "quant.h"
#include "reader.h"

#include <math.h>

static vxt_result quant_check(const vxt__codec_entry *e) {
    reader *R = e->R;
    VXT__FORWARD(vxt__codec_check_common(e, 0, 1));
    uint64_t values = e->cells * e->per_cell, rsize = e->raw_size;
    if (e->codec == VXT__CODEC_QUANT_RC) {
        /* a range-coded value costs at most 33 length bits and 31 more: 8 bytes */
        FAIL_IF(rsize < 24 + 5 || rsize > 24 + 5 + 8 * values, VXT_ERR_CORRUPT,
                "INDX[%u].raw_size = %llu: codec 5 needs 29 .. %llu", e->index, (unsigned long long)rsize,
                (unsigned long long)(29 + 8 * values));
        return VXT_OK;
    }
    FAIL_IF(rsize != 24 + 2 * values && rsize != 24 + 4 * values, VXT_ERR_CORRUPT,
            "INDX[%u].raw_size = %llu: codec 4 needs 24 + %llu x 2 or x 4", e->index,
            (unsigned long long)rsize, (unsigned long long)values);
    return VXT_OK;
}

static vxt_result quant_decode(const vxt__codec_decode *d) {
    reader *R = d->R;
    const vxt_chunk_info *c = d->c;
    vxt__chunk_scratch *cs = d->cs;
    vxt__quant_head h;
    vxt_result r = vxt__quant_header(cs->raw, d->raw_size, (size_t)c->nj * c->nk * d->per_cell, &h);
    FAIL_IF(r != VXT_OK || h.entropy != (c->codec == VXT__CODEC_QUANT_RC), VXT_ERR_CORRUPT,
            "chunk %zu (level %u face %u): codec %u header (quantum, max_error, metric, word size, "
            "predictor, entropy coder) invalid or raw_size %zu does not fit it",
            d->index, c->level, c->face, c->codec, d->raw_size);
    vxt_texture *t = d->t;
    if (t->max_error == 0) {
        t->max_error = h.max_error;
        t->error_metric = (vxt_error_metric)h.metric;
    } else if (t->max_error != h.max_error || t->error_metric != (vxt_error_metric)h.metric) {
        return FAIL(VXT_ERR_CORRUPT, "chunk %zu: codec 4 budget differs from the first chunk's", d->index);
    }
    size_t need = vxt__quant_scratch_words(&h, c->nj, c->nk, d->per_cell);
    if (need > cs->quant_cap) {
        uint32_t *n = vxt__realloc(R->a, cs->quant, need * sizeof *n);
        FAIL_IF(!n, VXT_ERR_NOMEM, "out of memory for chunk %zu", d->index);
        cs->quant = n;
        cs->quant_cap = need;
    }
    vxt__tile_out o = {d->dst, d->row_cells, d->per_cell, c->nj, c->nk};
    r = vxt__quant_decode(cs->raw, d->raw_size, &h, &o, &t->lv[c->level].runs[c->face], cs->quant, R->a);
    FAIL_IF(r == VXT_ERR_CORRUPT, r,
            "chunk %zu (level %u face %u): range-coded stream ends early, runs on or holds an "
            "impossible value",
            d->index, c->level, c->face);
    FAIL_IF(r != VXT_OK, r, "out of memory decoding chunk %zu", d->index);
    /* section 6's rule for every decoded sample: a quantum of 4 or more under
     * metric 0 or 2 floors T above 1 (tau < 0), and K q past binary32 is infinite */
    for (uint32_t k = 0; k < c->nk; k++)
        for (uint32_t j = 0; j < c->nj; j++) {
            const float *v = d->dst + ((size_t)k * d->row_cells + j) * d->per_cell;
            for (size_t s = 0; s < d->per_cell; s++)
                FAIL_IF(!(v[s] >= 0) || !isfinite(v[s]), VXT_ERR_CORRUPT,
                        "chunk %zu (level %u face %u) cell (%u,%u): decoded tau %g (quantum %g, metric %u): "
                        "expected finite and >= 0",
                        d->index, c->level, c->face, c->j0 + j, c->k0 + k, (double)v[s], h.quantum, h.metric);
        }
    return VXT_OK;
}

typedef struct tile_src {
    const vxt__level *L;
    const vxt__codec_encode *e;
} tile_src;

static const float *tile_cell(void *user, size_t i) {
    const tile_src *ts = user;
    const vxt__codec_encode *e = ts->e;
    uint32_t j = e->j0 + (uint32_t)(i % e->nj), k = e->k0 + (uint32_t)(i / e->nj);
    return ts->L->tab[e->face] + ((size_t)k * ts->L->grid[e->face][0] + j) * ts->L->per_cell[e->face];
}

/* The codec 5 stream of one predictor (stored as is: it is its own entropy
 * coder), with its CRC. */
static vxt_result quant_try(const vxt_texture *t, vxt__coded *out, vxt__codec_job *job, int predictor,
                            vxt_diag *diag) {
    vxt__buf buf = {NULL, 0, 0, t->ap, 0};
    job->predictor = predictor;
    vxt_result r = vxt__quant_encode(job, &buf, diag);
    if (r != VXT_OK) {
        vxt__free(t->ap, buf.p);
        return r;
    }
    out->data = buf.p;
    out->raw_size = buf.len;
    vxt__coded_seal(out);
    return VXT_OK;
}

/* The residuals of codec 4's predictors range-coded; the encoder keeps
 * whichever predictor codes smallest.  Measured (demo cloud n = 20,
 * E = 0.001 / Disney cloud n = 32, E = 0.005): codec 4 with its best predictor
 * 946 544 / 2 147 074 bytes, codec 5 713 582 / 1 736 100; predictor 9 (coarse
 * to fine) wins on smooth media, 3 (entry planar, exit rows) where the node
 * grid does not resolve the voxels; 10-16 (version 1.4) are smaller again
 * (format-spec 6.4).  libvxt writes no codec 4 any more (its readers still
 * read it). */
static vxt_result quant_encode(const vxt__codec_encode *e, vxt__coded *out, vxt_diag *diag) {
    static const int all[] = {9, 3, 7, 10, 11, 12, 13, 14, 15, 16};
    const vxt_texture *t = e->t;
    const int only[] = {t->quant_only - 1}, *tries = t->quant_only > 0 ? only : all;
    size_t count = t->quant_only > 0 ? 1 : sizeof all / sizeof *all;
    const vxt__level *L = &t->lv[e->level];
    tile_src ts = {L, e};
    vxt__codec_job job = {t->ap,        (size_t)e->nj * e->nk, L->per_cell[e->face], e->nj, tile_cell, &ts,
                          t->max_error, t->error_metric,       &L->runs[e->face],    0};
    vxt_result r = VXT_OK;
    for (size_t i = 0; i < count && r == VXT_OK; i++) {
        vxt__coded trial = {NULL, 0, 0, 0, VXT__CODEC_QUANT_RC, VXT__FILTER_NONE};
        r = quant_try(t, &trial, &job, tries[i], diag);
        if (r == VXT_OK && (!out->data || trial.size < out->size)) {
            vxt__free(t->ap, out->data);
            *out = trial;
        } else {
            vxt__free(t->ap, trial.data);
        }
    }
    out->codec = VXT__CODEC_QUANT_RC;
    out->filter = VXT__FILTER_NONE;
    return r;
}

const vxt__codec vxt__codec_quant = {VXT__CODEC_QUANT, "quantized", 1, 1, quant_check, quant_decode, NULL};
const vxt__codec vxt__codec_quant_rc = {
    VXT__CODEC_QUANT_RC, "quantized, range-coded", 0, 1, quant_check, quant_decode, quant_encode};
