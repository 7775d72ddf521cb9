/* Depth-profile chunk bytes (format-spec 13.2): each line's knots predicted
 * from the lines beside it and range-coded.  The same exit node seen from the
 * neighbouring entry nodes is nearly the same line, so counts, positions and
 * values are predicted over the tile's entry grid first; a line's values are
 * multiples of a power of two set by the fit's budget (profile.c).  Measured
 * on the demo cloud at 16 cells: 9.95 MB of profiles as zlib over byte planes
 * of 16-bit values predicted from the run's previous line, 4.18 MB as here.
 * Re-coding the same knots: range coding alone 9.83 MB, then the budget's
 * steps 4.95 MB, then the entry-grid prediction 4.52 MB. */
#include "profile.h"
#include "rangecoder.h"

#include <stdio.h>

size_t vxt__profile_knots(const vxt__profile *p, size_t lines) {
    size_t n = 0;
    for (size_t i = 0; i < lines; i++)
        n += (size_t)vxt__profile_used(&p[i]);
    return n;
}

static const vxt__profile EMPTY = {{VXT__PROFILE_GRID, VXT__PROFILE_GRID, VXT__PROFILE_GRID,
                                    VXT__PROFILE_GRID, VXT__PROFILE_GRID, VXT__PROFILE_GRID,
                                    VXT__PROFILE_GRID, VXT__PROFILE_GRID},
                                   {VXT__PROFILE_ONE, VXT__PROFILE_ONE, VXT__PROFILE_ONE, VXT__PROFILE_ONE,
                                    VXT__PROFILE_ONE, VXT__PROFILE_ONE, VXT__PROFILE_ONE, VXT__PROFILE_ONE}};

/* A line's G at knot position x, in integers so every reader rounds alike. */
static unsigned value_at(const vxt__profile *p, unsigned x) {
    unsigned x0 = 0, g0 = 0, x1 = VXT__PROFILE_GRID, g1 = VXT__PROFILE_ONE;
    for (int i = 0; i < VXT__PROFILE_KNOTS; i++) {
        if (p->pos[i] <= x) {
            x0 = p->pos[i];
            g0 = p->val[i];
        } else {
            x1 = p->pos[i];
            g1 = p->val[i];
            break;
        }
    }
    if (x1 <= x0) return g1;
    return g0 + ((g1 - g0) * (x - x0) + (x1 - x0) / 2) / (x1 - x0);
}

/* The largest s <= 15 whose 2^s divides all of a line's values. */
static int shift_of(const vxt__profile *p, int m) {
    unsigned o = 0;
    for (int k = 0; k < m; k++)
        o |= p->val[k];
    int s = 0;
    while (s < VXT__PROFILE_SHIFT_MAX && !((o >> s) & 1))
        s++;
    return s;
}

/* The lines line i of cell c is predicted from: the same exit node from the
 * cells left of it (l), above it (u) and their corner (d) in the tile; ref is
 * l, else u, else the run's line before, else a line without knots. */
typedef struct nbrs {
    const vxt__profile *l, *u, *d, *ref;
    int ref_knots, ref_shift;
} nbrs;

static nbrs nbrs_of(const vxt__profile *const *cells, size_t c, size_t nj, size_t i) {
    nbrs n;
    n.l = c % nj ? cells[c - 1] + i : NULL;
    n.u = c >= nj ? cells[c - nj] + i : NULL;
    n.d = n.l && n.u ? cells[c - nj - 1] + i : NULL;
    n.ref = n.l ? n.l : n.u ? n.u : i ? cells[c] + i - 1 : &EMPTY;
    n.ref_knots = vxt__profile_used(n.ref);
    n.ref_shift = n.ref_knots ? shift_of(n.ref, n.ref_knots) : 0;
    return n;
}

