/* Face-pair tables: tables over lines (format-spec 4.4).
 *
 * A line through the box is named by its two ends: a node of face f's grid
 * and a node of face g's grid.  For every unordered pair f < g the table holds
 * tau of the segment between every node of f and every node of g, so each
 * line is stored once and a reversed ray reads the same values.  The spatial
 * sample (j, k) of face f holds, for g = f+1 .. 5 in turn, g's node grid
 * (k fastest-outer, j fastest).  tau(entry, exit) has no crease inside a pair
 * table, and both ends of a long chord are sampled at the node spacing: that
 * is where the accuracy per value comes from. */
#include "kind.h"
#include "pairs_axes.h"
#include "prefilter.h"
#include "profile.h"
#include "store.h"

#include <math.h>

static void layout_level(vxt_texture *t, int l) {
    vxt__level *L = &t->lv[l];
    for (int f = 0; f < VXT_FACES; f++) {
        size_t off = 0;
        L->runs[f].count = 0;
        for (int g = 0; g < VXT_FACES; g++) {
            L->exit_off[f][g] = off;
            if (g <= f) continue;
            L->runs[f].b[L->runs[f].count].off = off;
            L->runs[f].b[L->runs[f].count].w = L->grid[g][0];
            L->runs[f].b[L->runs[f].count].h = L->grid[g][1];
            L->runs[f].count++;
            off += (size_t)L->grid[g][0] * L->grid[g][1];
        }
        L->per_cell[f] = off;
    }
}

/* The exit end: of the faces q lies on, the one the reversed ray enters
 * least obliquely; never the entry face (a line cannot enter and leave
 * through one face, but rounding can put both ends on one plane). */
static void exit_end(const vxt_texture *t, const double q[3], const double dn[3], int f, int hint, int *g,
                     double *u, double *v) {
    double rn[3] = {-dn[0], -dn[1], -dn[2]};
    vxt__entry_hint(t, hint, q, rn, q, rn, g, u, v, NULL);
    if (*g != f) return;
    int best = f ^ 1; /* the opposite face if q lies on no other */
    for (int h = 0; h < VXT_FACES; h++) {
        int a = h / 2;
        double plane = (h & 1) ? t->hi[a] : t->lo[a];
        if (h != f && fabs(q[a] - plane) <= 1e-9 * (t->hi[a] - t->lo[a])) {
            best = h;
            break;
        }
    }
    const vxt_face_info *F = &t->faces[best];
    const double *Ti = F->Tinv;
    double uu = Ti[0] * q[0] + Ti[1] * q[1] + Ti[2] * q[2] + Ti[3];
    double vv = Ti[4] * q[0] + Ti[5] * q[1] + Ti[6] * q[2] + Ti[7];
    *u = uu < 0 ? 0 : uu > F->extent[0] ? F->extent[0] : uu;
    *v = vv < 0 ? 0 : vv > F->extent[1] ? F->extent[1] : vv;
    *g = best;
}

/* Lower face first, so a line and its reverse read the same table. */
static void coords(const vxt_texture *t, const double o[3], const double d[3], const double dn[3], double t0,
                   double t1, vxt__entry *e) {
    (void)t0;
    double q[3];
    for (int i = 0; i < 3; i++)
        q[i] = o[i] + t1 * d[i];
    int g;
    double ug, vg;
    exit_end(t, q, dn, e->face, e->exit_face, &g, &ug, &vg);
    /* indexed, not branched: which end is the lower face is a coin toss */
    int sw = g < e->face, fg[2] = {e->face, g};
    double x[4] = {e->u, e->v, ug, vg};
    e->f = fg[sw];
    e->g = fg[!sw];
    e->x[0] = x[2 * sw];
    e->x[1] = x[2 * sw + 1];
    e->x[2] = x[2 - 2 * sw];
    e->x[3] = x[3 - 2 * sw];
}

