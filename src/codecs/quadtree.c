/* Quadtree-coded direction tables (codec 2), within an error budget.
 *
 * One cell's n x n table (n = 2^L + 1) is covered by a quadtree of square
 * nodes whose corners are table samples.  A leaf is reconstructed from the
 * samples known on its border: each edge is the polyline through the known
 * vertices on it (its own corners and those of smaller neighbours), and the
 * interior is the Coons patch of the four edges.  Neighbouring leaves share
 * their edge polylines exactly, so the reconstruction is continuous across
 * leaves of any size: no cracks, no T-junction jumps.  When a leaf's edges
 * hold only its corners the patch is plain bilinear.
 *
 * The encoder quantizes known values to multiples of the quantum q, and splits
 * every leaf whose reconstruction misses a table sample by more than the
 * budget, until none does: the bound is checked on the decoder's own
 * reconstruction, quantization included, at every sample.  It terminates:
 * at full depth every sample is a vertex, off by at most q/2 < budget.
 * Codec 3 codes a map of tau instead (valuemap.h: opacity 1 - exp(-tau), or
 * scaled opacity): the transmittance budget is then nearly a plain bound on
 * the coded value, and dense regions (opacity flat near 1) cost nothing. */
#include "quadtree.h"
#include "valuemap.h"

#include <math.h>
#include <stdlib.h>

static void put_varint(vxt__buf *b, int64_t v) {
    uint64_t z = ((uint64_t)v << 1) ^ (uint64_t)(v >> 63); /* zigzag */
    uint8_t tmp[10];
    size_t n = 0;
    do {
        uint8_t c = (uint8_t)(z & 0x7f);
        z >>= 7;
        tmp[n++] = (uint8_t)(c | (z ? 0x80 : 0));
    } while (z);
    vxt__buf_put(b, tmp, n);
}

static int get_varint(const uint8_t **p, const uint8_t *end, int64_t *out) {
    uint64_t z = 0;
    for (int shift = 0; shift < 64; shift += 7) {
        if (*p >= end) return 0;
        uint8_t c = *(*p)++;
        z |= (uint64_t)(c & 0x7f) << shift;
        if (!(c & 0x80)) {
            *out = (int64_t)(z >> 1) ^ -(int64_t)(z & 1);
            return 1;
        }
    }
    return 0;
}

int vxt__qt_levels(uint32_t n) {
    if (n < 2) return -1;
    uint32_t m = n - 1;
    if (m & (m - 1)) return -1;
    int l = 0;
    while ((1u << l) < m)
        l++;
    return l;
}

/* ---- the tree: split flags per level, node (i, j) of level l has size
 * (n-1) >> l and origin (i, j) * size ---- */

typedef struct tree {
    int L;
    uint32_t n;
    uint8_t *split;       /* concatenated levels: level l has 4^l flags */
    size_t level_off[13]; /* offset of each level's flags */
} tree;

static size_t tree_nodes(int L) {
    size_t total = 0;
    for (int l = 0; l < L; l++)
        total += (size_t)1 << (2 * l);
    return total;
}

/* An unsplit root over `split`, which has room for every node of L levels. */
static void tree_init(tree *t, int L, uint32_t n, uint8_t *split) {
    t->L = L;
    t->n = n;
    t->split = split;
    t->level_off[0] = 0;
    for (int l = 0; l < L; l++)
        t->level_off[l + 1] = t->level_off[l] + ((size_t)1 << (2 * l));
    memset(split, 0, tree_nodes(L));
}

/* The five vertices a split of node (x0, y0, s) creates, in stream order:
 * bottom, left, centre, right and top midpoints. */
static void split_vertices(uint32_t x0, uint32_t y0, uint32_t s, uint32_t vx[5], uint32_t vy[5]) {
    uint32_t h = s / 2;
    uint32_t x[5] = {x0 + h, x0, x0 + h, x0 + s, x0 + h}, y[5] = {y0, y0 + h, y0 + h, y0 + h, y0 + s};
    memcpy(vx, x, sizeof x);
    memcpy(vy, y, sizeof y);
}

