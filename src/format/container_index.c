/* The chunk index's rules (format-spec 5, 13.2): every INDX and prof entry
 * checked against the geometry the blocks declared -- order, tile, codec (its
 * own rules, codec.h), contiguous spans inside the data region, decoded sizes
 * within the reader's limits -- before any chunk is read. */
#include "codec.h"
#include "kind.h"
#include "profile.h"
#include "reader.h"
#include "store.h"

#include <stdio.h>

/* An index entry's codec, filter and raw size against its tile of `cells`
 * spatial samples: the codec's own rules (codec.h). */
static vxt_result check_entry_codec(reader *R, const vxt_texture *t, const vxt__level *L, uint32_t ci,
                                    uint32_t codec, uint32_t filter, uint64_t rsize, uint64_t cells,
                                    size_t per_cell, uint64_t tile_raw_max) {
    const vxt__codec *C = vxt__codec_find(codec);
    if (!C) {
        char known[256];
        vxt__codec_list(known, sizeof known);
        return FAIL(VXT_ERR_UNSUPPORTED, "INDX[%u].codec = %u: expected %s", ci, codec, known);
    }
    vxt__codec_entry e = {R,
                          t,
                          L,
                          ci,
                          codec,
                          filter,
                          rsize,
                          cells,
                          per_cell,
                          tile_raw_max,
                          vxt__kind_of(t)->budget_codec == VXT__CODEC_QUADTREE};
    return C->check(&e);
}

/* Where an index entry (INDX or prof, `what`) puts its chunk: right after the
 * previous one (off), within max_chunk_bytes, and inside the data region. */
static vxt_result check_span(reader *R, const char *what, uint32_t ci, uint64_t at, uint64_t off,
                             uint64_t csize, uint64_t rsize, uint64_t data_end) {
    FAIL_IF(at != off, VXT_ERR_CORRUPT, "%s[%u].offset = %llu: expected %llu (chunks are contiguous)", what,
            ci, (unsigned long long)at, (unsigned long long)off);
    FAIL_IF(csize > R->opt.max_chunk_bytes || rsize > R->opt.max_chunk_bytes, VXT_ERR_LIMIT,
            "%s[%u]: chunk of %llu / %llu bytes exceeds max_chunk_bytes", what, ci, (unsigned long long)csize,
            (unsigned long long)rsize);
    FAIL_IF(data_end - off < VXT__CHUNK_LEADER || csize > data_end - off - VXT__CHUNK_LEADER, VXT_ERR_CORRUPT,
            "%s[%u].stored_size = %llu: runs past the data region", what, ci, (unsigned long long)csize);
    return VXT_OK;
}

/* Check every index entry against the grids, in the progressive order, before
 * any offset is trusted; fill the store's chunk index. */
vxt_result vxt__check_index(reader *R, vxt_texture *t, const uint8_t *idx, uint32_t count, uint64_t data_off,
                            uint64_t data_end, uint64_t *chunks_end) {
    size_t w = vxt__sample_size(t->type);
    uint32_t tc = t->tile_cells;
    uint64_t expected = 0;
    for (int l = 0; l < t->level_count; l++)
        for (int f = 0; f < VXT_FACES; f++)
            expected += (uint64_t)t->lv[l].tiles[f][0] * t->lv[l].tiles[f][1];
    FAIL_IF(expected != count, VXT_ERR_CORRUPT,
            "INDX.count = %u: the levels' sample grids and tile size need %llu chunks", count,
            (unsigned long long)expected);
    /* count <= max_chunks, and the INDX block that holds the entries was read whole */
    VXT__FORWARD(vxt__store_attach(t, count, R->diag));
    uint64_t off = data_off;
    uint32_t ci = 0;
    for (int l = t->level_count - 1; l >= 0; l--) {
        const vxt__level *L = &t->lv[l];
        for (int f = 0; f < VXT_FACES; f++) {
            size_t per_cell = L->per_cell[f];
            uint64_t tile_raw_max;
            if (!vxt__mul_u64((uint64_t)tc * tc, (uint64_t)per_cell * w, &tile_raw_max))
                tile_raw_max = UINT64_MAX;
            uint32_t J = L->grid[f][0], K = L->grid[f][1];
            for (uint32_t k0 = 0; k0 < K; k0 += tc)
                for (uint32_t j0 = 0; j0 < J; j0 += tc, ci++) {
                    const uint8_t *e = idx + (size_t)ci * VXT__INDEX_ENTRY;
                    uint32_t nj = J - j0 < tc ? J - j0 : tc;
                    uint32_t nk = K - k0 < tc ? K - k0 : tc;
                    uint32_t want[6] = {(uint32_t)l, (uint32_t)f, j0, k0, nj, nk};
                    static const char *fn[6] = {"level", "face", "cell_j", "cell_k", "cells_j", "cells_k"};
                    for (int i = 0; i < 6; i++)
                        FAIL_IF(vxt__rd32(e + 4 * i) != want[i], VXT_ERR_CORRUPT,
                                "INDX[%u].%s = %u: expected %u (coarsest level first, then faces, "
                                "then tiles)",
                                ci, fn[i], vxt__rd32(e + 4 * i), want[i]);
                    uint32_t codec = vxt__rd32(e + 24), filter = vxt__rd32(e + 28);
                    uint64_t at = vxt__rd64(e + 32), csize = vxt__rd64(e + 40), rsize = vxt__rd64(e + 48);
                    uint32_t crc = vxt__rd32(e + 56);
                    vxt_result cr = check_entry_codec(R, t, L, ci, codec, filter, rsize, (uint64_t)nj * nk,
                                                      per_cell, tile_raw_max);
                    if (cr != VXT_OK) return cr;
                    VXT__FORWARD(check_span(R, "INDX", ci, at, off, csize, rsize, data_end));
                    uint64_t decoded; /* what a lazy cache allocates for it */
                    FAIL_IF(!vxt__mul_u64((uint64_t)nj * nk, (uint64_t)per_cell * sizeof(float), &decoded) ||
                                decoded > R->opt.max_decoded_bytes,
                            VXT_ERR_LIMIT, "INDX[%u]: tile decodes to more than max_decoded_bytes %llu", ci,
                            (unsigned long long)R->opt.max_decoded_bytes);
                    FAIL_IF(!vxt__codec_find(codec)->inflate && csize != rsize, VXT_ERR_CORRUPT,
                            "INDX[%u].stored_size = %llu: uncompressed needs raw_size", ci,
                            (unsigned long long)csize);
                    t->store->chunks[ci] = (vxt_chunk_info){sizeof(vxt_chunk_info),
                                                            (uint32_t)l,
                                                            (uint32_t)f,
                                                            j0,
                                                            k0,
                                                            nj,
                                                            nk,
                                                            codec,
                                                            filter,
                                                            off,
                                                            csize,
                                                            rsize,
                                                            crc};
                    off += VXT__CHUNK_LEADER + csize;
                }
        }
    }
    *chunks_end = off;
    return VXT_OK;
}

