/* What the codecs share (codec.h): the index-entry rules common to all, and
 * sealing and deflating an encoder's payload. */
#include "codec.h"
#include "reader.h"

#include <zlib.h>

vxt_result vxt__codec_check_common(const vxt__codec_entry *e, int filter_ok, int needs_f32) {
    reader *R = e->R;
    FAIL_IF(e->filter > VXT__FILTER_CELL_DELTA || (!filter_ok && e->filter != VXT__FILTER_NONE),
            VXT_ERR_UNSUPPORTED, "INDX[%u].filter = %u: expected 0 or 1 (0 with codecs 2 to 5)", e->index,
            e->filter);
    FAIL_IF(needs_f32 && e->t->type != VXT_SAMPLE_F32, VXT_ERR_CORRUPT,
            "INDX[%u].codec = %u needs CHAN[0].sample_type 1 (f32)", e->index, e->codec);
    return VXT_OK;
}

void vxt__coded_seal(vxt__coded *out) {
    out->size = out->raw_size;
    out->crc = (uint32_t)crc32(0L, out->data, (uInt)out->size);
}

vxt_result vxt__coded_deflate(const vxt_texture *t, vxt__coded *out, const uint8_t *src, int level,
                              vxt_diag *diag) {
    uLongf bound = compressBound((uLong)out->raw_size);
    out->data = vxt__malloc(t->ap, bound);
    VXT__FAIL_IF(!out->data, diag, VXT_ERR_NOMEM, "out of memory compressing a chunk");
    VXT__FAIL_IF(compress2(out->data, &bound, src, (uLong)out->raw_size, level) != Z_OK, diag, VXT_ERR_NOMEM,
                 "zlib compress2 failed");
    out->size = bound;
    out->crc = (uint32_t)crc32(0L, out->data, (uInt)out->size);
    return VXT_OK;
}
