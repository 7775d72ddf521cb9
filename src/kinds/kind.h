/* The table seam: what a table kind (per-face direction tables, face-pair
 * tables) implements so that the baker, the writer, the readers, the levels
 * builder and the lookups need not know which kind a texture holds.
 *
 * Storage is shared by every kind: each face has a J x K grid of spatial
 * samples, and each spatial sample a run of per_cell values (its "cell").
 * What those values mean, how a line finds them and how they are baked is the
 * kind's business. */
#ifndef VXT_KIND_H
#define VXT_KIND_H

#include "internal.h"

/* One axis of an interpolation kernel: `n` weights on consecutive samples
 * from `i0` (n = 2 linear, 4 cubic). */
typedef struct vxt__axis {
    size_t i0;
    int n;
    float w[4];
} vxt__axis;

/* Where a world ray meets the box and the table coordinates of its line. */
typedef struct vxt__entry {
    int face, faces_on; /* where the ray enters */
    double u, v, t0, t1, loc[3];
    double dn[3];      /* object-space unit direction */
    double p0[3], len; /* object-space point at t0 and the chord's object-space length */
    int exit_face;     /* the face the clip leaves by (a hint; -1 if none) */
    /* the table that holds its line: face f (the face-pair kind: the lower
     * face of the pair, exit face g), and coordinates x: per-face (u, v, level-0
     * direction a, b); face pairs (u, v on f, u, v on g) */
    int f, g;
    double x[4];
    /* the level-0 kernel axes, when a batch's prefetch already computed them
     * (have_axes; 0 from vxt__ray_entry): the lookup then reuses them */
    int have_axes;
    vxt__axis ax[4];
} vxt__entry;

struct vxt__tap;
struct vxt__kind_rules;
struct vxt__lit_in; /* below: what a line's radiance is integrated with */

