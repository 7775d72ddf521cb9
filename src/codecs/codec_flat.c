/* Codecs 0 and 1: flat tables, every sample stored as binary32 or binary16,
 * as they are (0) or zlib-compressed (1), optionally through the cell-delta
 * filter (format-spec 5, 6.1).  libvxt writes codec 1 with filter 1 (codec 0
 * only for the test vectors: stored_only). */
#include "codec.h"
#include "reader.h"

#include <math.h>
#include <zlib.h>

static vxt_result flat_check(const vxt__codec_entry *e) {
    reader *R = e->R;
    VXT__FORWARD(vxt__codec_check_common(e, 1, 0));
    uint64_t expect = e->cells * e->per_cell * vxt__sample_size(e->t->type);
    FAIL_IF(e->raw_size != expect || e->raw_size > e->tile_raw_max, VXT_ERR_CORRUPT,
            "INDX[%u].raw_size = %llu: expected %llu", e->index, (unsigned long long)e->raw_size,
            (unsigned long long)expect);
    return VXT_OK;
}

/* Every decoded sample finite and >= 0 (format-spec 6). */
static vxt_result flat_decode(const vxt__codec_decode *d) {
    reader *R = d->R;
    const vxt_chunk_info *c = d->c;
    const vxt__level *L = &d->t->lv[c->level];
    size_t w = vxt__sample_size(d->t->type);
    if (c->filter) vxt__filter_decode(d->cs->filt, d->cs->raw, (size_t)c->nj * c->nk, d->per_cell, w);
    const uint8_t *q = d->cs->raw;
    for (uint32_t k = 0; k < c->nk; k++)
        for (uint32_t j = 0; j < c->nj; j++) {
            float *out = d->dst + ((size_t)k * d->row_cells + j) * d->per_cell;
            for (size_t s = 0; s < d->per_cell; s++, q += w) {
                float v;
                if (w == 2) {
                    v = vxt__f16_to_f32(vxt__rd16(q));
                } else {
                    uint32_t u = vxt__rd32(q);
                    memcpy(&v, &u, 4);
                }
                /* a face-pair run has no direction grid (na = 0): name the value by its index */
                FAIL_IF(!(v >= 0) || !isfinite(v), VXT_ERR_CORRUPT,
                        "level %u face %u cell (%u,%u) sample (%zu,%zu): %g is not a finite optical "
                        "depth >= 0",
                        c->level, c->face, c->j0 + j, c->k0 + k, L->na ? s % L->na : s, L->na ? s / L->na : 0,
                        (double)v);
                out[s] = v;
            }
        }
    return VXT_OK;
}

/* Samples no lookup reads are written as 0: zlib makes them nearly free. */
static vxt_result flat_encode(const vxt__codec_encode *e, vxt__coded *out, vxt_diag *diag) {
    const vxt_texture *t = e->t;
    const vxt__level *L = &t->lv[e->level];
    size_t per_cell = L->per_cell[e->face], w = vxt__sample_size(t->type), cells = (size_t)e->nj * e->nk;
    uint8_t *care = vxt__malloc(t->ap, per_cell);
    VXT__FAIL_IF(!care, diag, VXT_ERR_NOMEM, "out of memory writing a chunk");
    vxt__care_mask(t, (int)e->level, (int)e->face, care);
    uint8_t *q = e->raw;
    for (uint32_t k = e->k0; k < e->k0 + e->nk; k++)
        for (uint32_t j = e->j0; j < e->j0 + e->nj; j++) {
            const float *src = L->tab[e->face] + ((size_t)k * L->grid[e->face][0] + j) * per_cell;
            for (size_t s = 0; s < per_cell; s++, q += w) {
                float v = care[s] ? src[s] : 0.0f;
                if (w == 2) {
                    vxt__wr16(q, vxt__f32_to_f16(v));
                } else {
                    uint32_t u;
                    memcpy(&u, &v, 4);
                    vxt__wr32(q, u);
                }
            }
        }
    vxt__free(t->ap, care);
    out->codec = VXT__CODEC_ZLIB;
    out->filter = VXT__FILTER_CELL_DELTA;
    out->raw_size = cells * per_cell * w;
    vxt__filter_encode(e->raw, e->filt, cells, per_cell, w);
    if (!t->stored_only) return vxt__coded_deflate(t, out, e->filt, 6, diag);
    out->codec = VXT__CODEC_NONE; /* a vector of codec 0: the filtered bytes as they are */
    out->data = vxt__malloc(t->ap, out->raw_size ? out->raw_size : 1);
    VXT__FAIL_IF(!out->data, diag, VXT_ERR_NOMEM, "out of memory writing a chunk");
    memcpy(out->data, e->filt, out->raw_size);
    out->size = out->raw_size;
    out->crc = (uint32_t)crc32(0L, out->data, (uInt)out->size);
    return VXT_OK;
}

const vxt__codec vxt__codec_none = {VXT__CODEC_NONE, "none", 0, 0, flat_check, flat_decode, NULL};
const vxt__codec vxt__codec_zlib = {VXT__CODEC_ZLIB, "zlib", 1, 0, flat_check, flat_decode, flat_encode};
