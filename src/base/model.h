/* The in-memory model of a texture -- struct vxt_texture; its public calls are
 * texture.c: box geometry (faces.c), levels, a handle on its reader state and
 * the cell accessor (store.c), and what the baker, levels builder and
 * lines-once rule share.  Low in the include order (internal.h holds it), so
 * it includes nothing of the library above alloc.h and bytes.h. */
#ifndef VXT_MODEL_H
#define VXT_MODEL_H

#include "alloc.h"
#include "bytes.h"

#include <math.h>

#define VXT_FACES 6

/* ---- geometry (faces.c) ---- */
/* Canonical frames of the six faces of box [lo, hi] (face 2a: min side of
 * axis a, N = +e_a; face 2a+1: max side, N = -e_a). */
void vxt__face_frames(const double lo[3], const double hi[3], vxt_face_info faces[6]);
/* Distance from p (inside or on the box) along d to the box exit. */
double vxt__exit_distance(const double lo[3], const double hi[3], const double p[3], const double d[3]);
/* Clip o + t d (any d) to the box: returns 0 if the line misses, else the
 * parameter interval [*t0, *t1]. */
int vxt__clip_box(const double lo[3], const double hi[3], const double o[3], const double d[3], double *t0,
                  double *t1);
/* The same, and the faces the clip enters and leaves by (-1 along no axis:
 * a ray parallel to every slab it is inside of). */
int vxt__clip_box_axes(const double lo[3], const double hi[3], const double o[3], const double d[3],
                       double *t0, double *t1, int *in, int *out);
/* Invert a 3x4 affine map; returns 0 if singular or not finite. */
int vxt__affine_invert(const double m[12], double out[12]);

/* ---- the texture ---- */
#define VXT__MAX_LEVELS            16
#define VXT__FEATURE_LINES_ONCE    1u  /* header.required_features bit 0 (format-spec section 7.1) */
#define VXT__FEATURE_OBLIQUE_EXITS 1u  /* header.optional_features bit 0 (format-spec section 7.3) */
#define VXT__FEATURE_PROFILES      2u  /* header.optional_features bit 1 (format-spec section 13) */
#define VXT__FEATURE_SKETCH        4u  /* header.optional_features bit 2 (format-spec section 14) */
#define VXT__FEATURE_LIGHT         8u  /* header.optional_features bit 3 (format-spec section 15) */
#define VXT__FEATURE_RADIANCE      16u /* header.optional_features bit 4 (format-spec section 16) */
#define VXT__FEATURE_EMISSION      32u /* header.optional_features bit 5 (format-spec section 16.4) */
/* Every optional bit the writer can set (test_vectors wants a vector for each). */
#define VXT__OPTIONAL_FEATURES_ALL                                                                           \
    (VXT__FEATURE_OBLIQUE_EXITS | VXT__FEATURE_PROFILES | VXT__FEATURE_SKETCH | VXT__FEATURE_LIGHT |         \
     VXT__FEATURE_RADIANCE | VXT__FEATURE_EMISSION)

/* One spatial sample's run of values as 2D blocks in storage order, what the
 * codecs predict over (the table kind's layout_level fills it: a direction
 * table is one na x nb block, a face-pair run one block per exit face). */
typedef struct vxt__run_layout {
    int count;
    struct {
        size_t off;
        uint32_t w, h;
    } b[VXT_FACES];
} vxt__run_layout;

/* One level of detail.  Level 0 is the finest; level l + 1 has about half the
 * cells and direction samples of level l (format-spec section 4.3). */
typedef struct vxt__level {
    uint32_t na, nb;              /* direction samples along a (fastest) and b */
    uint32_t grid[VXT_FACES][2];  /* spatial samples J x K */
    uint32_t tiles[VXT_FACES][2]; /* tiles along j and k */
    /* fractional sample index along a face axis = u * pos_scale + pos_bias */
    double pos_scale[VXT_FACES][2];
    double dir_scale; /* (na - 1) / (level 0's na - 1): level-0 direction coords to ours */
    /* values per spatial sample: na * nb for a direction table, the exit nodes
     * of the faces after f for face-pair tables (the table kind's layout) */
    size_t per_cell[VXT_FACES];
    /* face-pair tables: where exit face g's block starts in a sample of face f < g */
    size_t exit_off[VXT_FACES][VXT_FACES];
    vxt__run_layout runs[VXT_FACES];
    float *tab[VXT_FACES];     /* [k][j][per_cell]; NULL in a lazy texture or one held as binary16 */
    uint16_t *half[VXT_FACES]; /* the same as binary16 once held so (vxt_texture_hold_half), else NULL */
    uint8_t *q8[VXT_FACES];    /* the same in 8 bits once held so (pairs_q8.c), else NULL */
    float *q8p[VXT_FACES];     /* q8: each sample's blocks' base and step, [cell][exit face][2] */
    size_t chunk0[VXT_FACES];  /* file-order index of this level's first chunk of each face */
} vxt__level;