#if defined(__GNUC__)
static inline v4f load4(const float *p) {
    v4f v;
    memcpy(&v, p, sizeof v); /* unaligned */
    return v;
}
/* The 4 x 4 exit block of one entry node's run against the exit weights
 * (wx[y] = kv.w[y] * ju.w): four vector multiply-adds. */
static inline float exit_sum4(const float *r, size_t row, const v4f wx[4]) {
    v4f s =
        load4(r) * wx[0] + load4(r + row) * wx[1] + load4(r + 2 * row) * wx[2] + load4(r + 3 * row) * wx[3];
    return (s[0] + s[1]) + (s[2] + s[3]);
}
#endif

/* The exit-grid part of the kernel in one entry node's run. */
static inline float exit_sum(const float *base, size_t row, const vxt__axis *ju, const vxt__axis *kv) {
    float s = 0;
    if (ju->n == 4) {
        for (int y = 0; y < kv->n; y++) {
            const float *r = base + (kv->i0 + (size_t)y) * row + ju->i0;
            s += kv->w[y] * (ju->w[0] * r[0] + ju->w[1] * r[1] + ju->w[2] * r[2] + ju->w[3] * r[3]);
        }
        return s;
    }
    for (int y = 0; y < kv->n; y++) {
        const float *r = base + (kv->i0 + (size_t)y) * row + ju->i0;
        float rs = 0;
        for (int x = 0; x < ju->n; x++)
            rs += ju->w[x] * r[x];
        s += kv->w[y] * rs;
    }
    return s;
}

#if defined(__GNUC__)
/* cubic_sum over resident tables: every tap read, no branch, the entry
 * weights' products formed once a row (w_b w_a, the same bits as the checked
 * path's), so it adds what the checked path adds in the same order. */
