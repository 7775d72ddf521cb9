/* A part file's depth profiles (format-spec section 12, version 2): the
 * knots of the part's lines after its values, as the merge hands them to the
 * texture.  Each line is 24 bytes raw (8 positions, 8 values), the block
 * zlib-compressed; the reader checks every knot as the chunk decoder does. */
#include "bytes.h"
#include "profile.h"

#include <stdio.h>
#include <zlib.h>

#define LINE_BYTES  (VXT__PROFILE_KNOTS * 3)
#define BLOCK_FIXED 20 /* f64 budget, u64 length, u32 CRC */

vxt_result vxt__part_profiles_bytes(const vxt__profile *p, uint64_t lines, double eps, vxt__buf *b,
                                    const vxt_allocator *a) {
    size_t raw_n = (size_t)lines * LINE_BYTES;
    uint8_t *raw = vxt__malloc(a, raw_n ? raw_n : 1);
    if (!raw) return VXT_ERR_NOMEM;
    for (uint64_t i = 0; i < lines; i++) {
        uint8_t *q = raw + i * LINE_BYTES;
        memcpy(q, p[i].pos, VXT__PROFILE_KNOTS);
        for (int k = 0; k < VXT__PROFILE_KNOTS; k++)
            vxt__wr16(q + VXT__PROFILE_KNOTS + 2 * k, p[i].val[k]);
    }
    uLongf zn = compressBound((uLong)raw_n);
    size_t at = b->len;
    uint8_t *z = vxt__buf_grow(b, BLOCK_FIXED + (size_t)zn);
    vxt_result r = z && compress2(z + 16, &zn, raw, (uLong)raw_n, 6) == Z_OK ? VXT_OK : VXT_ERR_NOMEM;
    vxt__free(a, raw);
    if (r != VXT_OK) return r;
    b->len = at + BLOCK_FIXED + (size_t)zn;
    vxt__wrf64(b->p + at, eps);
    vxt__wr64(b->p + at + 8, (uint64_t)zn);
    vxt__wr32(b->p + at + 16 + zn, (uint32_t)crc32_z(0, b->p + at, 16 + (size_t)zn));
    return VXT_OK;
}

/* Which field of a line breaks the rules of format-spec 13.1, into msg; 0 if none. */
static int line_bad(const vxt__profile *p, char *msg, size_t size) {
    int m = vxt__profile_used(p);
    unsigned last_pos = 0, last_val = 0;
    for (int k = 0; k < m; k++) {
        if (p->pos[k] <= last_pos)
            return snprintf(msg, size, "knot %d: position %u (expected %u .. %u)", k, p->pos[k], last_pos + 1,
                            VXT__PROFILE_GRID - 1);
        if (p->val[k] < last_val)
            return snprintf(msg, size, "knot %d: value %u below the knot before (%u)", k, p->val[k],
                            last_val);
        last_pos = p->pos[k];
        last_val = p->val[k];
    }
    for (int k = m; k < VXT__PROFILE_KNOTS; k++)
        if (p->pos[k] != VXT__PROFILE_GRID || p->val[k] != VXT__PROFILE_ONE)
            return snprintf(msg, size, "knot %d: (%u, %u) after the knots in use (expected (%u, %u))", k,
                            p->pos[k], p->val[k], VXT__PROFILE_GRID, VXT__PROFILE_ONE);
    return 0;
}

static vxt_result unpack(const uint8_t *raw, uint64_t lines, vxt__profile *out, const char *path,
                         vxt_diag *diag) {
    char msg[128];
    for (uint64_t i = 0; i < lines; i++) {
        const uint8_t *q = raw + i * LINE_BYTES;
        memcpy(out[i].pos, q, VXT__PROFILE_KNOTS);
        for (int k = 0; k < VXT__PROFILE_KNOTS; k++)
            out[i].val[k] = vxt__rd16(q + VXT__PROFILE_KNOTS + 2 * k);
        VXT__FAIL_IF(line_bad(&out[i], msg, sizeof msg), diag, VXT_ERR_CORRUPT, "%s: profiles: line %llu, %s",
                     path, (unsigned long long)i, msg);
    }
    return VXT_OK;
}

vxt_result vxt__part_profiles_read(const uint8_t *p, size_t n, uint64_t lines, const vxt_allocator *a,
                                   vxt__profile **out, double *eps, const char *path, vxt_diag *diag) {
    *out = NULL;
    VXT__FAIL_IF(n < BLOCK_FIXED, diag, VXT_ERR_TRUNCATED, "%s: profiles: %zu bytes, at least %d expected",
                 path, n, BLOCK_FIXED);
    uint64_t zn = vxt__rd64(p + 8);
    VXT__FAIL_IF(zn != n - BLOCK_FIXED, diag, zn > n - BLOCK_FIXED ? VXT_ERR_TRUNCATED : VXT_ERR_CORRUPT,
                 "%s: profiles: %llu compressed bytes declared, %zu in the file", path,
                 (unsigned long long)zn, n - BLOCK_FIXED);
    uint32_t crc = (uint32_t)crc32_z(0, p, 16 + (size_t)zn), stored = vxt__rd32(p + 16 + zn);
    VXT__FAIL_IF(VXT__CRC_BAD(crc, stored), diag, VXT_ERR_CRC, "%s: profiles CRC-32 %08x, stored %08x", path,
                 crc, stored);
    *eps = vxt__rdf64(p);
    VXT__FAIL_IF(!(*eps > 0) || !(*eps < 1e6), diag, VXT_ERR_CORRUPT,
                 "%s: profiles: knot budget %g (expected a positive tau)", path, *eps);
    /* as for the values: a line count the stream cannot hold is refused before allocating */
    VXT__FAIL_IF(lines / 43 > zn + 64, diag, VXT_ERR_CORRUPT,
                 "%s: %llu profiles cannot come from %llu compressed bytes", path, (unsigned long long)lines,
                 (unsigned long long)zn);
    uLongf raw_n = (uLongf)(lines * LINE_BYTES), got = raw_n;
    uint8_t *raw = vxt__malloc(a, raw_n ? raw_n : 1);
    vxt__profile *prof = vxt__malloc(a, (lines ? lines : 1) * sizeof *prof);
    vxt_result r = raw && prof ? VXT_OK : VXT_ERR_NOMEM;
    if (r == VXT_OK && (uncompress(raw, &got, p + 16, (uLong)zn) != Z_OK || got != raw_n))
        r = vxt__fail(diag, VXT_ERR_INFLATE,
                      "%s: profiles: the zlib stream is malformed or of the wrong length", path);
    else if (r == VXT_OK)
        r = unpack(raw, lines, prof, path, diag);
    else
        vxt__fail(diag, r, "%s: out of memory for %llu profiles", path, (unsigned long long)lines);
    vxt__free(a, raw);
    if (r != VXT_OK) {
        vxt__free(a, prof);
        return r;
    }
    *out = prof;
    return VXT_OK;
}