/* Knot k's position predicted: ref's knot k, else the knot before, else 0. */
static int predict_pos(const nbrs *n, const vxt__profile *cur, int k) {
    return k < n->ref_knots ? n->ref->pos[k] : k ? cur->pos[k - 1] : 0;
}

/* A knot's value at position x in steps of 2^s: planar over the entry grid
 * (l + u - d) where the tile has all three, else ref's value there. */
static int64_t predict_step(const nbrs *n, unsigned x, int s) {
    int64_t v =
        n->d ? (int64_t)value_at(n->l, x) + value_at(n->u, x) - value_at(n->d, x) : value_at(n->ref, x);
    v = v < 0 ? 0 : v > VXT__PROFILE_ONE ? VXT__PROFILE_ONE : v;
    int64_t q = (v + ((1 << s) >> 1)) >> s, top = VXT__PROFILE_ONE >> s;
    return q > top ? top : q;
}

static uint32_t zigzag(int64_t v) {
    return (uint32_t)(v >= 0 ? 2 * v : -2 * v - 1);
}
static int64_t unzigzag(int64_t z) {
    return z & 1 ? -(z + 1) / 2 : z / 2;
}

/* One model per symbol kind, restarted with each chunk. */
typedef struct models {
    vxt__rc_model count, shift, pos, val;
} models;

static void models_init(models *m) {
    vxt__rc_model_init(&m->count);
    vxt__rc_model_init(&m->shift);
    vxt__rc_model_init(&m->pos);
    vxt__rc_model_init(&m->val);
}

static void encode_line(vxt__rc_enc *rc, models *M, const nbrs *n, const vxt__profile *p) {
    int m = vxt__profile_used(p);
    vxt__rc_put(rc, &M->count, n->ref_knots, zigzag(m - n->ref_knots));
    if (!m) return;
    int s = shift_of(p, m), ep = 0;
    vxt__rc_put(rc, &M->shift, n->ref_knots > 0, zigzag(s - n->ref_shift));
    for (int k = 0; k < m; k++) {
        uint32_t zp = zigzag((int)p->pos[k] - predict_pos(n, p, k));
        vxt__rc_put(rc, &M->pos, vxt__rc_ctx(k ? 1 + ep : 0, m - k), zp);
        ep = vxt__bitlen(zp);
        int64_t r = (int64_t)(p->val[k] >> s) - predict_step(n, p->pos[k], s);
        vxt__rc_put(rc, &M->val, vxt__rc_ctx(ep, k), zigzag(r));
    }
}

vxt_result vxt__profile_encode(const vxt__profile *const *cells, size_t ncells, size_t nj, size_t per,
                               vxt__buf *out, const vxt_allocator *a) {
    models *M = vxt__malloc(a, sizeof *M);
    if (!M) return VXT_ERR_NOMEM;
    models_init(M);
    vxt__rc_enc rc;
    vxt__rc_enc_init(&rc, out);
    for (size_t c = 0; c < ncells; c++)
        for (size_t i = 0; i < per; i++) {
            nbrs n = nbrs_of(cells, c, nj, i);
            encode_line(&rc, M, &n, cells[c] + i);
        }
    vxt__rc_enc_flush(&rc);
    vxt__free(a, M);
    return out->failed ? VXT_ERR_NOMEM : VXT_OK;
}

/* The next residual in model m added to pred: 0, or 1 (the stream ends), or
 * 2 (the result is outside lo .. hi). */
static int get_in(vxt__rc_dec *rc, vxt__rc_model *m, int ctx, int64_t pred, int64_t lo, int64_t hi,
                  int64_t *v) {
    int64_t z = vxt__rc_get(rc, m, ctx);
    if (z < 0 || rc->over) return 1;
    *v = pred + unzigzag(z);
    return *v < lo || *v > hi ? 2 : 0;
}

