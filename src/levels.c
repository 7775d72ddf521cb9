/* Levels of detail: each coarse level is prefiltered from the next finer one.
 *
 * A coarse sample stands for the rays of its footprint, so it holds the
 * footprint's mean transmittance, stored as optical depth:
 *   tau_c = -log sum_i w_i exp(-tau_i),
 * with w the coarse sample's tent (hat) function over the fine samples along
 * each of the four axes (two spatial, two directional).  The tent is separable
 * and the mean is linear in transmittance, so the 4D filter is four 1D passes;
 * each pass works in log space (offset by the smallest tau it sees) so that
 * optically thick footprints neither underflow nor lose precision. */
#include "internal.h"

#include <math.h>

typedef struct tap {
    uint32_t first, count; /* into the weights of one output sample */
} tap;

typedef struct axis_filter {
    tap *taps;       /* per output sample */
    uint32_t *index; /* fine sample of each weight */
    double *w;       /* weights, summing to 1 per output sample */
    uint32_t n_in, n_out;
} axis_filter;

static void axis_filter_free(const vxt_allocator *a, axis_filter *af) {
    vxt__free(a, af->taps);
    vxt__free(a, af->index);
    vxt__free(a, af->w);
}

/* Tent weights from n_in fine to n_out coarse samples.  `centres`: samples at
 * (i + 1/2) / n, else at i / (n - 1) (nodes and direction samples). */
static vxt_result axis_filter_make(const vxt_allocator *a, uint32_t n_in, uint32_t n_out, int centres,
                                   axis_filter *af) {
    memset(af, 0, sizeof *af);
    af->n_in = n_in;
    af->n_out = n_out;
    double r = centres ? (double)n_in / n_out : (n_out > 1 ? (double)(n_in - 1) / (n_out - 1) : n_in);
    if (r < 1) r = 1;
    uint32_t most = (uint32_t)(2 * r) + 3;
    af->taps = vxt__calloc(a, n_out, sizeof *af->taps);
    af->index = vxt__calloc(a, (size_t)n_out * most, sizeof *af->index);
    af->w = vxt__calloc(a, (size_t)n_out * most, sizeof *af->w);
    if (!af->taps || !af->index || !af->w) return VXT_ERR_NOMEM;
    uint32_t used = 0;
    for (uint32_t c = 0; c < n_out; c++) {
        double x;
        if (n_in == n_out)
            x = c;
        else if (centres)
            x = (c + 0.5) * r - 0.5;
        else
            x = n_out > 1 ? c * r : 0.5 * (n_in - 1);
        af->taps[c].first = used;
        double sum = 0;
        if (n_in == n_out) { /* unchanged axis: the sample itself */
            af->index[used] = c;
            af->w[used++] = 1;
            sum = 1;
        } else {
            long lo = (long)ceil(x - r), hi = (long)floor(x + r);
            for (long i = lo; i <= hi; i++) {
                double w = 1 - fabs((double)i - x) / r;
                if (i < 0 || i >= (long)n_in || w <= 0) continue; /* the footprint is cut by the border */
                af->index[used] = (uint32_t)i;
                af->w[used++] = w;
                sum += w;
            }
        }
        af->taps[c].count = used - af->taps[c].first;
        for (uint32_t i = af->taps[c].first; i < used; i++)
            af->w[i] /= sum;
    }
    return VXT_OK;
}

/* One pass over [outer][n_in][inner] into [outer][n_out][inner]. */
static void filter_pass(const float *in, float *out, size_t outer, size_t inner, const axis_filter *af) {
    for (size_t o = 0; o < outer; o++) {
        const float *src = in + o * af->n_in * inner;
        float *dst = out + o * af->n_out * inner;
        for (uint32_t c = 0; c < af->n_out; c++) {
            const tap *tp = &af->taps[c];
            for (size_t x = 0; x < inner; x++) {
                double m = INFINITY;
                for (uint32_t i = 0; i < tp->count; i++) {
                    double v = src[(size_t)af->index[tp->first + i] * inner + x];
                    if (v < m) m = v;
                }
                double sum = 0;
                for (uint32_t i = 0; i < tp->count; i++) {
                    double v = src[(size_t)af->index[tp->first + i] * inner + x];
                    sum += af->w[tp->first + i] * exp(m - v);
                }
                double tau = m - log(sum);
                dst[(size_t)c * inner + x] = (float)(tau > 0 ? tau : 0);
            }
        }
    }
}

int vxt__default_levels(const vxt_texture *t) {
    if (t->param == VXT_PARAM_PAIRS) return 1; /* their prefilter is not written yet */
    int nodes = t->layout == VXT_LAYOUT_NODES;
    uint32_t na = t->lv[0].na, cells = 0;
    for (int f = 0; f < VXT_FACES; f++)
        for (int e = 0; e < 2; e++) {
            uint32_t c = t->faces[f].grid[e] - (nodes ? 1 : 0);
            if (c > cells) cells = c;
        }
    int count = 1; /* the halving rule of vxt__texture_prepare, on the largest axis */
    while (count < VXT__MAX_LEVELS && na > 3 && cells > 2) {
        na = (na - 1 + 1) / 2 + 1;
        cells = (cells + 1) / 2;
        count++;
    }
    return count;
}

