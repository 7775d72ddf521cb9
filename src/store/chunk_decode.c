/* Chunk decoding (format-spec 5-6): leader, CRC, inflate, then the codec
 * (codec.h) -- shared by the whole-file reader, the stream and the lazy cache. */
#include "codec.h"
#include "profile.h"
#include "reader.h"
#include "store.h"

#include <math.h>
#include <stdio.h>
#include <zlib.h>

static vxt_result inflate_exact(reader *R, const uint8_t *in, size_t n, uint8_t *out, size_t want,
                                size_t ci) {
    z_stream z;
    memset(&z, 0, sizeof z);
    FAIL_IF(inflateInit(&z) != Z_OK, VXT_ERR_NOMEM, "chunk %zu: inflateInit failed", ci);
    z.next_in = (Bytef *)in;
    z.avail_in = (uInt)n;
    z.next_out = out;
    z.avail_out = (uInt)want;
    int rc = inflate(&z, Z_FINISH);
    size_t got = z.total_out;
    int trailing = z.avail_in != 0;
    inflateEnd(&z);
    if (rc == Z_STREAM_END && got == want && !trailing) return VXT_OK;
    FAIL_IF(rc == Z_BUF_ERROR && got == want, VXT_ERR_INFLATE,
            "chunk %zu: inflates to more than raw_size %zu", ci, want);
    FAIL_IF(rc == Z_STREAM_END && trailing, VXT_ERR_INFLATE,
            "chunk %zu: bytes after the end of the zlib stream", ci);
    FAIL_IF(rc == Z_STREAM_END || rc == Z_BUF_ERROR, VXT_ERR_INFLATE,
            "chunk %zu: inflates to %zu bytes, raw_size says %zu", ci, got, want);
    return FAIL(VXT_ERR_INFLATE, "chunk %zu: zlib error %d", ci, rc);
}

void vxt__chunk_scratch_free(const vxt_allocator *a, vxt__chunk_scratch *cs) {
    vxt__free(a, cs->raw);
    vxt__free(a, cs->filt);
    vxt__free(a, cs->quant);
    vxt__qt_scratch_free(&cs->qt);
    memset(cs, 0, sizeof *cs);
}

float *vxt__chunk_dst(const vxt_texture *t, size_t ci, size_t *row_cells) {
    const vxt_chunk_info *c = vxt__chunk(t, ci);
    const vxt__level *L = &t->lv[c->level];
    *row_cells = L->grid[c->face][0];
    return L->tab[c->face] + ((size_t)c->k0 * L->grid[c->face][0] + c->j0) * L->per_cell[c->face];
}

/* A chunk's 32-byte leader names what its index entry says (section 5). */
static int leader_matches(const uint8_t *lead, uint32_t fourcc, const vxt_chunk_info *c) {
    return vxt__rd32(lead) == fourcc && vxt__rd32(lead + 4) == c->level && vxt__rd32(lead + 8) == c->face &&
           vxt__rd32(lead + 12) == c->j0 && vxt__rd32(lead + 16) == c->k0 && vxt__rd32(lead + 20) == 0 &&
           vxt__rd64(lead + 24) == c->stored_size;
}

/* The scratch buffers hold n bytes. */
static vxt_result grow_scratch(reader *R, vxt__chunk_scratch *cs, size_t n, const char *what, size_t ci) {
    if (n <= cs->cap) return VXT_OK;
    uint8_t *n1 = vxt__realloc(R->a, cs->raw, n);
    if (n1) cs->raw = n1;
    uint8_t *n2 = n1 ? vxt__realloc(R->a, cs->filt, n) : NULL;
    if (n2) cs->filt = n2;
    FAIL_IF(!n1 || !n2, VXT_ERR_NOMEM, "out of memory for %s %zu", what, ci);
    cs->cap = n;
    return VXT_OK;
}

/* A chunk's leader against its entry, then its payload's CRC-32: what a
 * table chunk and a profile chunk check alike before decoding. */