static int is_split(const tree *t, int l, uint32_t i, uint32_t j) {
    if (l >= t->L) return 0;
    return t->split[t->level_off[l] + ((size_t)j << l) + i];
}

/* Known vertices: those of the root and of every split node. */
static void mark_known(const tree *t, uint8_t *known, int l, uint32_t i, uint32_t j) {
    uint32_t s = (t->n - 1) >> l, x0 = i * s, y0 = j * s, n = t->n;
    known[y0 * n + x0] = known[y0 * n + x0 + s] = known[(y0 + s) * n + x0] = known[(y0 + s) * n + x0 + s] = 1;
    if (!is_split(t, l, i, j)) return;
    for (uint32_t dj = 0; dj < 2; dj++)
        for (uint32_t di = 0; di < 2; di++)
            mark_known(t, known, l + 1, 2 * i + di, 2 * j + dj);
}

/* Fill the samples of edge (x0,y0) + k (dx,dy), k = 0..s, linearly between
 * the known vertices on it. */
static void fill_edge(float *r, const uint8_t *known, uint32_t n, uint32_t x0, uint32_t y0, int dx, int dy,
                      uint32_t s) {
    uint32_t prev = 0;
    for (uint32_t k = 1; k <= s; k++) {
        size_t at = (size_t)(y0 + k * dy) * n + (x0 + k * dx);
        if (!known[at]) continue;
        size_t a0 = (size_t)(y0 + prev * dy) * n + (x0 + prev * dx);
        float va = r[a0], vb = r[at];
        for (uint32_t m = prev + 1; m < k; m++) {
            float w = (float)(m - prev) / (float)(k - prev);
            r[(size_t)(y0 + m * dy) * n + (x0 + m * dx)] = va + w * (vb - va);
        }
        prev = k;
    }
}

static void reconstruct_leaf(float *r, const uint8_t *known, uint32_t n, uint32_t x0, uint32_t y0,
                             uint32_t s) {
    fill_edge(r, known, n, x0, y0, 1, 0, s);     /* bottom */
    fill_edge(r, known, n, x0, y0 + s, 1, 0, s); /* top */
    fill_edge(r, known, n, x0, y0, 0, 1, s);     /* left */
    fill_edge(r, known, n, x0 + s, y0, 0, 1, s); /* right */
    if (s < 2) return;
    float c00 = r[(size_t)y0 * n + x0], c10 = r[(size_t)y0 * n + x0 + s];
    float c01 = r[(size_t)(y0 + s) * n + x0], c11 = r[(size_t)(y0 + s) * n + x0 + s];
    for (uint32_t y = 1; y < s; y++) {
        float v = (float)y / (float)s;
        float left = r[(size_t)(y0 + y) * n + x0], right = r[(size_t)(y0 + y) * n + x0 + s];
        for (uint32_t x = 1; x < s; x++) {
            float u = (float)x / (float)s;
            float bot = r[(size_t)y0 * n + x0 + x], top = r[(size_t)(y0 + s) * n + x0 + x];
            float bil = (1 - u) * (1 - v) * c00 + u * (1 - v) * c10 + (1 - u) * v * c01 + u * v * c11;
            /* a Coons patch can dip below its non-negative edges: optical depth cannot */
            float val = (1 - v) * bot + v * top + (1 - u) * left + u * right - bil;
            r[(size_t)(y0 + y) * n + x0 + x] = val > 0 ? val : 0;
        }
    }
}

/* Reconstruct every leaf (r holds the known values on entry). */
static void reconstruct(const tree *t, float *r, const uint8_t *known, int l, uint32_t i, uint32_t j) {
    uint32_t s = (t->n - 1) >> l;
    if (is_split(t, l, i, j)) {
        for (uint32_t dj = 0; dj < 2; dj++)
            for (uint32_t di = 0; di < 2; di++)
                reconstruct(t, r, known, l + 1, 2 * i + di, 2 * j + dj);
        return;
    }
    reconstruct_leaf(r, known, t->n, i * s, j * s, s);
}

float vxt__qt_tau_of_coded(float v, double quantum, vxt_error_metric m) {
    return (float)vxt__vmap_tau(m, (double)v, quantum);
}