#ifndef __cplusplus /* volume_vdb.cpp needs none of the texture */
struct vxt__store;  /* reader state of a texture read from a file (store.h) */

/* Radiance tables (radiance.h, format-spec 16): level 0 in the tau tables'
 * layout, v[0][f] toward the line's end on face f (the face that holds it),
 * v[1][f] toward its end on the other face; and what they were baked for. */
typedef struct vxt__radiance {
    float *v[2][VXT_FACES];
    double color[3], albedo[3], g;
    uint32_t steps;
    uint32_t levels; /* encoding 1: values are multiples of 1 / levels (format-spec 16.2) */
    double budget;   /* encoding 2 (levels 0): coded within it, codec 5 in tau (16.3) */
    /* emission tables (format-spec 16.4), laid out as v; e[0][0] NULL if none */
    float *e[2][VXT_FACES];
    double e_scale, e_budget; /* e_budget > 0: codec 5 streams, else 16-bit codes */
    int e_float32;            /* e_budget 0: float32 values (encoding 1, as read) instead of codes */
    double e_color[3];        /* the emitted light's colour (version 2 of the block; 1 1 1 before) */
    char e_name[64];
} vxt__radiance;

/* Emission of a colour other than white (the emis block's version 2, format 1.9). */
static inline int vxt__emission_colored(const vxt__radiance *R) {
    return R->e_color[0] != 1 || R->e_color[1] != 1 || R->e_color[2] != 1;
}

struct vxt_texture {
    vxt_allocator alloc;
    const vxt_allocator *ap; /* &alloc or NULL for the C library */
    vxt_param param;
    vxt_layout layout;
    vxt_sample_type type;
    vxt_interp interp;
    int lines_once;     /* required feature 1: each line stored at one end */
    int oblique_exits;  /* optional feature 1: per-face, a ray leaving obliquely is read at its exit */
    int dont_care_held; /* read from such a file: samples outside the mask are arbitrary */
    double pos_bias;
    uint32_t tile_cells;
    double lo[3], hi[3];
    double face_tol[3]; /* 1e-9 of the box along each axis: "on a face plane" (vxt__texture_prepare) */
    double o2w[12], w2o[12];
    double w2o_scale; /* cube root of |det w2o|: world lengths to object lengths */
    int has_transform;
    int format_major, format_minor;
    vxt_face_info faces[VXT_FACES]; /* level 0's grids */
    int level_count;
    vxt__level lv[VXT__MAX_LEVELS];
    double max_error; /* > 0: the writer uses quadtree chunks within this bound */
    int quant_only;   /* > 0 (tests, vectors): codec 5 chunks use predictor quant_only - 1 alone */
    int stored_only;  /* tests, vectors: flat chunks stored uncompressed (codec 0), not deflated */
    /* depth profiles (profile.h): the texture carries them; their knot budget
     * (tau, 0 if unknown); per level-0 line, indexed as lv[0].tab (NULL while
     * not resident: a lazy texture reads none) */
    int profiles;
    double profile_error;
    struct vxt__profile *prof[VXT_FACES];
    int prof_resident;
    int prof_lazy; /* a lazy texture fetches them from the file as segments need them */
    /* the density sketch (sketch.h, format-spec 14), NULL if none: segments
     * without profiles read their share of the chord from it */
    struct vxt__sketch *sketch;
    /* the light volume (light.h, format-spec 15), NULL if none: shadow rays
     * toward its light read their transmittance from it */
    struct vxt__light *light;
    /* radiance tables (radiance.h, format-spec 16), NULL if none */
    struct vxt__radiance *rad;
    vxt_error_metric error_metric;
    int half; /* tables held as binary16 (lv[].half): VXT__HALF_SOFT or VXT__HALF_F16C; 0 float32 */
    int q8;   /* tables held in 8 bits (lv[].q8) */
    double held_max_dtau, held_max_dt; /* binary16 or q8: the largest change holding made to a value */
    struct vxt__store *store;          /* NULL for a texture not read from a file */
    size_t meta_count, meta_cap;
    char **meta_key, **meta_val;
};

#define VXT__HALF_SOFT 1 /* widened by integer vector operations */
#define VXT__HALF_F16C 2 /* widened by the CPU's F16C instructions */

/* Writing, exporting or rebuilding levels need the float32 tables: fails,
 * naming `what`, on a texture held as binary16. */
vxt_result vxt__need_float_tables(const vxt_texture *t, const char *what, vxt_diag *diag);

