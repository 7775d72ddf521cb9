/* The decoder's reader: open options (defaults and checks) and bounded,
 * counted reads from its source. */
#include "reader.h"

void vxt_open_options_init_sized(vxt_open_options *o, size_t size) {
    vxt_open_options d;
    memset(&d, 0, sizeof d);
    d.max_decoded_bytes = (uint64_t)4 << 30;
    d.max_chunk_bytes = (uint64_t)256 << 20;
    d.max_cells_per_axis = 65536;
    d.max_angles = 4096;
    d.max_chunks = 1u << 20;
    d.max_meta_bytes = (uint64_t)16 << 20;
    vxt__init_sized(o, size, &d, sizeof d);
}

size_t vxt__mem_read(void *user, uint64_t off, void *dst, size_t size) {
    const vxt__mem_src *m = user;
    if (off > m->n) return 0;
    size_t avail = m->n - (size_t)off;
    if (size > avail) size = avail;
    memcpy(dst, m->p + off, size);
    return size;
}

vxt_result vxt__reader_read(reader *R, uint64_t off, void *dst, size_t n, const char *what) {
    FAIL_IF(off > R->size || n > R->size - off, VXT_ERR_TRUNCATED,
            "%s: needs %zu bytes at offset %llu, input has %llu", what, n, (unsigned long long)off,
            (unsigned long long)R->size);
    FAIL_IF(n && R->read(R->user, off, dst, n) != n, VXT_ERR_IO,
            "%s: read of %zu bytes at offset %llu failed", what, n, (unsigned long long)off);
    R->bytes_read += n;
    return VXT_OK;
}

vxt_result vxt__reader_init(reader *R, const vxt_open_options *opt, vxt_diag *diag) {
    memset(R, 0, sizeof *R);
    vxt_open_options_init(&R->opt);
    if (opt) {
        VXT__FAIL_IF(opt->struct_size < sizeof(size_t), diag, VXT_ERR_INVALID_ARG,
                     "open options: struct_size not set");
        memcpy(&R->opt, opt, opt->struct_size < sizeof R->opt ? opt->struct_size : sizeof R->opt);
    }
    VXT__FAIL_IF(R->opt.half_tables && R->opt.lazy, diag, VXT_ERR_INVALID_ARG,
                 "open options: half_tables needs a resident read, and lazy is set");
    VXT__FAIL_IF(R->opt.resident < 0 || R->opt.resident > VXT_RESIDENT_Q8, diag, VXT_ERR_INVALID_ARG,
                 "open options: resident %d is not f32 (0), f16 (1) or q8 (2)", R->opt.resident);
    VXT__FAIL_IF(R->opt.resident && R->opt.lazy, diag, VXT_ERR_INVALID_ARG,
                 "open options: resident %s needs a resident read, and lazy is set",
                 vxt_resident_name((vxt_resident)R->opt.resident));
    VXT__FAIL_IF(R->opt.resident && R->opt.half_tables && R->opt.resident != VXT_RESIDENT_F16, diag,
                 VXT_ERR_INVALID_ARG, "open options: half_tables asks for f16, and resident for %s",
                 vxt_resident_name((vxt_resident)R->opt.resident));
    if (!R->opt.cache_bytes) R->opt.cache_bytes = (uint64_t)64 << 20;
    R->a = R->opt.alloc;
    R->diag = diag;
    if (diag) {
        diag->code = VXT_OK;
        diag->message[0] = 0;
    }
    return VXT_OK;
}
