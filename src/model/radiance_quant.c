/* Radiance tables coded as tau tables are (format-spec 16.3, encoding 2):
 * per face, per end, per tile of the tau tables, one codec 5 stream within
 * the radiance budget, metric tau (|dS| <= budget at every sample). */
#include "radiance.h"

#include "quant.h"

#include <math.h>
#include <string.h>

/* The first spatial sample and size of tile (ti, tk) of face f at level 0. */
static void tile_box(const vxt_texture *t, int f, uint32_t ti, uint32_t tk, uint32_t *j0, uint32_t *k0,
                     uint32_t *nj, uint32_t *nk) {
    const vxt__level *L = &t->lv[0];
    uint32_t s = t->tile_cells;
    *j0 = ti * s, *k0 = tk * s;
    *nj = L->grid[f][0] - *j0 < s ? L->grid[f][0] - *j0 : s;
    *nk = L->grid[f][1] - *k0 < s ? L->grid[f][1] - *k0 : s;
}

typedef struct rad_tile {
    const float *base;
    size_t J, per;
    uint32_t j0, k0, nj;
} rad_tile;

static const float *tile_cell(void *user, size_t i) {
    const rad_tile *r = user;
    size_t j = r->j0 + i % r->nj, k = r->k0 + i / r->nj;
    return r->base + (k * r->J + j) * r->per;
}

size_t vxt__radiance_streams(const vxt_texture *t) {
    size_t n = 0;
    for (int f = 0; f < VXT_FACES; f++)
        n += 2 * (size_t)t->lv[0].tiles[f][0] * t->lv[0].tiles[f][1];
    return n;
}

/* One tile's smallest stream over the predictors that win on tau tables. */
static void put_tile(const vxt_texture *t, vxt__codec_job *job, vxt__buf *b) {
    static const int tries[] = {9, 3, 12, 16};
    vxt__buf best = {NULL, 0, 0, b->a, 0};
    for (size_t i = 0; i < sizeof tries / sizeof *tries; i++) {
        vxt__buf trial = {NULL, 0, 0, b->a, 0};
        job->predictor = tries[i];
        if (vxt__quant_encode(job, &trial, NULL) == VXT_OK && !trial.failed &&
            (!best.p || trial.len < best.len)) {
            vxt__free(b->a, best.p);
            best = trial;
        } else {
            vxt__free(b->a, trial.p);
        }
    }
    (void)t;
    uint8_t *h = vxt__buf_grow(b, 4);
    if (!best.p || !h) {
        b->failed = 1;
        vxt__free(b->a, best.p);
        return;
    }
    vxt__wr32(h, (uint32_t)best.len);
    if (vxt__buf_put(b, best.p, best.len) != 0) b->failed = 1;
    vxt__free(b->a, best.p);
}

void vxt__radiance_put_quant(const vxt_texture *t, float *(*v)[VXT_FACES], double budget, vxt__buf *b) {
    const vxt__level *L = &t->lv[0];
    for (int f = 0; f < VXT_FACES; f++)
        for (int w = 0; w < 2; w++)
            for (uint32_t tk = 0; tk < L->tiles[f][1]; tk++)
                for (uint32_t ti = 0; ti < L->tiles[f][0]; ti++) {
                    uint32_t j0, k0, nj, nk;
                    tile_box(t, f, ti, tk, &j0, &k0, &nj, &nk);
                    rad_tile rt = {v[w][f], L->grid[f][0], L->per_cell[f], j0, k0, nj};
                    vxt__codec_job job = {b->a, (size_t)nj * nk, L->per_cell[f], nj,          tile_cell,
                                          &rt,  budget,          VXT_ERROR_TAU,  &L->runs[f], 0};
                    put_tile(t, &job, b);
                }
}

/* One tile's stream decoded into its place; its header must code tau
 * within the file's budget with the range coder. */
typedef struct set_ref {
    float *(*v)[VXT_FACES];
    double budget;
    const char *tag;
} set_ref;

static vxt_result get_tile(vxt_texture *t, const set_ref *R, int f, int w, uint32_t ti, uint32_t tk,
                           const uint8_t *p, size_t n, uint32_t **scratch, size_t *cap, vxt_diag *diag) {
    const vxt__level *L = &t->lv[0];
    uint32_t j0, k0, nj, nk;
    tile_box(t, f, ti, tk, &j0, &k0, &nj, &nk);
    vxt__quant_head h;
    size_t per = L->per_cell[f];
    vxt_result r = vxt__quant_header(p, n, (size_t)nj * nk * per, &h);
    VXT__FAIL_IF(
        r != VXT_OK || !h.entropy || h.metric != VXT_ERROR_TAU || h.max_error != R->budget, diag,
        VXT_ERR_CORRUPT,
        "%s: face %d %s tile %u,%u: stream header invalid, or not codec 5 in tau within the budget %g",
        R->tag, f, w ? "far" : "near", ti, tk, R->budget);
    size_t need = vxt__quant_scratch_words(&h, nj, nk, per);
    if (need > *cap) {
        uint32_t *s = vxt__realloc(t->ap, *scratch, need * sizeof *s);
        VXT__FAIL_IF(!s, diag, VXT_ERR_NOMEM, "out of memory decoding radiance tables");
        *scratch = s;
        *cap = need;
    }
    vxt__tile_out o = {R->v[w][f] + ((size_t)k0 * L->grid[f][0] + j0) * per, L->grid[f][0], per, nj, nk};
    r = vxt__quant_decode(p, n, &h, &o, &L->runs[f], *scratch, t->ap);
    VXT__FAIL_IF(r == VXT_ERR_CORRUPT, diag, r,
                 "%s: face %d %s tile %u,%u: stream ends early, runs on or holds an impossible value", R->tag,
                 f, w ? "far" : "near", ti, tk);
    VXT__FAIL_IF(r != VXT_OK, diag, r, "out of memory decoding radiance tables");
    return VXT_OK;
}

vxt_result vxt__radiance_parse_quant(vxt_texture *t, float *(*v)[VXT_FACES], double budget, const char *tag,
                                     const uint8_t *p, size_t n, vxt_diag *diag) {
    const vxt__level *L = &t->lv[0];
    const set_ref ref = {v, budget, tag}, *R = &ref;
    uint32_t *scratch = NULL;
    size_t cap = 0, at = 0;
    vxt_result r = VXT_OK;
    for (int f = 0; f < VXT_FACES && r == VXT_OK; f++)
        for (int w = 0; w < 2 && r == VXT_OK; w++)
            for (uint32_t tk = 0; tk < L->tiles[f][1] && r == VXT_OK; tk++)
                for (uint32_t ti = 0; ti < L->tiles[f][0] && r == VXT_OK; ti++) {
                    uint32_t len = n - at >= 4 ? vxt__rd32(p + at) : 0;
                    if (n - at < 4 || len > n - at - 4) {
                        r = vxt__fail(diag, VXT_ERR_CORRUPT,
                                      "%s: face %d %s tile %u,%u: stream of %u bytes runs past the block",
                                      tag, f, w ? "far" : "near", ti, tk, len);
                        break;
                    }
                    r = get_tile(t, R, f, w, ti, tk, p + at + 4, len, &scratch, &cap, diag);
                    at += 4 + (size_t)len;
                }
    vxt__free(t->ap, scratch);
    VXT__FORWARD(r);
    VXT__FAIL_IF(at != n, diag, VXT_ERR_CORRUPT, "%s: %zu bytes after the last tile's stream", tag, n - at);
    return VXT_OK;
}