/* truth is the baked tau; got is the reconstruction in the coded domain (tau,
 * or the metric's map for codec 3), judged as the decoder will hand it out */
static double sample_error(const vxt__qt_budget *bud, float truth, float got) {
    if (bud->metric == VXT_ERROR_TAU) return fabs((double)truth - got);
    if (bud->mapped) got = vxt__qt_tau_of_coded(got, bud->quantum, bud->metric);
    return vxt__metric_error(bud->metric, (double)truth, (double)got);
}

/* Split leaves that miss the budget; returns how many were split. */
static size_t refine(tree *t, const float *truth, const float *r, const vxt__qt_budget *bud, int l,
                     uint32_t i, uint32_t j) {
    uint32_t s = (t->n - 1) >> l;
    if (is_split(t, l, i, j)) {
        size_t c = 0;
        for (uint32_t dj = 0; dj < 2; dj++)
            for (uint32_t di = 0; di < 2; di++)
                c += refine(t, truth, r, bud, l + 1, 2 * i + di, 2 * j + dj);
        return c;
    }
    if (l >= t->L) return 0; /* size-1 leaves have no interior: only edges, whose vertices are known */
    uint32_t x0 = i * s, y0 = j * s, n = t->n;
    for (uint32_t y = y0; y <= y0 + s; y++)
        for (uint32_t x = x0; x <= x0 + s; x++)
            if ((!bud->care || bud->care[(size_t)y * n + x]) &&
                sample_error(bud, truth[(size_t)y * n + x], r[(size_t)y * n + x]) > bud->tol) {
                t->split[t->level_off[l] + ((size_t)j << l) + i] = 1;
                return 1;
            }
    return 0;
}

static int64_t quant(float v, double q) {
    return v > 0 ? (int64_t)floor((double)v / q + 0.5) : 0;
}

/* Keep a cell's reconstruction, quantized, for the next cell's prediction. */
static void remember(vxt__qt_scratch *sc, const float *r, size_t nn, double q) {
    for (size_t i = 0; i < nn; i++)
        sc->prevk[i] = quant(r[i], q);
    sc->have_prev = 1;
}

/* A new vertex's prediction: the mean of its parent's edge or corners, plus
 * the previous cell's surplus at the same sample. */
static int64_t predict(const vxt__qt_scratch *sc, const int64_t *k, uint32_t n, uint32_t x, uint32_t y,
                       uint32_t x0, uint32_t y0, uint32_t s) {
    int64_t p = vxt__qt_predict(k, n, x, y, x0, y0, s);
    if (sc->have_prev) p += sc->prevk[(size_t)y * n + x] - vxt__qt_predict(sc->prevk, n, x, y, x0, y0, s);
    return p;
}