typedef struct vxt__kind {
    const char *name;
    /* The container minor version its files need (format-spec 11: files that
     * 1.1 readers can read stay 1.1 files). */
    int format_minor;
    /* Non-zero: a ray may be read at its exit end when it leaves more
     * obliquely than it entered (format-spec 7.3; per-face tables). */
    int oblique_exits;
    /* The codec an error budget (max_error > 0) writes: VXT__CODEC_QUADTREE
     * (its opacity twin by metric) or VXT__CODEC_QUANT_RC. */
    uint32_t budget_codec;
    /* Values per spatial sample of level l (L->per_cell, L->exit_off), once its
     * grids are known. */
    void (*layout_level)(vxt_texture *t, int l);
    /* Table coordinates of object-space line o + s d entering at s = t0 and
     * leaving at s = t1 (dn: d normalized); e->face, u, v, loc are set. */
    void (*coords)(const vxt_texture *t, const double o[3], const double d[3], const double dn[3], double t0,
                   double t1, vxt__entry *e);
    /* vxt_lookup_dir: the table coordinates of the line along face-local
     * direction d from face point (u, v); 0 if d has no inward length. */
    int (*dir_entry)(const vxt_texture *t, int face, double u, double v, const double d[3], vxt__entry *e);
    /* Chord optical depth at level l from complete, resident tables. */
    float (*lookup)(const vxt_texture *t, int l, const vxt__entry *e);
    /* The same through vxt__cell (streams, lazy reads); 0 if a value is missing. */
    int (*lookup_checked)(const vxt_texture *t, int l, const vxt__entry *e, float *out);
    /* tau between fractions fa < fb of e's chord (from its entry; chord: its
     * tau) from the texture's depth profiles; 0 when it has none (NULL: the
     * kind has none). */
    int (*partial)(const vxt_texture *t, const vxt__entry *e, double chord, double fa, double fb, float *out);
    /* Radiance tables (format-spec 16): S toward the end of e's line on face
     * e->f (toward_f) or on its other face, blended as lookup blends tau at
     * level 0 (NULL: the kind stores none). */
    float (*radiance)(const vxt_texture *t, const vxt__entry *e, int toward_f);
    /* The same of the emission tables (format-spec 16.4; the texture has them). */
    float (*emission)(const vxt_texture *t, const vxt__entry *e, int toward_f);
    /* Level-0 lookup and radiance(t, e, toward_f) together from complete
     * resident tables, the same answers (NULL: the kind has no radiance). */
    float (*lookup_lit)(const vxt_texture *t, const vxt__entry *e, int toward_f, float rad[2]);
    /* Start fetching the level-0 table rows a lookup at e will read (complete
     * resident tables; NULL: the kind does not prefetch). */
    void (*prefetch)(const vxt_texture *t, vxt__entry *e);
    /* The same for a lit hit: the rows of the radiance table it will read too
     * (NULL: the kind has no radiance). */
    void (*prefetch_lit)(const vxt_texture *t, vxt__entry *e);
    /* Start fetching the depth profiles a partial at e will read (NULL: none). */
    void (*prefetch_partial)(const vxt_texture *t, const vxt__entry *e);
    /* Batches (batch.c): order(t, e, param) is a locality key below
     * order_count(t, &param); lookups in rising key order read table rows the
     * previous ones left in cache (order_count NULL or 0: batches keep the
     * callers' order).  Only kinds whose level-0 lookup and partial read
     * nothing of an entry but f, g, face, x and have_axes have one: a sorted
     * batch keeps those alone. */
    uint32_t (*order_count)(const vxt_texture *t, uint32_t *param);
    uint32_t (*order)(const vxt_texture *t, const vxt__entry *e, uint32_t param);
    /* Direction step of level 0 in radians for footprint selection (0: the
     * kind's directions are resolved by its spatial grid). */
    double (*dir_step)(const vxt_texture *t);
    /* Baking: a context built once (directions, node points), then every
     * value of one level-0 spatial sample. */
    vxt_result (*bake_begin)(const vxt_texture *t, void **ctx);
    void (*bake_cell)(const vxt_texture *t, const void *ctx, const vxt_source *src, int f, uint32_t j,
                      uint32_t k, float *out);
    void (*bake_end)(const vxt_texture *t, void *ctx);
    /* The depth profiles of one level-0 spatial sample's lines, within eps in
     * tau (NULL: the kind stores none); left: the profiles of the sample before
     * it in its tile row, whose knot positions it reuses where they fit, or
     * NULL. */
    void (*bake_profiles)(const vxt_texture *t, const void *ctx, const vxt_source *src, int f, uint32_t j,
                          uint32_t k, double eps, const struct vxt__profile *left, struct vxt__profile *out);
    /* The radiance of one level-0 spatial sample's lines in in->steps steps:
     * out[0] toward the line's end on face f, out[1] toward its other end,
     * out[2], out[3] the emission's the same way (with in->emission) (NULL:
     * the kind stores none). */
    void (*bake_radiance)(const vxt_texture *t, const void *ctx, const vxt_source *src, int f, uint32_t j,
                          uint32_t k, const struct vxt__lit_in *in, float *const out[4]);
    /* The level-0 samples a lookup at e blends and their weights (at most
     * VXT__MAX_TAPS), from the geometry alone, and the exact value a bake
     * stores at one (ctx from bake_begin): how the resolution search estimates
     * a grid's error without baking it. */
    int (*taps)(const vxt_texture *t, const vxt__entry *e, struct vxt__tap *taps);
    double (*tap_value)(const vxt_texture *t, const void *ctx, const vxt_source *src, int f,
                        const struct vxt__tap *tap);
    /* Levels: the default count for level 0's geometry, and level l
     * prefiltered from level l - 1 (its tables allocated, format-spec 4.3). */
    int (*default_levels)(const vxt_texture *t);
    /* The tile edge a bake gets when its options leave it 0 (level 0's face
     * grids and the budget set, the levels not yet laid out). */
    uint32_t (*default_tile)(const vxt_texture *t);
    vxt_result (*build_level)(vxt_texture *t, int l, vxt_diag *diag);

    /* What only the kind knows about options, files and sizes. */
    const struct vxt__kind_rules *rules;
} vxt__kind;

/* The kind's answers to the questions the options, the container, the
 * resolution search, the export and the public samplers ask (kind_face_rules.c,
 * pairs_rules.c), so that none of them tests which kind a texture holds. */