static inline float cubic_sum_resident(const vxt__level *L, const vxt__entry *e, const vxt__axis ax[4],
                                       const float *base) {
    int f = e->f, g = e->g;
    size_t per = L->per_cell[f], row = L->grid[g][0], J = L->grid[f][0];
    const float *tab = base + (ax[1].i0 * J + ax[0].i0) * per + L->exit_off[f][g] + ax[3].i0 * row + ax[2].i0;
    v4f ju = {ax[2].w[0], ax[2].w[1], ax[2].w[2], ax[2].w[3]}, wx[4], acc = {0, 0, 0, 0};
    for (int y = 0; y < 4; y++)
        wx[y] = ju * ax[3].w[y];
    const v4f wa = {ax[0].w[0], ax[0].w[1], ax[0].w[2], ax[0].w[3]};
    for (int b = 0; b < 4; b++) {
        const float *rb = tab + (size_t)b * J * per;
        const v4f wab = wa * ax[1].w[b]; /* the entry weights' products, as the checked path forms them */
#pragma GCC unroll 4
        for (int a = 0; a < 4; a++) {
            const float *r = rb + (size_t)a * per;
            v4f s = load4(r) * wx[0] + load4(r + row) * wx[1] + load4(r + 2 * row) * wx[2] +
                    load4(r + 3 * row) * wx[3];
            acc += s * wab[a];
        }
    }
    return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

/* The extrapolated Catmull-Rom kernel when every axis has four taps (grids of
 * 4 nodes or more): each entry node's 4 x 4 exit block against the exit
 * weights, scaled by the entry weight, into one vector.  Resident tables read
 * every tap (cubic_sum_resident: no branches on the border kernels' zero
 * weights); checked reads skip zero-weight entry nodes so a lazy texture loads
 * no cell it does not need.  Adding a zero product leaves the sum unchanged,
 * so both answer bit for bit alike. */
static int cubic_sum(const vxt_texture *t, int l, const vxt__entry *e, const vxt__axis ax[4], int checked,
                     float *const *tabs, float *out) {
    if (!checked) {
        float sum = cubic_sum_resident(&t->lv[l], e, ax, tabs[e->f]);
        *out = sum > 0 ? sum : 0;
        return 1;
    }
    const vxt__level *L = &t->lv[l];
    int f = e->f, g = e->g;
    size_t row = L->grid[g][0], win = L->exit_off[f][g] + ax[3].i0 * row + ax[2].i0;
    v4f ju = {ax[2].w[0], ax[2].w[1], ax[2].w[2], ax[2].w[3]}, wx[4], acc = {0, 0, 0, 0};
    for (int y = 0; y < 4; y++)
        wx[y] = ju * ax[3].w[y];
    int ok = 1;
    vxt__cells_lock(t); /* through the accessor: a lazy texture's tables may be NULL */
    for (int b = 0; b < 4 && ok; b++)
        for (int a = 0; a < 4; a++) {
            float w = ax[1].w[b] * ax[0].w[a];
            if (w == 0) continue;
            const float *r = vxt__cell(t, l, f, (uint32_t)(ax[0].i0 + a), (uint32_t)(ax[1].i0 + b));
            if (!r) {
                ok = 0;
                break;
            }
            r += win;
            v4f s = load4(r) * wx[0] + load4(r + row) * wx[1] + load4(r + 2 * row) * wx[2] +
                    load4(r + 3 * row) * wx[3];
            acc += s * w;
        }
    vxt__cells_unlock(t);
    float sum = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    *out = sum > 0 ? sum : 0;
    return ok;
}
#endif

/* Quadrilinear (16 values) or extrapolated Catmull-Rom (256) over entry node
 * and exit node; `checked` reads cells through the accessor.  Both paths add
 * in the same order (exit block, then entry j, then entry k), so resident,
 * streamed and lazy textures answer bit for bit alike. */
static int lookup_level(const vxt_texture *t, int l, const vxt__entry *e, int checked, float *const *tabs,
                        float *out) {
    const vxt__level *L = &t->lv[l];
    int f = e->f, g = e->g;
    vxt__axis axes[4];
    const vxt__axis *ax = axes;
    if (l == 0 && e->have_axes)
        ax = e->ax;
    else
        vxt__pairs_axes(t, L, e, axes);
    if ((t->half || t->q8) && tabs == L->tab) { /* resident and complete: never checked */
        float sum = t->q8 ? vxt__pairs_q8_sum(t, l, e, ax) : vxt__pairs_half_sum(t, l, e, ax);
        *out = sum > 0 ? sum : 0;
        return 1;
    }
#if defined(__GNUC__)
    if (ax[0].n == 4 && ax[1].n == 4 && ax[2].n == 4 && ax[3].n == 4)
        return cubic_sum(t, l, e, ax, checked, tabs, out);
#endif
    size_t per = L->per_cell[f], row = L->grid[g][0], off = L->exit_off[f][g];
    uint32_t J = L->grid[f][0];
#if defined(__GNUC__)
    const int vec = ax[2].n == 4 && ax[3].n == 4;
    const size_t win = ax[3].i0 * row + ax[2].i0; /* the exit window's first value in a run */
    v4f wx[4];
    if (vec) {
        v4f ju = {ax[2].w[0], ax[2].w[1], ax[2].w[2], ax[2].w[3]};
        for (int y = 0; y < 4; y++)
            wx[y] = ju * ax[3].w[y];
    }
#endif
    float sum = 0;
    int ok = 1;
    if (checked) vxt__cells_lock(t);
    for (int b = 0; b < ax[1].n && ok; b++) {
        if (ax[1].w[b] == 0) continue; /* the border kernels' zero taps */
        float sb = 0;
        uint32_t k = (uint32_t)(ax[1].i0 + (size_t)b);
        for (int a = 0; a < ax[0].n; a++) {
            if (ax[0].w[a] == 0) continue;
            uint32_t j = (uint32_t)(ax[0].i0 + (size_t)a);
            const float *cell = checked ? vxt__cell(t, l, f, j, k) : tabs[f] + ((size_t)k * J + j) * per;
            if (!cell) {
                ok = 0;
                break;
            }
#if defined(__GNUC__)
            if (vec) {
                sb += ax[0].w[a] * exit_sum4(cell + off + win, row, wx);
                continue;
            }
#endif
            sb += ax[0].w[a] * exit_sum(cell + off, row, &ax[2], &ax[3]);
        }
        sum += ax[1].w[b] * sb;
    }
    if (checked) vxt__cells_unlock(t);
    *out = sum > 0 ? sum : 0; /* the cubic overshoots below 0 next to sharp edges */
    return ok;
}

/* Request the rows of a level-0 lookup at e (axes set) in table `base`. */
static void prefetch_rows(const vxt__level *L, const vxt__entry *e, const char *base, size_t size) {
    const vxt__axis *ax = e->ax;
    int f = e->f, g = e->g;
    size_t per = L->per_cell[f], row = L->grid[g][0];
    size_t first = L->exit_off[f][g] + ax[3].i0 * row + ax[2].i0;
    for (int b = 0; b < ax[1].n; b++)
        for (int a = 0; a < ax[0].n; a++) {
            size_t cell = first + ((ax[1].i0 + (size_t)b) * L->grid[f][0] + ax[0].i0 + (size_t)a) * per;
            for (int y = 0; y < ax[3].n; y++) {
                __builtin_prefetch(base + (cell + (size_t)y * row) * size);
                __builtin_prefetch(base + (cell + (size_t)y * row + ax[2].n - 1) * size);
            }
        }
}

static void prefetch(const vxt_texture *t, vxt__entry *e) {
    const vxt__level *L = &t->lv[0];
    vxt__pairs_axes(t, L, e, e->ax);
    e->have_axes = 1; /* the lookup at level 0 reuses them */
    if (t->q8)
        prefetch_rows(L, e, (const char *)L->q8[e->f], sizeof(uint8_t));
    else if (t->half)
        prefetch_rows(L, e, (const char *)L->half[e->f], sizeof(uint16_t));
    else
        prefetch_rows(L, e, (const char *)L->tab[e->f], sizeof(float));
}

/* A lit hit: the chord's weights once, and the radiance (and emission) rows
 * requested beside the tau rows, so their misses overlap instead of following. */
static void prefetch_lit(const vxt_texture *t, vxt__entry *e) {
    int w = e->face == e->f ? 0 : 1;
    prefetch(t, e);
    prefetch_rows(&t->lv[0], e, (const char *)t->rad->v[w][e->f], sizeof(float));
    if (t->rad->e[0][0]) prefetch_rows(&t->lv[0], e, (const char *)t->rad->e[w][e->f], sizeof(float));
}

/* Batch order: the pair table, then the entry cell (coarsened by 2^shift so
 * the keys stay below 2^16): rays of neighbouring entry cells share 12 of
 * their 16 entry nodes, whose exit blocks then come from cache.  Quadrilinear
 * lookups read 8 cache lines, too few for neighbours to share: sorted they
 * measured slower than prefetched (273 against 175 ns a ray), so they have
 * no order.  *param: the side of the coarsened grid and the shift. */
static uint32_t order_count(const vxt_texture *t, uint32_t *param) {
    if (t->interp != VXT_INTERP_CUBIC) return 0;
    uint32_t g = 1, shift = 0, side;
    for (int f = 0; f < VXT_FACES; f++)
        for (int e = 0; e < 2; e++)
            if (t->lv[0].grid[f][e] > g) g = t->lv[0].grid[f][e];
    while (side = (g + (1u << shift) - 1) >> shift, 15ull * side * side > 65536u) /* 64 bits: no wrap */
        shift++;
    *param = side << 8 | shift;
    return 15u * side * side;
}

static uint32_t order(const vxt_texture *t, const vxt__entry *e, uint32_t param) {
    const vxt__level *L = &t->lv[0];
    uint32_t side = param >> 8, shift = param & 255;
    int f = e->f;
    double a = e->x[0] * L->pos_scale[f][0], b = e->x[1] * L->pos_scale[f][1];
    uint32_t j = a > 0 ? (uint32_t)a >> shift : 0, k = b > 0 ? (uint32_t)b >> shift : 0;
    j = j < side ? j : side - 1;
    k = k < side ? k : side - 1;
    uint32_t pair = (uint32_t)(f * (11 - f) / 2 + e->g - f - 1); /* (0,1) -> 0 ... (4,5) -> 14 */
    return (pair * side + k) * side + j;
}

static float lookup(const vxt_texture *t, int l, const vxt__entry *e) {
    float v;
    lookup_level(t, l, e, 0, t->lv[l].tab, &v);
    return v;
}

static int lookup_checked(const vxt_texture *t, int l, const vxt__entry *e, float *out) {
    return lookup_level(t, l, e, 1, t->lv[l].tab, out);
}

/* Radiance tables are held resident and complete, as float32, at level 0. */
static float radiance(const vxt_texture *t, const vxt__entry *e, int toward_f) {
    float v;
    lookup_level(t, 0, e, 0, t->rad->v[toward_f ? 0 : 1], &v);
    return v;
}

static float emission(const vxt_texture *t, const vxt__entry *e, int toward_f) {
    float v;
    lookup_level(t, 0, e, 0, t->rad->e[toward_f ? 0 : 1], &v);
    return v;
}

#if defined(__GNUC__)
/* One exit window's 4 x 4 values of a run at r, weighted by wx. */
static inline v4f window4(const float *r, size_t row, const v4f wx[4]) {
    return load4(r) * wx[0] + load4(r + row) * wx[1] + load4(r + 2 * row) * wx[2] +
           load4(r + 3 * row) * wx[3];
}

/* cubic_sum's resident path over the tau table, one radiance table and (tc
 * not NULL) one emission table at once: the same rows of each, the same
 * weights, each sum in cubic_sum's order, so every answer is its bits; the
 * rows' addresses and weights are formed once. */
static void cubic_sum_lit(const vxt__level *L, const vxt__entry *e, const vxt__axis ax[4], const float *ta,
                          const float *tb, const float *tc, float out[3]) {
    int f = e->f, g = e->g;
    size_t per = L->per_cell[f], row = L->grid[g][0], J = L->grid[f][0];
    size_t at = (ax[1].i0 * J + ax[0].i0) * per + L->exit_off[f][g] + ax[3].i0 * row + ax[2].i0;
    v4f ju = {ax[2].w[0], ax[2].w[1], ax[2].w[2], ax[2].w[3]}, wx[4], acc = {0, 0, 0, 0}, acb = acc,
        acx = acc;
    for (int y = 0; y < 4; y++)
        wx[y] = ju * ax[3].w[y];
    ta += at;
    tb += at;
    for (int b = 0; b < 4; b++)
        for (int a = 0; a < 4; a++) {
            float w = ax[1].w[b] * ax[0].w[a];
            size_t o = ((size_t)b * J + a) * per;
            acc += window4(ta + o, row, wx) * w;
            acb += window4(tb + o, row, wx) * w;
            if (tc) acx += window4(tc + at + o, row, wx) * w;
        }
    float s[3] = {(acc[0] + acc[1]) + (acc[2] + acc[3]), (acb[0] + acb[1]) + (acb[2] + acb[3]),
                  (acx[0] + acx[1]) + (acx[2] + acx[3])};
    for (int k = 0; k < 3; k++)
        out[k] = s[k] > 0 ? s[k] : 0;
}
#endif

/* Level-0 tau and the radiance toward the end on face f (toward_f) or the
 * other, rad[0], and the emission's, rad[1] (0 without): the lookup's,
 * radiance's and emission's answers, in one pass where the float32 kernel
 * reads four taps on every axis. */
static float lookup_lit(const vxt_texture *t, const vxt__entry *e, int toward_f, float rad[2]) {
    const vxt__level *L = &t->lv[0];
#if defined(__GNUC__)
    vxt__axis axes[4];
    const vxt__axis *ax = axes;
    if (e->have_axes)
        ax = e->ax;
    else
        vxt__pairs_axes(t, L, e, axes);
    int w = toward_f ? 0 : 1;
    if (!t->half && !t->q8 && ax[0].n == 4 && ax[1].n == 4 && ax[2].n == 4 && ax[3].n == 4) {
        float out[3];
        cubic_sum_lit(L, e, ax, L->tab[e->f], t->rad->v[w][e->f], t->rad->e[0][0] ? t->rad->e[w][e->f] : NULL,
                      out);
        rad[0] = out[1];
        rad[1] = out[2];
        return out[0];
    }
#endif
    rad[0] = radiance(t, e, toward_f);
    rad[1] = t->rad->e[0][0] ? emission(t, e, toward_f) : 0;
    return lookup(t, 0, e);
}

static double dir_step(const vxt_texture *t) {
    (void)t;
    return 0; /* directions are resolved by the exit grid */
}

/* One entry node's 2 x 2 exit lines (exit block at `win` in the run) of the
 * share's blend, into part and whole; 0 if a lazy texture cannot fetch them.
 * A lazy read copies the tau values before fetching the profiles, which may
 * evict their tile. */
static int node_share(const vxt_texture *t, int f, uint32_t j, uint32_t k, size_t win, size_t row,
                      const vxt__axis *ex, const vxt__axis *ey, float wab, float xa, float xb, float *part,
                      float *whole) {
    if (wab == 0) return 1; /* adds nothing; a lazy texture need not fetch it */
    vxt__cellref c;
    if (!vxt__cell_ref(t, 0, f, j, k, &c)) return 0;
    float tau[2][2] = {{0, 0}, {0, 0}};
    for (int y = 0; y < ey->n; y++)
        for (int x = 0; x < ex->n; x++)
            tau[y][x] = vxt__cellref_at(&c, win + (size_t)y * row + (size_t)x);
    const vxt__profile *cp = vxt__cell_profiles(t, f, j, k); /* after the values: it may evict their chunk */
    if (!cp) return 0;
    for (int y = 0; y < ey->n; y++)
        for (int x = 0; x < ex->n; x++) {
            const vxt__profile *p = cp + win + (size_t)y * row + (size_t)x;
            float tw = wab * ey->w[y] * ex->w[x] * tau[y][x];
            *part += tw * (vxt__profile_at(p, xb) - vxt__profile_at(p, xa));
            *whole += tw;
        }
    return 1;
}

/* The quadrilinear axes of the lines a segment's share blends, and where
 * their exit window starts in each entry node's run (row: its width). */
static void share_axes(const vxt__level *L, const vxt__entry *e, vxt__axis ax[4], size_t *row, size_t *win) {
    int f = e->f, g = e->g;
    pairs_axis_of(L, f, 0, e->x[0], 0, &ax[0]);
    pairs_axis_of(L, f, 1, e->x[1], 0, &ax[1]);
    pairs_axis_of(L, g, 0, e->x[2], 0, &ax[2]);
    pairs_axis_of(L, g, 1, e->x[3], 0, &ax[3]);
    *row = L->grid[g][0];
    *win = L->exit_off[f][g] + ax[3].i0 * *row + ax[2].i0;
}

/* A segment of a line: the chord's tau (the file's kernel) times the share of
 * it between fractions sa < sb from the line's entry node (the pair's lower
 * face), blended over the 16 quadrilinear lines with weights w tau:
 * share = sum w tau (G(sb) - G(sa)) / sum w tau.  The share is in [0, 1],
 * additive along the line and 1 for the whole chord; blending it over the
 * 256 Catmull-Rom lines measured no better (p99 |dT| 0.0091 against 0.0112 on
 * segments of the demo cloud at 16 cells) at 7x the cost. */
static int partial(const vxt_texture *t, const vxt__entry *e, double chord, double fa, double fb,
                   float *out) {
    if (!vxt__profiles_ready(t)) return 0;
    const vxt__level *L = &t->lv[0];
    double sa = e->face == e->f ? fa : 1 - fb, sb = e->face == e->f ? fb : 1 - fa;
    float xa = (float)(sa * VXT__PROFILE_GRID), xb = (float)(sb * VXT__PROFILE_GRID);
    int f = e->f;
    vxt__axis ax[4];
    size_t row, win;
    share_axes(L, e, ax, &row, &win);
    int ok = 1;
    float part = 0, whole = 0;
    vxt__cells_lock(t);
    for (int b = 0; b < ax[1].n && ok; b++)
        for (int a = 0; a < ax[0].n && ok; a++)
            ok = node_share(t, f, (uint32_t)(ax[0].i0 + (size_t)a), (uint32_t)(ax[1].i0 + (size_t)b), win,
                            row, &ax[2], &ax[3], ax[1].w[b] * ax[0].w[a], xa, xb, &part, &whole);
    vxt__cells_unlock(t);
    if (!ok) return 0;
    double share = whole > 0 ? part / (whole * (double)VXT__PROFILE_ONE) : fb - fa;
    share = share < 0 ? 0 : share > 1 ? 1 : share;
    *out = (float)(chord * share);
    return 1;
}

/* The profiles partial will read, requested before the chord's kernel runs
 * (batch.c, lookup.c): their loads then overlap its loads. */
static void prefetch_partial(const vxt_texture *t, const vxt__entry *e) {
    if (!vxt__profiles_ready(t) || vxt__lazy_of(t)) return;
    const vxt__level *L = &t->lv[0];
    int f = e->f;
    vxt__axis ax[4];
    size_t row, win;
    share_axes(L, e, ax, &row, &win);
    for (int b = 0; b < ax[1].n; b++)
        for (int a = 0; a < ax[0].n; a++) {
            size_t cell = ((ax[1].i0 + (size_t)b) * L->grid[f][0] + ax[0].i0 + (size_t)a) * L->per_cell[f];
            const vxt__profile *cp = t->prof[f] + cell + win;
            for (int y = 0; y < ax[3].n; y++) {
                __builtin_prefetch(cp + (size_t)y * row);
                __builtin_prefetch(cp + (size_t)y * row + ax[2].n - 1);
            }
        }
}

/* Lines are not indexed by direction: traced in object space. */
static int dir_entry(const vxt_texture *t, int face, double u, double v, const double d[3], vxt__entry *e) {
    double p[3], w[3];
    if (!vxt__face_line(t, face, u, v, d, p, w)) return 0;
    p[face / 2] = t->faces[face].origin[face / 2];
    memset(e, 0, sizeof *e);
    e->exit_face = -1;
    e->faces_on = vxt__entry_at(t, p, w, p, w, &e->face, &e->u, &e->v, e->loc);
    double te = vxt__exit_distance(t->lo, t->hi, p, w);
    e->t0 = 0;
    e->t1 = te;
    coords(t, p, w, w, 0, te, e);
    return 1;
}

const vxt__kind vxt__kind_pairs = {
    .name = "pairs",
    .format_minor = 2,
    .budget_codec = VXT__CODEC_QUANT_RC,
    .layout_level = layout_level,
    .dir_entry = dir_entry,
    .coords = coords,
    .lookup = lookup,
    .lookup_checked = lookup_checked,
    .radiance = radiance,
    .emission = emission,
    .lookup_lit = lookup_lit,
    .prefetch = prefetch,
    .prefetch_lit = prefetch_lit,
    .prefetch_partial = prefetch_partial,
    .order_count = order_count,
    .order = order,
    .partial = partial,
    .dir_step = dir_step,
    .bake_begin = vxt__pairs_bake_begin,
    .bake_cell = vxt__pairs_bake_cell,
    .bake_end = vxt__pairs_bake_end,
    .bake_profiles = vxt__pairs_bake_profiles,
    .bake_radiance = vxt__pairs_bake_radiance,
    .taps = vxt__pairs_taps,
    .tap_value = vxt__pairs_tap_value,
    .default_levels = vxt__pairs_default_levels,
    .default_tile = vxt__pairs_default_tile,
    .build_level = vxt__pairs_build_level,
    .rules = &vxt__pairs_rules,
};