vxt_result vxt__qt_encode_cell(const float *tau, uint32_t n, const vxt__qt_budget *bud, vxt__qt_scratch *sc,
                               vxt__buf *out, vxt__qt_stats *stats) {
    int L = vxt__qt_levels(n);
    if (L < 0) return VXT_ERR_INVALID_ARG;
    size_t nn = (size_t)n * n;
    tree t;
    tree_init(&t, L, n, sc->split);
    int64_t *k = sc->k;
    const float *truth = tau;
    if (bud->mapped) { /* code the metric's map of tau */
        for (size_t s = 0; s < nn; s++)
            sc->v[s] = (float)vxt__vmap_code(bud->metric, (double)tau[s]);
        truth = sc->v;
    }
    for (size_t s = 0; s < nn; s++) {
        if ((double)truth[s] / bud->quantum > 1e15) return VXT_ERR_LIMIT;
        k[s] = quant(truth[s], bud->quantum);
    }
    for (;;) {
        memset(sc->known, 0, nn);
        mark_known(&t, sc->known, 0, 0, 0);
        for (size_t s = 0; s < nn; s++)
            if (sc->known[s]) sc->r[s] = (float)((double)k[s] * bud->quantum);
        reconstruct(&t, sc->r, sc->known, 0, 0, 0);
        if (!refine(&t, tau, sc->r, bud, 0, 0, 0)) break;
    }
    /* emit: root corners as deltas from the previous cell's, then level by
     * level the split flags and the new vertices as deltas from the mean of
     * the parent's edge or corners (the hierarchical surplus, quantized) */
    size_t c[4] = {0, n - 1, (size_t)(n - 1) * n, nn - 1};
    memset(sc->known, 0, nn);
    for (int i = 0; i < 4; i++) {
        put_varint(out, k[c[i]] - (sc->have_prev ? sc->prevk[c[i]] : 0));
        sc->known[c[i]] = 1;
    }
    size_t nodes = 0, values = 4;
    for (int l = 0; l < L; l++) {
        uint32_t side = 1u << l, s = (n - 1) >> l;
        for (uint32_t j = 0; j < side; j++)
            for (uint32_t i = 0; i < side; i++) {
                if (l > 0 && !is_split(&t, l - 1, i / 2, j / 2)) continue; /* node does not exist */
                uint8_t f = (uint8_t)is_split(&t, l, i, j);
                vxt__buf_put(out, &f, 1);
                nodes++;
            }
        for (uint32_t j = 0; j < side; j++)
            for (uint32_t i = 0; i < side; i++) {
                if (!is_split(&t, l, i, j)) continue;
                uint32_t x0 = i * s, y0 = j * s;
                uint32_t vx[5], vy[5];
                split_vertices(x0, y0, s, vx, vy);
                for (int v = 0; v < 5; v++) {
                    size_t at = (size_t)vy[v] * n + vx[v];
                    if (sc->known[at]) continue;
                    int64_t pred = predict(sc, k, n, vx[v], vy[v], x0, y0, s);
                    put_varint(out, k[at] - pred);
                    sc->known[at] = 1;
                    values++;
                }
            }
    }
    if (stats) {
        stats->nodes += nodes;
        stats->values += values;
    }
    /* what the decoder will see, and the next cell's prediction (in the coded domain) */
    if (bud->mapped)
        for (size_t s = 0; s < nn; s++)
            sc->out[s] = vxt__qt_tau_of_coded(sc->r[s], bud->quantum, bud->metric);
    else
        memcpy(sc->out, sc->r, nn * sizeof(float));
    remember(sc, sc->r, nn, bud->quantum);
    return out->failed ? VXT_ERR_NOMEM : VXT_OK;
}

int64_t vxt__qt_predict(const int64_t *k, uint32_t n, uint32_t x, uint32_t y, uint32_t x0, uint32_t y0,
                        uint32_t s) {
    int64_t a, b;
    if (y == y0 || y == y0 + s) { /* bottom or top edge midpoint */
        a = k[(size_t)y * n + x0];
        b = k[(size_t)y * n + x0 + s];
    } else if (x == x0 || x == x0 + s) { /* left or right */
        a = k[(size_t)y0 * n + x];
        b = k[(size_t)(y0 + s) * n + x];
    } else { /* centre: mean of the four corners */
        int64_t sum = k[(size_t)y0 * n + x0] + k[(size_t)y0 * n + x0 + s] + k[(size_t)(y0 + s) * n + x0] +
                      k[(size_t)(y0 + s) * n + x0 + s];
        return sum >= 0 ? (sum + 2) / 4 : -((-sum + 2) / 4);
    }
    int64_t sum = a + b;
    return sum >= 0 ? (sum + 1) / 2 : -((-sum + 1) / 2);
}

