/* A part's per-value arrays: its cells as runs of the level-0 tables (the
 * merge places values, profiles and radiance through it, a lit part gathers
 * its radiance), and as the file's zlib'd f32 payloads. */
#include "part.h"

#include "bytes.h"

#include <math.h>
#include <string.h>
#include <zlib.h>

void vxt__part_runs(const vxt_texture *t, const vxt_part *P, void *const tab[VXT_FACES], void *vals,
                    size_t elem, int to_tables) {
    uint64_t face_start = 0, done = 0; /* values (and lines) copied */
    for (int f = 0; f < VXT_FACES; f++) {
        uint64_t n = (uint64_t)t->faces[f].grid[0] * t->faces[f].grid[1], per = t->lv[0].per_cell[f];
        uint64_t b = P->cell_begin > face_start ? P->cell_begin : face_start;
        uint64_t e = P->cell_end < face_start + n ? P->cell_end : face_start + n;
        if (b < e) {
            char *in_tab = (char *)tab[f] + (size_t)((b - face_start) * per) * elem,
                 *in_vals = (char *)vals + done * elem;
            size_t m = (size_t)((e - b) * per) * elem;
            memcpy(to_tables ? in_tab : in_vals, to_tables ? in_vals : in_tab, m);
            done += (e - b) * per;
        }
        face_start += n;
    }
}

vxt_result vxt__part_put_floats(const vxt_part *P, const float *const *arrays, int count, vxt__buf *b) {
    size_t raw_n = (size_t)P->value_count * 4 * (size_t)count;
    uint8_t *raw = vxt__malloc(P->ap, raw_n ? raw_n : 1);
    if (!raw) return VXT_ERR_NOMEM;
    for (int w = 0; w < count; w++)
        for (uint64_t i = 0; i < P->value_count; i++) {
            uint32_t u;
            memcpy(&u, &arrays[w][i], 4);
            vxt__wr32(raw + 4 * (w * P->value_count + i), u);
        }
    uLongf zn = compressBound((uLong)raw_n);
    size_t at = b->len;
    uint8_t *z = vxt__buf_grow(b, 8 + (size_t)zn + 4);
    vxt_result r = z && compress2(z + 8, &zn, raw, (uLong)raw_n, 6) == Z_OK ? VXT_OK : VXT_ERR_NOMEM;
    vxt__free(P->ap, raw);
    if (r != VXT_OK) return r;
    b->len = at + 8 + (size_t)zn + 4;
    vxt__wr64(b->p + at, (uint64_t)zn);
    vxt__wr32(b->p + at + 8 + zn, (uint32_t)crc32(0, b->p + at + 8, (uInt)zn));
    return VXT_OK;
}

vxt_result vxt__part_get_floats(vxt_part *P, const uint8_t *z, uint64_t zn, int count, float hi,
                                float **out) {
    /* zlib expands at most 1032:1: a count the payload cannot hold is refused before allocating */
    if (P->value_count * (uint64_t)count / 258 > zn + 64) return VXT_ERR_CORRUPT;
    uLongf raw_n = (uLongf)(P->value_count * 4 * (uint64_t)count), got = raw_n;
    uint8_t *raw = vxt__malloc(P->ap, raw_n ? raw_n : 1);
    for (int w = 0; w < count; w++)
        out[w] = vxt__malloc(P->ap, (P->value_count ? P->value_count : 1) * sizeof(float));
    vxt_result r = raw ? VXT_OK : VXT_ERR_NOMEM;
    for (int w = 0; w < count; w++)
        if (!out[w]) r = VXT_ERR_NOMEM; /* what was allocated goes with the part */
    if (r == VXT_OK)
        r = uncompress(raw, &got, z, (uLong)zn) == Z_OK && got == raw_n ? VXT_OK : VXT_ERR_INFLATE;
    for (uint64_t i = 0; i < P->value_count * (uint64_t)count && r == VXT_OK; i++) {
        uint32_t u = vxt__rd32(raw + 4 * i);
        float v;
        memcpy(&v, &u, 4);
        out[i / P->value_count][i % P->value_count] = v;
        if (!(v >= 0 && v <= hi) || !isfinite(v)) r = VXT_ERR_CORRUPT;
    }
    vxt__free(P->ap, raw);
    return r;
}