/* The prof entries: one per level-0 tile in INDX's order, codec 5 with filter
 * 3 (stored as coded), 5 + at most 256 bytes a line, contiguous after the
 * table chunks up to the end of the data region. */
vxt_result vxt__check_profiles(reader *R, vxt_texture *t, const uint8_t *idx, uint32_t count, uint64_t off,
                               uint64_t data_end) {
    const vxt__level *L = &t->lv[0];
    uint32_t tc = t->tile_cells;
    uint64_t expected = 0, total = 0;
    for (int f = 0; f < VXT_FACES; f++)
        expected += (uint64_t)L->tiles[f][0] * L->tiles[f][1];
    FAIL_IF(expected != count, VXT_ERR_CORRUPT, "prof.count = %u: level 0's tiles need %llu profile chunks",
            count, (unsigned long long)expected);
    struct vxt__store *S = t->store;
    S->prof_chunks = vxt__calloc(t->ap, count ? count : 1, sizeof *S->prof_chunks);
    FAIL_IF(!S->prof_chunks, VXT_ERR_NOMEM, "out of memory for the profile index");
    S->prof_count = count;
    uint32_t ci = 0;
    for (int f = 0; f < VXT_FACES; f++) {
        uint32_t J = L->grid[f][0], K = L->grid[f][1];
        for (uint32_t k0 = 0; k0 < K; k0 += tc)
            for (uint32_t j0 = 0; j0 < J; j0 += tc, ci++) {
                const uint8_t *e = idx + (size_t)ci * VXT__INDEX_ENTRY;
                uint32_t nj = J - j0 < tc ? J - j0 : tc, nk = K - k0 < tc ? K - k0 : tc;
                uint32_t want[8] = {0, (uint32_t)f, j0, k0, nj, nk, VXT__CODEC_QUANT_RC, VXT__FILTER_PROFILE};
                static const char *fn[8] = {"level",   "face",    "cell_j", "cell_k",
                                            "cells_j", "cells_k", "codec",  "filter"};
                for (int i = 0; i < 8; i++)
                    FAIL_IF(
                        vxt__rd32(e + 4 * i) != want[i], VXT_ERR_CORRUPT,
                        "prof[%u].%s = %u: expected %u (level 0's tiles in INDX order, codec 5, filter 3)",
                        ci, fn[i], vxt__rd32(e + 4 * i), want[i]);
                uint64_t at = vxt__rd64(e + 32), csize = vxt__rd64(e + 40), rsize = vxt__rd64(e + 48);
                uint64_t lines = (uint64_t)nj * nk * L->per_cell[f], raw = 0;
                FAIL_IF(!vxt__mul_u64(lines, VXT__PROFILE_LINE_MAX, &raw) || !vxt__add_u64(raw, 5, &raw) ||
                            rsize < 5 || rsize > raw,
                        VXT_ERR_CORRUPT, "prof[%u].raw_size = %llu: expected 5 .. %llu (5 + %d bytes a line)",
                        ci, (unsigned long long)rsize, (unsigned long long)raw, VXT__PROFILE_LINE_MAX);
                FAIL_IF(csize != rsize, VXT_ERR_CORRUPT,
                        "prof[%u].stored_size = %llu: expected raw_size %llu (codec 5 is stored as coded)",
                        ci, (unsigned long long)csize, (unsigned long long)rsize);
                VXT__FORWARD(check_span(R, "prof", ci, at, off, csize, rsize, data_end));
                FAIL_IF(!vxt__add_u64(total, lines * sizeof(vxt__profile), &total) ||
                            total > R->opt.max_decoded_bytes,
                        VXT_ERR_LIMIT, "prof[%u]: profiles decode to more than max_decoded_bytes %llu", ci,
                        (unsigned long long)R->opt.max_decoded_bytes);
                S->prof_chunks[ci] = (vxt_chunk_info){sizeof(vxt_chunk_info),
                                                      0,
                                                      (uint32_t)f,
                                                      j0,
                                                      k0,
                                                      nj,
                                                      nk,
                                                      VXT__CODEC_QUANT_RC,
                                                      VXT__FILTER_PROFILE,
                                                      off,
                                                      csize,
                                                      rsize,
                                                      vxt__rd32(e + 56)};
                off += VXT__CHUNK_LEADER + csize;
            }
    }
    FAIL_IF(off != data_end, VXT_ERR_CORRUPT, "data region: %llu bytes after the last profile chunk",
            (unsigned long long)(data_end - off));
    return VXT_OK;
}