typedef struct vxt__kind_rules {
    /* Bake options the kind refuses (angles, layout, lines_once); VXT_OK or
     * the failure through diag. */
    vxt_result (*check_options)(const vxt_bake_options *opt, vxt_diag *diag);
    /* TEXR's angle counts and layout (format-spec 4.1) as the kind needs
     * them: 0, or 1 with the reason in msg. */
    int (*check_texr)(uint32_t na, uint32_t nb, uint32_t layout, char *msg, size_t n);
    /* The faces' grids, once FACE is read: 0, or 1 with the reason (NULL:
     * any grids). */
    int (*check_faces)(const vxt_texture *t, char *msg, size_t n);
    /* What the kind takes from the options into a bake's geometry: direction
     * samples, oblique exits. */
    void (*bake_setup)(vxt_texture *t, const vxt_bake_options *opt);
    /* Level-0 values of a bake with c[i] spatial cells along box axis i at
     * `angles` (the options' layout), and a proxy for its coded size. */
    void (*estimate)(const double c[3], const vxt_bake_options *opt, int angles, double *values,
                     double *cost);
    /* The resolution search's ladders (autores.c), and the words that name
     * a choice in its metadata ("16 cells, face pairs, codec 5"). */
    const int *search_cells, *search_angles;
    size_t search_cells_n, search_angles_n;
    /* an estimate within search_near x the target may still pass once
     * written; search_stalls: more cells stop paying once the directions
     * hold the error up */
    double search_near;
    int search_stalls;
    void (*describe)(char *buf, size_t n, int cells, int angles);
    /* The index in a spatial sample's run of table sample (a, b) of
     * vxt_sample_at (format-spec 4.2): 0 if out of range. */
    int (*sample_index)(const vxt__level *L, int face, uint32_t a, uint32_t b, size_t *s);
    /* Where vxt_sample_line's line from node (ja, ka) of face fa to node
     * (jb, kb) of face fb is stored: vxt_sample_at's face, j, k and a (b 0);
     * 0 if out of range (NULL: the kind stores no lines by their ends). */
    int (*line_sample)(const vxt__level *L, int fa, uint32_t ja, uint32_t ka, int fb, uint32_t jb,
                       uint32_t kb, int *face, uint32_t *j, uint32_t *k, uint32_t *a);
    /* The export's layers (which faces each holds) and image size. */
    void (*export_layers)(const vxt__level *L, vxt_export_layout *o);
    /* Hold resident complete tables as binary16, or in 8 bits (NULL: the kind cannot). */
    vxt_result (*hold_half)(vxt_texture *t, vxt_diag *diag);
    vxt_result (*hold_q8)(vxt_texture *t, vxt_diag *diag);
} vxt__kind_rules;

extern const vxt__kind vxt__kind_face;  /* hemi-oct and paper direction tables (kind_face.c) */
extern const vxt__kind vxt__kind_pairs; /* face-pair tables over lines (kind_pairs.c) */
extern const vxt__kind_rules vxt__face_rules, vxt__pairs_rules;

/* A TEXR.param / vxt_param value that names a kind. */
static inline int vxt__param_known(uint32_t p) {
    return p <= VXT_PARAM_PAIRS;
}
static inline const vxt__kind *vxt__kind_for(vxt_param p) {
    return p == VXT_PARAM_PAIRS ? &vxt__kind_pairs : &vxt__kind_face;
}
static inline const vxt__kind *vxt__kind_of(const vxt_texture *t) {
    return vxt__kind_for(t->param);
}
/* The container minor version a texture needs. */
static inline int vxt__format_minor(const vxt_texture *t) {
    if (t->rad && t->rad->e[0][0]) { /* emission tables: 1.8; in 16-bit codes or coloured, 1.9 */
        const vxt__radiance *R = t->rad;
        int codes = R->e_budget == 0 && !R->e_float32;
        return codes || vxt__emission_colored(R) ? 9 : 8;
    }
    if (t->rad) return 7;                                                  /* radiance tables: 1.7 */
    if (t->max_error > 0 && t->error_metric == VXT_ERROR_SCALES) return 6; /* metric 2: 1.6 */
    if (t->sketch || t->light) return 5; /* the density sketch, the light volume: 1.5 */
    if (t->max_error > 0 && vxt__kind_of(t)->budget_codec == VXT__CODEC_QUANT_RC)
        return 4; /* codec 5 chunks, whose predictors may be 1.4's 10-12 */
    return t->profiles ? 3 : vxt__kind_of(t)->format_minor; /* depth profiles: 1.3 */
}

/* Per-face files with the oblique-exits feature: the sine of the angle to its
 * exit face's plane below which a ray leaving more obliquely than it entered
 * is read at its exit end (sin 10 degrees; format-spec 7.3). */
#define VXT__OBLIQUE_EXIT 0.17364817766693033
/* A world ray or segment (seg_end 1; INFINITY: a ray) from inside the box
 * that runs toward a light volume's light to the box's exit: 1 and its tau
 * from the volume (format-spec 15.3), else 0 (lookup.c). */
int vxt__light_shadow(const vxt_texture *t, const double origin[3], const double dir[3], double seg_end,
                      double *tau);