static vxt_result build_level(vxt_texture *t, int l, vxt_diag *diag) {
    const vxt__level *P = &t->lv[l - 1];
    vxt__level *L = &t->lv[l];
    int centres = t->layout == VXT_LAYOUT_CENTRES;
    vxt_result r = VXT_OK;
    for (int f = 0; f < VXT_FACES && r == VXT_OK; f++) {
        uint32_t J = P->grid[f][0], K = P->grid[f][1], Jc = L->grid[f][0], Kc = L->grid[f][1];
        axis_filter fa, fb, fj, fk;
        memset(&fa, 0, sizeof fa);
        fb = fj = fk = fa;
        size_t n1 = (size_t)K * J * P->nb * L->na, n2 = (size_t)K * J * L->nb * L->na,
               n3 = (size_t)K * Jc * L->nb * L->na;
        float *t1 = vxt__malloc(t->ap, n1 * sizeof(float)), *t2 = vxt__malloc(t->ap, n2 * sizeof(float)),
              *t3 = vxt__malloc(t->ap, n3 * sizeof(float));
        if (!t1 || !t2 || !t3 || axis_filter_make(t->ap, P->na, L->na, 0, &fa) != VXT_OK ||
            axis_filter_make(t->ap, P->nb, L->nb, 0, &fb) != VXT_OK ||
            axis_filter_make(t->ap, J, Jc, centres, &fj) != VXT_OK ||
            axis_filter_make(t->ap, K, Kc, centres, &fk) != VXT_OK) {
            r = vxt__fail(diag, VXT_ERR_NOMEM, "out of memory building level %d", l);
        } else {
            size_t per_in = (size_t)L->nb * L->na;
            filter_pass(P->tab[f], t1, (size_t)K * J * P->nb, 1, &fa); /* a */
            filter_pass(t1, t2, (size_t)K * J, L->na, &fb);            /* b */
            filter_pass(t2, t3, K, per_in, &fj);                       /* j */
            filter_pass(t3, L->tab[f], 1, (size_t)Jc * per_in, &fk);   /* k */
            if (t->type == VXT_SAMPLE_F16) { /* keep in memory what a reader decodes */
                size_t n = vxt__level_face_values(L, f);
                for (size_t i = 0; i < n; i++)
                    L->tab[f][i] = vxt__f16_to_f32(vxt__f32_to_f16(L->tab[f][i]));
            }
        }
        vxt__free(t->ap, t1);
        vxt__free(t->ap, t2);
        vxt__free(t->ap, t3);
        axis_filter_free(t->ap, &fa);
        axis_filter_free(t->ap, &fb);
        axis_filter_free(t->ap, &fj);
        axis_filter_free(t->ap, &fk);
    }
    return r;
}

vxt_result vxt__build_levels(vxt_texture *t, int count, vxt_diag *diag) {
    if (count < 0 || count > VXT__MAX_LEVELS)
        return vxt__fail(diag, VXT_ERR_INVALID_ARG, "levels = %d: expected 0 (default) .. %d", count,
                         VXT__MAX_LEVELS);
    for (int l = 1; l < VXT__MAX_LEVELS; l++)
        for (int f = 0; f < VXT_FACES; f++) {
            vxt__free(t->ap, t->lv[l].tab[f]);
            t->lv[l].tab[f] = NULL;
        }
    /* a file's chunk index no longer describes these levels */
    vxt__free(t->ap, t->chunks);
    t->chunks = NULL;
    t->chunk_count = 0;
    if (t->param == VXT_PARAM_PAIRS && count > 1)
        return vxt__fail(diag, VXT_ERR_UNSUPPORTED,
                         "levels = %d: coarse levels of face-pair tables are not implemented yet", count);
    t->level_count = count ? count : vxt__default_levels(t);
    if (!vxt__texture_prepare(t)) return vxt__fail(diag, VXT_ERR_INVALID_ARG, "levels: invalid geometry");
    for (int l = 1; l < t->level_count; l++) {
        for (int f = 0; f < VXT_FACES; f++) {
            uint64_t n = vxt__level_face_values(&t->lv[l], f);
            t->lv[l].tab[f] = vxt__malloc(t->ap, (size_t)n * sizeof(float));
            if (!t->lv[l].tab[f])
                return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for level %d face %d", l, f);
        }
        vxt_result r = build_level(t, l, diag);
        if (r != VXT_OK) return r;
    }
    return VXT_OK;
}

vxt_result vxt_texture_build_levels(vxt_texture *t, int count, vxt_diag *diag) {
    if (!t) return vxt__fail(diag, VXT_ERR_INVALID_ARG, "texture is NULL");
    if (vxt__incomplete(t))
        return vxt__fail(diag, VXT_ERR_INVALID_ARG, "levels: the texture is lazy or still streaming");
    if (t->dont_care_held)
        return vxt__fail(diag, VXT_ERR_UNSUPPORTED,
                         "levels: the file stores each line once, so its tables hold arbitrary values where "
                         "the line is stored at its other end; rebuild levels from a bake");
    vxt__free(t->ap, (void *)t->ready); /* a finished stream's flags index the old chunks */
    t->ready = NULL;
    vxt_result r = vxt__build_levels(t, count, diag);
    if (r != VXT_OK) { /* leave a valid single-level texture */
        for (int l = 1; l < VXT__MAX_LEVELS; l++)
            for (int f = 0; f < VXT_FACES; f++) {
                vxt__free(t->ap, t->lv[l].tab[f]);
                t->lv[l].tab[f] = NULL;
            }
        t->level_count = 1;
        vxt__texture_prepare(t);
    }
    return r;
}