/* Say which field of a line is wrong and how. */
static int bad(char *msg, size_t size, const char *field, int k, int how, int64_t v, int64_t lo, int64_t hi) {
    char at[32] = "";
    if (k >= 0) snprintf(at, sizeof at, ", knot %d", k);
    if (how == 1)
        snprintf(msg, size, "%s%s: the range-coded stream ends", field, at);
    else
        snprintf(msg, size, "%s%s = %lld (expected %lld .. %lld)", field, at, (long long)v, (long long)lo,
                 (long long)hi);
    return 1;
}

/* Decode one line into p (format-spec 13.2); nonzero with msg on a bad one. */
static int decode_line(vxt__rc_dec *rc, models *M, const nbrs *n, vxt__profile *p, char *msg, size_t size) {
    int64_t m = 0, s = 0, x = 0, q = 0;
    *p = EMPTY;
    int how = get_in(rc, &M->count, n->ref_knots, n->ref_knots, 0, VXT__PROFILE_KNOTS, &m);
    if (how) return bad(msg, size, "knot count", -1, how, m, 0, VXT__PROFILE_KNOTS);
    if (!m) return 0;
    how = get_in(rc, &M->shift, n->ref_knots > 0, n->ref_shift, 0, VXT__PROFILE_SHIFT_MAX, &s);
    if (how) return bad(msg, size, "value shift", -1, how, s, 0, VXT__PROFILE_SHIFT_MAX);
    int ep = 0;
    int64_t last_pos = 0, last_val = 0, top = VXT__PROFILE_ONE >> s;
    for (int k = 0; k < m; k++) {
        int64_t z = vxt__rc_get(rc, &M->pos, vxt__rc_ctx(k ? 1 + ep : 0, (int)m - k));
        if (z < 0 || rc->over) return bad(msg, size, "position", k, 1, 0, 0, 0);
        x = predict_pos(n, p, k) + unzigzag(z);
        if (x <= last_pos || x >= VXT__PROFILE_GRID)
            return bad(msg, size, "position", k, 2, x, last_pos + 1, VXT__PROFILE_GRID - 1);
        ep = vxt__bitlen((uint32_t)z);
        p->pos[k] = (uint8_t)x;
        how = get_in(rc, &M->val, vxt__rc_ctx(ep, k), predict_step(n, (unsigned)x, (int)s), 0, top, &q);
        if (how == 0 && (q << s) < last_val) how = 2;
        if (how) return bad(msg, size, "value / 2^shift", k, how, q, (last_val + (1 << s) - 1) >> s, top);
        p->val[k] = (uint16_t)(q << s);
        last_pos = x;
        last_val = q << s;
    }
    return 0;
}

vxt_result vxt__profile_decode(const uint8_t *in, size_t n, vxt__profile *const *cells, size_t ncells,
                               size_t nj, size_t per, const vxt_allocator *a, vxt_diag *diag,
                               const char *where) {
    models *M = vxt__malloc(a, sizeof *M);
    VXT__FAIL_IF(!M, diag, VXT_ERR_NOMEM, "%s: out of memory", where);
    models_init(M);
    vxt__rc_dec rc;
    vxt__rc_dec_init(&rc, in, in + n);
    char msg[160];
    for (size_t c = 0; c < ncells; c++)
        for (size_t i = 0; i < per; i++) {
            nbrs nb = nbrs_of((const vxt__profile *const *)cells, c, nj, i);
            if (decode_line(&rc, M, &nb, cells[c] + i, msg, sizeof msg)) {
                vxt__free(a, M);
                return vxt__fail(diag, VXT_ERR_CORRUPT, "%s, cell %zu, line %zu: %s", where, c, i, msg);
            }
        }
    vxt__free(a, M);
    /* a decoder reads exactly the bytes the encoder wrote */
    VXT__FAIL_IF(rc.over || rc.p != rc.end, diag, VXT_ERR_CORRUPT,
                 "%s: the range-coded stream %s after its last line", where,
                 rc.over ? "ran out" : "has bytes left");
    return VXT_OK;
}