vxt_result vxt__texture_new(const vxt_allocator *a, vxt_texture **out);
/* Recompute w2o_scale after w2o changed. */
void vxt__texture_set_scale(vxt_texture *t);
/* Derive every level's geometry and the lookup constants once level 0's
 * faces, angles, layout, tile size and level_count are set; 0 if the level
 * count does not fit. */
int vxt__texture_prepare(vxt_texture *t);
/* Allocate the tables of every level. */
vxt_result vxt__texture_alloc_tables(vxt_texture *t, vxt_diag *diag);
static inline uint64_t vxt__level_face_values(const vxt__level *L, int f) {
    return (uint64_t)L->grid[f][0] * L->grid[f][1] * L->per_cell[f];
}
static inline uint64_t vxt__face_values(const vxt_texture *t, int f) {
    return vxt__level_face_values(&t->lv[0], f);
}
/* Sample points and entry faces (faces.c). */
/* Of the faces surface point p lies on, the one unit direction dn enters least
 * obliquely (o, d: the ray, for the rounding fallback); its face coordinates
 * and the face-local direction.  Returns how many faces hold p. */
int vxt__entry_at(const vxt_texture *t, const double p[3], const double dn[3], const double o[3],
                  const double d[3], int *face, double *uo, double *vo, double loc[3]);
/* vxt__entry_at where loc may be NULL: vxt__entry_hint's slow path. */
int vxt__entry_search(const vxt_texture *t, const double p[3], const double dn[3], const double o[3],
                      const double d[3], int *face, double *uo, double *vo, double loc[3]);
/* Face f's coordinates of p (clamped to the face) and, if loc, the face-local direction. */
static inline void vxt__face_coords(const vxt_texture *t, int f, const double p[3], const double dn[3],
                                    double *uo, double *vo, double loc[3]) {
    const vxt_face_info *F = &t->faces[f];
    const double *Ti = F->Tinv;
    double u = Ti[0] * p[0] + Ti[1] * p[1] + Ti[2] * p[2] + Ti[3];
    double v = Ti[4] * p[0] + Ti[5] * p[1] + Ti[6] * p[2] + Ti[7];
    if (loc)
        for (int r = 0; r < 3; r++)
            loc[r] = Ti[r * 4] * dn[0] + Ti[r * 4 + 1] * dn[1] + Ti[r * 4 + 2] * dn[2];
    *uo = u < 0 ? 0 : u > F->extent[0] ? F->extent[0] : u;
    *vo = v < 0 ? 0 : v > F->extent[1] ? F->extent[1] : v;
}
/* vxt__entry_at, first trying face `hint` (the clip's, or -1): where p lies on
 * it alone, the answer is that face without the search.  loc may be NULL.
 * Inline: every trace runs it twice (entry and exit). */
static inline int vxt__entry_hint(const vxt_texture *t, int hint, const double p[3], const double dn[3],
                                  const double o[3], const double d[3], int *face, double *uo, double *vo,
                                  double loc[3]) {
    if (hint >= 0) {
        /* p on the hinted face and clear of the other four planes: the search
         * has one candidate, this one (c > 0 as the clip chose it); no
         * branches on the hint's axis or side (coin tosses for random rays) */
        int a = hint / 2, b1 = a == 2 ? 0 : a + 1, b2 = a == 0 ? 2 : a - 1, hi = hint & 1;
        const double *tol = t->face_tol;
        double c = dn[a] * (1 - 2 * hi), plane = hi ? t->hi[a] : t->lo[a];
        int clear = (fabs(p[a] - plane) <= tol[a]) & (p[b1] - t->lo[b1] > tol[b1]) &
                    (t->hi[b1] - p[b1] > tol[b1]) & (p[b2] - t->lo[b2] > tol[b2]) &
                    (t->hi[b2] - p[b2] > tol[b2]);
        if (clear & (c > 0)) {
            vxt__face_coords(t, hint, p, dn, uo, vo, loc);
            *face = hint;
            return 1;
        }
    }
    return vxt__entry_search(t, p, dn, o, d, face, uo, vo, loc);
}
/* The sample point of spatial sample (j, k) of face f at level 0, on the face
 * plane exactly and inside the box . */
void vxt__sample_point(const vxt_texture *t, int f, uint32_t j, uint32_t k, double p[3]);

/* A lazy texture, or a stream not complete: queries check each chunk (store.c). */
int vxt__incomplete(const vxt_texture *t);
/* Lines stored once (lines.c): is the object-space direction d answered by
 * its reverse; which direction samples of (level, face) a file must hold. */
/* The object-space line from face point (u, v) along face-local direction d
 * (inward part only): point p on the face plane, unit direction w; 0 if d has
 * no length (faces.c). */
int vxt__face_line(const vxt_texture *t, int face, double u, double v, const double d[3], double p[3],
                   double w[3]);
