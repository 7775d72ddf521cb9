/* Radiance tables (format-spec 16): for every face-pair line, the light of
 * a directional light scattered once toward each of its ends, as the
 * geometric integral S = sum over the line of T_light (1 - e^-dtau) e^-tau_to_end
 * (albedo, colour and phase 1).  A lookup blends S with the tau tables' kernel
 * and multiplies by colour x albedo x phase(mu) of the ray's own direction:
 * along one line the phase is constant, so the tables hold no direction of
 * their own. */
#ifndef VXT_RADIANCE_H
#define VXT_RADIANCE_H

#include "kind.h"

#include <math.h>

#define VXT__RADI_HEAD    80 /* the radi payload before its zlib stream */
#define VXT__RADI_VERSION 1
#define VXT__RADI_U16     1 /* encoding 1: u16 codes S = code / levels, delta-coded, zlib */
#define VXT__RADI_QUANT   2 /* encoding 2: codec 5 streams a tile, within a budget */
/* steps a line: on the demo cloud at 12 cells, 16 steps give p99 |dL| 8.55e-3
 * against 8.62e-3 at 64 and 1.58e-2 at 8 on view rays (the tables'
 * interpolation dominates from 16 on) at a quarter of 64's bake time */
#define VXT__RADI_STEPS    16
#define VXT__RADI_MAXSTEPS VXT__RADI_STEPS_MAX

/* The values of t's level 0 over all faces: a radiance table set's length. */
static inline uint64_t vxt__radiance_values(const vxt_texture *t) {
    uint64_t n = 0;
    for (int f = 0; f < VXT_FACES; f++)
        n += vxt__face_values(t, f);
    return n;
}
/* Zeroed tables for t's level 0 (NULL: out of memory). */
vxt__radiance *vxt__radiance_new(const vxt_texture *t);
/* Tables for t's level 0, zeroed, with what the options record (bake/radiance_bake.c). */
vxt_result vxt__radiance_alloc(vxt_texture *t, const vxt_bake_options *opt, vxt_diag *diag);
void vxt__radiance_free(vxt__radiance *R, const vxt_allocator *a);
/* The radi block's payload (format-spec 16.2) appended to b. */
void vxt__radiance_put(const vxt_texture *t, vxt__buf *b);
/* A radi payload checked against t's level-0 geometry and decoded into t->rad. */
vxt_result vxt__radiance_parse(vxt_texture *t, const uint8_t *p, uint64_t len, uint64_t max_bytes,
                               vxt_diag *diag);
/* The radiance tables of t's light volume (bake.c). */
vxt_result vxt__bake_radiance(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt,
                              vxt_diag *diag);
/* The same for cells [begin, end) alone (a part's; bake/bake.c). */
vxt_result vxt__bake_radiance_cells(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt,
                                    uint64_t begin, uint64_t end, vxt_diag *diag);
/* The code a value is stored as, and the value it decodes to (what a bake
 * keeps in memory, so that a file reads back bit for bit). */
static inline uint16_t vxt__radiance_code(float v, uint32_t levels) {
    double c = floor((double)v * levels + 0.5);
    return (uint16_t)(c < 0 ? 0 : c > levels ? levels : c);
}
static inline float vxt__radiance_value(uint16_t code, uint32_t levels) {
    return (float)((double)code / levels);
}
/* Encoding 2 (radiance_quant.c): the streams of every face, end and tile
 * appended to b, and read back into R's tables from the n bytes at p. */
size_t vxt__radiance_streams(const vxt_texture *t);
void vxt__radiance_put_quant(const vxt_texture *t, float *(*v)[VXT_FACES], double budget, vxt__buf *b);
vxt_result vxt__radiance_parse_quant(vxt_texture *t, float *(*v)[VXT_FACES], double budget, const char *tag,
                                     const uint8_t *p, size_t n, vxt_diag *diag);
/* Emission tables (emission.c, format-spec 16.4): zeroed ones in R (R keeps
 * what was allocated on failure), their release, and the emis block. */
vxt_result vxt__radiance_new_emission(const vxt_texture *t, vxt__radiance *R);
void vxt__radiance_free_emission(vxt__radiance *R, const vxt_allocator *a);
void vxt__emission_put(const vxt_texture *t, vxt__buf *b);
/* Encoding 3 (emission_codes.c): a run of n values held as a reader decodes
 * them (what a flat bake keeps), the inflated size, the codes appended to b,
 * and read back from the n bytes at p into t's emission tables. */
void vxt__emission_quantize(float *v, size_t n);
uint64_t vxt__emission_codes_size(const vxt_texture *t);
void vxt__emission_put_codes(const vxt_texture *t, vxt__buf *b);
vxt_result vxt__emission_parse_codes(vxt_texture *t, const uint8_t *p, size_t n, vxt_diag *diag);
vxt_result vxt__emission_parse(vxt_texture *t, const uint8_t *p, uint64_t len, uint64_t max_bytes,
                               vxt_diag *diag);
/* Colour, albedo and phase checks of bake options (the flags' words). */
vxt_result vxt__radiance_check(const vxt_bake_options *opt, vxt_diag *diag);

#endif