vxt_result vxt__qt_decode_cell(const uint8_t **p, const uint8_t *end, uint32_t n, double quantum,
                               vxt_error_metric map, vxt__qt_scratch *sc, float *dst) {
    int L = vxt__qt_levels(n);
    if (L < 0) return VXT_ERR_CORRUPT;
    size_t nn = (size_t)n * n;
    tree t;
    tree_init(&t, L, n, sc->split);
    memset(sc->known, 0, nn);
    int64_t *k = sc->k;
    const int64_t kmax = (int64_t)1 << 50;
    size_t c[4] = {0, n - 1, (size_t)(n - 1) * n, nn - 1};
    for (int i = 0; i < 4; i++) {
        int64_t d;
        if (!get_varint(p, end, &d)) return VXT_ERR_TRUNCATED;
        if (d > kmax || d < -kmax) return VXT_ERR_CORRUPT;
        int64_t v = (sc->have_prev ? sc->prevk[c[i]] : 0) + d;
        if (v < 0 || v > kmax) return VXT_ERR_CORRUPT;
        k[c[i]] = v;
        sc->known[c[i]] = 1;
    }
    /* levels are read in order, so the depth is bounded by L and the work by n^2 */
    for (int l = 0; l < L; l++) {
        uint32_t side = 1u << l, s = (n - 1) >> l;
        for (uint32_t j = 0; j < side; j++)
            for (uint32_t i = 0; i < side; i++) {
                if (l > 0 && !is_split(&t, l - 1, i / 2, j / 2)) continue;
                if (*p >= end) return VXT_ERR_TRUNCATED;
                uint8_t f = *(*p)++;
                if (f > 1) return VXT_ERR_CORRUPT;
                t.split[t.level_off[l] + ((size_t)j << l) + i] = f;
            }
        for (uint32_t j = 0; j < side; j++)
            for (uint32_t i = 0; i < side; i++) {
                if (!is_split(&t, l, i, j)) continue;
                uint32_t x0 = i * s, y0 = j * s;
                uint32_t vx[5], vy[5];
                split_vertices(x0, y0, s, vx, vy);
                for (int v = 0; v < 5; v++) {
                    size_t at = (size_t)vy[v] * n + vx[v];
                    if (sc->known[at]) continue;
                    int64_t d;
                    if (!get_varint(p, end, &d)) return VXT_ERR_TRUNCATED;
                    if (d > kmax || d < -kmax) return VXT_ERR_CORRUPT;
                    int64_t val = predict(sc, k, n, vx[v], vy[v], x0, y0, s) + d;
                    if (val < 0 || val > kmax) return VXT_ERR_CORRUPT;
                    k[at] = val;
                    sc->known[at] = 1;
                }
            }
    }
    for (size_t s = 0; s < nn; s++)
        if (sc->known[s]) dst[s] = (float)((double)k[s] * quantum);
    reconstruct(&t, dst, sc->known, 0, 0, 0);
    remember(sc, dst, nn, quantum);
    if (map != VXT_ERROR_TAU)
        for (size_t s = 0; s < nn; s++)
            dst[s] = vxt__qt_tau_of_coded(dst[s], quantum, map);
    return VXT_OK;
}

vxt_result vxt__qt_scratch_init(vxt__qt_scratch *sc, uint32_t n, const vxt_allocator *a) {
    memset(sc, 0, sizeof *sc);
    int L = vxt__qt_levels(n);
    if (L < 0) return VXT_ERR_INVALID_ARG;
    size_t nn = (size_t)n * n;
    sc->a = a;
    sc->split = vxt__calloc(a, tree_nodes(L) + 1, 1);
    sc->known = vxt__malloc(a, nn);
    sc->k = vxt__malloc(a, nn * sizeof(int64_t));
    sc->r = vxt__malloc(a, nn * sizeof(float));
    sc->out = vxt__malloc(a, nn * sizeof(float));
    sc->prevk = vxt__malloc(a, nn * sizeof(int64_t));
    sc->v = vxt__malloc(a, nn * sizeof(float));
    if (!sc->split || !sc->known || !sc->k || !sc->r || !sc->out || !sc->prevk || !sc->v) {
        vxt__qt_scratch_free(sc);
        return VXT_ERR_NOMEM;
    }
    return VXT_OK;
}

void vxt__qt_scratch_free(vxt__qt_scratch *sc) {
    vxt__free(sc->a, sc->split);
    vxt__free(sc->a, sc->known);
    vxt__free(sc->a, sc->k);
    vxt__free(sc->a, sc->r);
    vxt__free(sc->a, sc->out);
    vxt__free(sc->a, sc->prevk);
    vxt__free(sc->a, sc->v);
    memset(sc, 0, sizeof *sc);
}