int vxt__line_reversed(const vxt_texture *t, const double d[3]);
void vxt__care_mask(const vxt_texture *t, int l, int f, uint8_t *mask);
/* Set up a texture's geometry for a bake (bake.c): frames, grids, levels; no tables. */
vxt_result vxt__bake_geometry(vxt_texture *t, const vxt_source *src, const vxt_bake_options *opt,
                              vxt_diag *diag);
/* The exact optical depth a bake stores at level-0 sample (f, j, k) along
 * face-local unit direction dl (kinds/face_bake.c). */
double vxt__sample_tau(const vxt_texture *t, const vxt_source *src, int f, uint32_t j, uint32_t k,
                       const double dl[3]);
/* Level-0 cells in one order for every kind: face, then k, then j (bake.c);
 * their count; the values before a cell in that order. */
uint64_t vxt__cell_index(const vxt_texture *t, int f, uint32_t j, uint32_t k);
uint64_t vxt__cell_count(const vxt_texture *t);
uint64_t vxt__cell_values_before(const vxt_texture *t, uint64_t cell);
/* Bake level-0 cells [begin, end) on opt's threads, into the texture's tables
 * (dst NULL) or consecutively into dst (bake.c). */
vxt_result vxt__bake_cells(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt, uint64_t begin,
                           uint64_t end, float *dst, vxt_diag *diag);
/* The vxt:bake.* metadata of a bake (exact: the source integrates lines exactly). */
vxt_result vxt__bake_meta(vxt_texture *t, const vxt_bake_options *opt, int exact, vxt_diag *diag);
/* A caller's bake options (any struct_size) with defaults filled in, checked
 * against the source (bake_options.c). */
vxt_result vxt__bake_options_take(const vxt_source *src, const vxt_bake_options *opt_in,
                                  vxt_bake_options *opt, vxt_diag *diag);
/* vxt_bake at opt's cells and angles, options already checked (bake.c). */
vxt_result vxt__bake_fixed(const vxt_source *src, const vxt_bake_options *opt, vxt_texture **out,
                           vxt_diag *diag);
/* vxt_bake with the resolution chosen for a p99 target (autores.c). */
vxt_result vxt__bake_auto(const vxt_source *src, const vxt_bake_options *opt, vxt_texture **out,
                          vxt_diag *diag);
/* Build coarse levels 1 .. count-1 from level 0 (levels.c); count 0 picks
 * the default. */
vxt_result vxt__build_levels(vxt_texture *t, int count, vxt_diag *diag);
/* The default level count for a level-0 geometry (levels.c). */
int vxt__default_levels(const vxt_texture *t);
/* The values of spatial sample (j, k) of face f at level l, whatever the
 * storage (store.c): resident tables, a stream (NULL until its chunk is in) or
 * a lazy cache (fetched on first use, NULL if it cannot be).  Lookups and
 * samples read tables only through it; with a lazy texture, call it between
 * vxt__cells_lock and vxt__cells_unlock and use the pointer before unlocking. */
const float *vxt__cell(const vxt_texture *t, int l, int f, uint32_t j, uint32_t k);
/* The same for any table form: the values as binary32 (f32) or, held as
 * binary16, f16; 0 where vxt__cell gives NULL.  Reads that may meet
 * binary16 tables go through it; the resident kernels of complete float
 * tables index lv[] directly (vxt__kind.lookup). */
typedef struct vxt__cellref {
    const float *f32;
    const uint16_t *f16;
    const struct vxt__level *q8; /* held in 8 bits: the level, face and sample to decode from */
    int q8_face;
    size_t q8_cell;
} vxt__cellref;
/* Value i of sample `cell` of face f held in 8 bits (pairs_q8.c). */
float vxt__q8_at(const struct vxt__level *L, int f, size_t cell, size_t i);
int vxt__cell_ref(const vxt_texture *t, int l, int f, uint32_t j, uint32_t k, vxt__cellref *out);
/* Level 0's depth profiles of spatial sample (j, k) of face f, whatever the
 * storage; NULL if not there.  A lazy cache may evict one chunk to fetch
 * another: use the values before asking for the profiles. */
const struct vxt__profile *vxt__cell_profiles(const vxt_texture *t, int f, uint32_t j, uint32_t k);
static inline float vxt__cellref_at(const vxt__cellref *c, size_t i) {
    return c->f32   ? c->f32[i]
           : c->f16 ? vxt__f16_to_f32(c->f16[i])
                    : vxt__q8_at(c->q8, c->q8_face, c->q8_cell, i);
}
void vxt__cells_lock(const vxt_texture *t);
void vxt__cells_unlock(const vxt_texture *t);
static inline size_t vxt__sample_size(vxt_sample_type ty) {
    return ty == VXT_SAMPLE_F16 ? 2 : 4;
}

#endif /* __cplusplus */

#endif
