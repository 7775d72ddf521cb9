/* Depth profiles (format-spec 13): the cumulative optical depth along each
 * stored line of a face-pair texture, so that a segment of a line -- a ray
 * from inside the box, a shadow ray toward a light, the part of a view ray in
 * front of geometry -- reads tau(b) - tau(a) instead of a share of the chord.
 *
 * A line's profile is G(s), the fraction of its tau reached at fraction s of
 * the way from its entry node (the pair's lower face) to its exit node:
 * piecewise linear through (0, 0), up to VXT__PROFILE_KNOTS knots and (1, 1).
 * Knot positions are multiples of 1 / VXT__PROFILE_GRID; values are G in
 * units of 1 / 65535.  Fractions, not distances: neighbouring lines' ends are
 * neighbouring nodes, so one fraction names nearby points on every line a
 * lookup blends, while the lines' lengths differ. */
#ifndef VXT_PROFILE_H
#define VXT_PROFILE_H

#include "internal.h"

#define VXT__PROFILE_KNOTS 8
#define VXT__PROFILE_GRID  64
#define VXT__PROFILE_ONE   65535u
/* A profile chunk's coded bytes: at most 5 + this a line (format-spec 13.2). */
#define VXT__PROFILE_LINE_MAX 256
/* A line's values are multiples of 2^s, s <= this (format-spec 13.2). */
#define VXT__PROFILE_SHIFT_MAX 15
/* The knot budget a bake uses when neither profile_error nor max_error is set:
 * p99 |dT| 0.0065 on segments, 0.0046 from inside at 16 cells (docs/benchmarks.md). */
#define VXT__PROFILE_DEFAULT_ERROR 0.005

/* Knots in use come first (positions 1 .. GRID - 1, increasing); the unused
 * ones are (GRID, ONE). */
typedef struct vxt__profile {
    uint8_t pos[VXT__PROFILE_KNOTS];
    uint16_t val[VXT__PROFILE_KNOTS];
} vxt__profile;

/* Fit a profile to F[0 .. GRID], the cumulative tau at fractions i / GRID
 * (F[0] = 0, F[GRID] the line's tau): knots added where the quantized
 * interpolant is worst until it is within eps of every F[i] (in tau) or the
 * knots run out; values are multiples of the largest power of two within
 * eps of tau.  near (or NULL): a neighbouring line whose knot positions are
 * taken instead where they fit as well with at most one knot more. */
void vxt__profile_fit(const double *F, double eps, const vxt__profile *near, vxt__profile *p);

/* G at x = s * GRID (0 .. GRID), in units of 1 / ONE. */
static inline float vxt__profile_at(const vxt__profile *p, float x) {
    int i = 0;
    while (i < VXT__PROFILE_KNOTS && p->pos[i] <= x)
        i++;
    float x0 = i ? p->pos[i - 1] : 0, g0 = i ? p->val[i - 1] : 0;
    float x1 = i < VXT__PROFILE_KNOTS ? p->pos[i] : VXT__PROFILE_GRID;
    float g1 = i < VXT__PROFILE_KNOTS ? p->val[i] : (float)VXT__PROFILE_ONE;
    return x1 > x0 ? g0 + (g1 - g0) * (x - x0) / (x1 - x0) : g1;
}

/* Knots in use in one profile. */
static inline int vxt__profile_used(const vxt__profile *p) {
    int m = 0;
    while (m < VXT__PROFILE_KNOTS && p->pos[m] < VXT__PROFILE_GRID)
        m++;
    return m;
}

/* Knots in use over `lines` profiles. */
size_t vxt__profile_knots(const vxt__profile *p, size_t lines);
/* A tile's profiles as chunk bytes (format-spec 13.2): ncells cells in tile
 * order (nj a row), per lines each (cells[c]), range-coded onto out.
 * Decoding checks every knot and that the stream ends where its bytes do
 * (which cell, line and knot is wrong goes into the message). */
vxt_result vxt__profile_encode(const vxt__profile *const *cells, size_t ncells, size_t nj, size_t per,
                               vxt__buf *out, const vxt_allocator *a);
vxt_result vxt__profile_decode(const uint8_t *in, size_t n, vxt__profile *const *cells, size_t ncells,
                               size_t nj, size_t per, const vxt_allocator *a, vxt_diag *diag,
                               const char *where);

/* Bake the depth profiles of a texture whose level-0 tables are baked
 * (bake.c runs the kind's bake_profiles on opt's threads). */
vxt_result vxt__bake_profiles(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt,
                              vxt_diag *diag);
/* The knot budget in tau a bake's options give its profiles. */
double vxt__profile_budget(const vxt_bake_options *opt);
/* The profiles of level-0 cells [begin, end) into dst (in cell order, per_cell
 * lines each, as a part holds them), as the whole bake fits them. */
vxt_result vxt__bake_profile_cells(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt,
                                   uint64_t begin, uint64_t end, vxt__profile *dst, vxt_diag *diag);

/* A part file's profile block (format-spec 12, part_profiles.c): `lines`
 * profiles and their knot budget appended to b; read back from exactly n
 * bytes, every knot checked (path names the file in messages). */
vxt_result vxt__part_profiles_bytes(const vxt__profile *p, uint64_t lines, double eps, vxt__buf *b,
                                    const vxt_allocator *a);
vxt_result vxt__part_profiles_read(const uint8_t *p, size_t n, uint64_t lines, const vxt_allocator *a,
                                   vxt__profile **out, double *eps, const char *path, vxt_diag *diag);

/* Level 0's profile arrays, zeroed (texture.c); and their release. */
vxt_result vxt__profiles_alloc(vxt_texture *t, vxt_diag *diag);
void vxt__profiles_free(vxt_texture *t);

#endif