static vxt_result leader_and_crc(reader *R, const vxt_chunk_info *c, const uint8_t *bytes, uint32_t tag,
                                 const char *what, size_t i, const char *entry, const char *says,
                                 const char *where) {
    FAIL_IF(!leader_matches(bytes, tag, c), VXT_ERR_CORRUPT,
            "%s %zu at offset %llu: leader does not match its %s", what, i, (unsigned long long)c->offset,
            entry);
    uint32_t got = (uint32_t)crc32(0L, bytes + VXT__CHUNK_LEADER, (uInt)c->stored_size);
    FAIL_IF(CRC_BAD(got, c->crc), VXT_ERR_CRC, "%s %zu (%s): CRC-32 %08x, %s says %08x", what, i, where, got,
            says, c->crc);
    return VXT_OK;
}

vxt_result vxt__decode_chunk(reader *R, vxt_texture *t, size_t ci, const uint8_t *bytes, float *dst,
                             size_t row_cells, vxt__chunk_scratch *cs) {
    const vxt_chunk_info *c = vxt__chunk(t, ci);
    const vxt__level *L = &t->lv[c->level];
    const uint8_t *payload = bytes + VXT__CHUNK_LEADER;
    size_t csize = (size_t)c->stored_size, rsize = (size_t)c->raw_size;
    vxt_result r = VXT_OK;
    char where[96];
    snprintf(where, sizeof where, "level %u, face %u, cells %u,%u", c->level, c->face, c->j0, c->k0);
    VXT__FORWARD(leader_and_crc(R, c, bytes, VXT__FOURCC('C', 'H', 'N', 'K'), "chunk", ci, "index entry",
                                "index", where));
    VXT__FORWARD(grow_scratch(R, cs, rsize, "chunk", ci));
    const vxt__codec *C = vxt__codec_find(c->codec); /* known: the index was checked */
    uint8_t *stage = c->filter ? cs->filt : cs->raw;
    if (C->inflate)
        r = inflate_exact(R, payload, csize, stage, rsize, ci);
    else
        memcpy(stage, payload, rsize);
    if (r != VXT_OK) return r;
    vxt__codec_decode d = {R, t, c, ci, rsize, L->per_cell[c->face], row_cells, cs, dst};
    return C->decode(&d);
}

vxt_result vxt__decode_profile_chunk(reader *R, vxt_texture *t, size_t pi, const uint8_t *bytes,
                                     vxt__profile *tile) {
    const vxt_chunk_info *c = &t->store->prof_chunks[pi];
    const uint8_t *payload = bytes + VXT__CHUNK_LEADER;
    size_t csize = (size_t)c->stored_size;
    char where[96];
    snprintf(where, sizeof where, "face %u, cells %u,%u", c->face, c->j0, c->k0);
    VXT__FORWARD(leader_and_crc(R, c, bytes, VXT__FOURCC('P', 'R', 'F', 'L'), "profile chunk", pi,
                                "prof entry", "prof entry", where));
    /* the decoder's messages name the chunk whole */
    snprintf(where, sizeof where, "profile chunk %zu (face %u, cells %u,%u)", pi, c->face, c->j0, c->k0);
    if (!t->prof_resident && !tile) return VXT_OK; /* skip_profiles: checked as an ancillary block is */
    /* range-coded and stored as coded (codec 5): decoded from the payload itself */
    const vxt__level *L = &t->lv[0];
    size_t per = L->per_cell[c->face], J = L->grid[c->face][0], ncells = (size_t)c->nj * c->nk;
    vxt__profile **cells = vxt__malloc(R->a, ncells * sizeof *cells);
    FAIL_IF(!cells, VXT_ERR_NOMEM, "out of memory for profile chunk %zu", pi);
    for (uint32_t k = 0; k < c->nk; k++)
        for (uint32_t j = 0; j < c->nj; j++)
            cells[(size_t)k * c->nj + j] =
                tile ? tile + ((size_t)k * c->nj + j) * per
                     : t->prof[c->face] + ((size_t)(c->k0 + k) * J + c->j0 + j) * per;
    vxt_result r = vxt__profile_decode(payload, csize, cells, ncells, c->nj, per, R->a, R->diag, where);
    vxt__free(R->a, cells);
    return r;
}