/* Where a world ray meets the box and its table coordinates (lookup.c). */
int vxt__ray_entry(const vxt_texture *t, const double origin[3], const double dir[3], vxt__entry *e);
/* A ray's unit direction in object space, as vxt__ray_entry forms e->dn (lookup.c). */
void vxt__object_dir(const vxt_texture *t, const double dir[3], double dn[3]);
/* The fractions [fa, fb] of e's chord (from its entry) that a query from
 * s = 0 to s = seg_end along it covers (INFINITY: a ray; 1: a segment). */
void vxt__chord_span(const vxt__entry *e, double seg_end, double *fa, double *fb);
/* A whole chord's radiance from outside (lookup.c; t has radiance tables):
 * S from the tables capped, lit, plus the emission (pre: S and the emission
 * already blended, lookup_lit's rad; NULL: blended here). */
void vxt__chord_radiance(const vxt_texture *t, const vxt__entry *e, double chord, const float *pre,
                         double rgb[3]);
/* tau of that part of the chord: the kind's depth profiles when the texture
 * has them (flags |= VXT_HIT_PROFILE), else the chord's share (exact for
 * uniform density; VXT_HIT_ESTIMATE). */
double vxt__chord_part(const vxt_texture *t, const vxt__entry *e, double chord, double fa, double fb,
                       unsigned *flags);
/* A per-face table's coordinates: face point (u, v), direction sample
 * (fa, fb) of level 0. */
static inline void vxt__face_entry(int face, double u, double v, double fa, double fb, vxt__entry *e) {
    e->f = face;
    e->g = -1;
    e->have_axes = 0;
    e->x[0] = u;
    e->x[1] = v;
    e->x[2] = fa;
    e->x[3] = fb;
}
/* vxt_texture_hold_half for face pairs (pairs_half.c). */
vxt_result vxt__pairs_hold_half(vxt_texture *t, vxt_diag *diag);
/* vxt_texture_hold(VXT_RESIDENT_Q8) for face pairs, and its kernel before the
 * clamp at 0 (pairs_q8.c). */
vxt_result vxt__pairs_hold_q8(vxt_texture *t, vxt_diag *diag);
float vxt__pairs_q8_sum(const vxt_texture *t, int l, const vxt__entry *e, const vxt__axis ax[4]);
/* Face-pair tables: the cells along each box axis, from the face grids; 0 if
 * two faces that meet at an edge disagree about its nodes (pairs_geometry.c). */
int vxt__pairs_axis_counts(const vxt_texture *t, uint32_t cells[3]);
/* The box axis a face's S (e = 0) or Up (e = 1) runs along, and its sign. */
void vxt__pairs_face_axis(const vxt_face_info *F, int e, int *axis, int *sign);
/* The face-pair kernel on level l's tables held as binary16 (pairs_half.c),
 * before the clamp at 0: Catmull-Rom where every axis has four taps, else
 * each tap of nonzero weight. */
float vxt__pairs_half_sum(const vxt_texture *t, int l, const vxt__entry *e, const vxt__axis ax[4]);

/* A table sample a lookup blends: spatial sample (j, k) and direction sample
 * (a, b), or for face pairs exit node (a, b) of face g. */
#define VXT__MAX_TAPS 256
typedef struct vxt__tap {
    uint32_t j, k, a, b;
    float w;
    int g;
} vxt__tap;
/* The per-face kind's taps (16 bilinear, 64 cubic; face_bake.c). */
int vxt__lookup_taps(const vxt_texture *t, int face, double u, double v, double fa, double fb,
                     vxt__tap taps[64]);
/* The exact optical depth a bake stores at level-0 sample (f, j, k) along
 * face-local unit direction dl. */
double vxt__sample_tau(const vxt_texture *t, const vxt_source *src, int f, uint32_t j, uint32_t k,
                       const double dl[3]);

/* Linear weights at fractional sample coordinate f of an axis of `count`
 * samples, clamped to the table (NaN clamps low). */
static inline void vxt__axis_linear(double f, uint32_t count, vxt__axis *a) {
    a->n = 2;
    a->w[2] = a->w[3] = 0;
    if (count < 2) {
        a->i0 = 0;
        a->n = 1;
        a->w[0] = 1;
        a->w[1] = 0;
        return;
    }
    double top = (double)(count - 1);
    if (!(f > 0)) f = 0;
    if (f >= top) {
        a->i0 = count - 2;
        a->w[0] = 0;
        a->w[1] = 1;
        return;
    }
    size_t i = (size_t)f;
    float x = (float)(f - (double)i);
    a->i0 = i;
    a->w[0] = 1 - x;
    a->w[1] = x;
}

/* Catmull-Rom weights keeping third order at the borders: the missing
 * neighbour is extrapolated, p[-1] = 3 p[0] - 3 p[1] + p[2] (and likewise past
 * the end), folded into the weights of four consecutive samples.  Axes of
 * fewer than 4 samples fall back to linear. */
static inline void vxt__axis_cubic_extrap(double f, uint32_t count, vxt__axis *a) {
    if (count < 4) {
        vxt__axis_linear(f, count, a);
        return;
    }
    double top = (double)(count - 1);
    if (!(f > 0)) f = 0;
    if (f > top) f = top;
    size_t i = (size_t)f;
    if (i > count - 2) i = count - 2;
    float x = (float)(f - (double)i), x2 = x * x, x3 = x2 * x;
    float wm = 0.5f * (-x3 + 2 * x2 - x), w0 = 0.5f * (3 * x3 - 5 * x2 + 2),
          w1 = 0.5f * (-3 * x3 + 4 * x2 + x), w2 = 0.5f * (x3 - x2);
    a->n = 4;
    if (i == 0) {
        a->i0 = 0;
        a->w[0] = w0 + 3 * wm;
        a->w[1] = w1 - 3 * wm;
        a->w[2] = w2 + wm;
        a->w[3] = 0;
    } else if (i == count - 2) {
        a->i0 = count - 4;
        a->w[0] = 0;
        a->w[1] = wm + w2;
        a->w[2] = w0 - 3 * w2;
        a->w[3] = w1 + 3 * w2;
    } else {
        a->i0 = i - 1;
        a->w[0] = wm;
        a->w[1] = w0;
        a->w[2] = w1;
        a->w[3] = w2;
    }
}

/* The per-face kind's bake and exact taps (face_bake.c): its bake_begin,
 * bake_cell, bake_end, taps, tap_value, default_levels and default_tile. */
vxt_result vxt__face_bake_begin(const vxt_texture *t, void **ctx);
void vxt__face_bake_cell(const vxt_texture *t, const void *ctx, const vxt_source *src, int f, uint32_t j,
                         uint32_t k, float *out);
void vxt__face_bake_end(const vxt_texture *t, void *ctx);
int vxt__face_taps(const vxt_texture *t, const vxt__entry *e, vxt__tap *out);
double vxt__face_tap_value(const vxt_texture *t, const void *ctx, const vxt_source *src, int f,
                           const vxt__tap *tp);
/* Its defaults for a bake: levels and tile size. */
int vxt__face_default_levels(const vxt_texture *t);
uint32_t vxt__face_default_tile(const vxt_texture *t);

/* Face pairs' bake, exact taps and coarse levels (pairs_bake.c): the kind's
 * bake_begin, bake_cell, bake_end, bake_profiles, taps, tap_value and build_level. */
int vxt__pairs_taps(const vxt_texture *t, const vxt__entry *e, vxt__tap *out);
/* The baker's defaults for face pairs (pairs_bake.c): levels and tile size. */
int vxt__pairs_default_levels(const vxt_texture *t);
uint32_t vxt__pairs_default_tile(const vxt_texture *t);
vxt_result vxt__pairs_bake_begin(const vxt_texture *t, void **out);
void vxt__pairs_bake_cell(const vxt_texture *t, const void *ctx, const vxt_source *src, int f, uint32_t j,
                          uint32_t k, float *out);
void vxt__pairs_bake_end(const vxt_texture *t, void *ctx);
void vxt__pairs_bake_profiles(const vxt_texture *t, const void *ctx, const vxt_source *src, int f, uint32_t j,
                              uint32_t k, double eps, const struct vxt__profile *left,
                              struct vxt__profile *out);
double vxt__pairs_tap_value(const vxt_texture *t, const void *ctx, const vxt_source *src, int f,
                            const vxt__tap *tp);
vxt_result vxt__pairs_build_level(vxt_texture *t, int l, vxt_diag *diag);
/* The most steps a line's radiance is integrated in (radiance.h). */
#define VXT__RADI_STEPS_MAX 4096
/* What a line's radiance is integrated with: light_T(light, p) the light's
 * transmittance at object point p; emission (NULL: none) times its scale. */
struct vxt__lit_in {
    int steps;
    double (*light_T)(const void *light, const double p[3]);
    const void *light;
    const vxt_source *emission;
    double emission_scale;
};
typedef struct vxt__lit_in vxt__lit_in;
void vxt__pairs_bake_radiance(const vxt_texture *t, const void *ctx, const vxt_source *src, int f, uint32_t j,
                              uint32_t k, const vxt__lit_in *in, float *const out[4]);

#endif
