/* Volume import: reading the samples of a data file (raw or gzip, with the
 * skips NRRD allows) and headerless raw volumes.  NRRD headers: volume_nrrd.c. */
#include "volume.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

/* Skip `lines` newline-terminated lines of a data stream (NRRD "line skip"). */
static int skip_lines_raw(FILE *f, long lines) {
    for (long i = 0; i < lines;) {
        int c = getc(f);
        if (c == EOF) return 0;
        if (c == '\n') i++;
    }
    return 1;
}
static int skip_lines_gz(gzFile g, long lines) {
    for (long i = 0; i < lines;) {
        int c = gzgetc(g);
        if (c < 0) return 0;
        if (c == '\n') i++;
    }
    return 1;
}

/* The gzip stream of `path` from byte `offset` of the file (after an attached
 * header): skip lines and bytes of the inflated data, then `want` bytes. */
static vxt_result read_gz(const vxt__data_part *p, FILE *f, uint8_t *dst, uint64_t want, vxt_diag *diag) {
    int fd = dup(fileno(f));
    gzFile g = fd >= 0 && lseek(fd, (off_t)p->offset, SEEK_SET) >= 0 ? gzdopen(fd, "rb") : NULL;
    if (!g) {
        if (fd >= 0) close(fd);
        return vxt__fail(diag, VXT_ERR_IO, "%s: cannot read its gzip data", p->path);
    }
    int ok = skip_lines_gz(g, p->line_skip) && (p->byte_skip <= 0 || gzseek(g, p->byte_skip, SEEK_CUR) >= 0);
    uint64_t got = 0;
    while (ok && got < want) {
        unsigned chunk = want - got > (1u << 30) ? (1u << 30) : (unsigned)(want - got);
        int n = gzread(g, dst + got, chunk);
        if (n <= 0) break;
        got += (uint64_t)n;
    }
    int direct = gzdirect(g), errnum = 0;
    const char *msg = gzerror(g, &errnum);
    char why[96];
    snprintf(why, sizeof why, "%s", msg ? msg : "");
    uint8_t extra;
    int more = ok && got == want && p->whole ? gzread(g, &extra, 1) : 0;
    gzclose(g);
    VXT__FAIL_IF(direct == 1, diag, VXT_ERR_INFLATE, "%s: encoding is gzip but the data%s is not", p->path,
                 p->offset ? " after the header" : "");
    VXT__FAIL_IF(errnum != Z_OK && errnum != Z_STREAM_END, diag, VXT_ERR_INFLATE,
                 "%s: gzip data is invalid: %s", p->path, why);
    VXT__FAIL_IF(!ok || got != want, diag, VXT_ERR_TRUNCATED,
                 "%s: gzip data inflates to fewer bytes than the %llu the header %s needs (after %ld line(s) "
                 "and %ld byte(s) skipped)",
                 p->path, (unsigned long long)want, p->header ? p->header : p->path, p->line_skip,
                 p->byte_skip);
    VXT__FAIL_IF(more > 0, diag, VXT_ERR_CORRUPT,
                 "%s: gzip data is longer than the %llu bytes the header %s gives", p->path,
                 (unsigned long long)want, p->header ? p->header : p->path);
    return VXT_OK;
}

static vxt_result read_raw(const vxt__data_part *p, FILE *f, uint64_t have, uint8_t *dst, uint64_t want,
                           vxt_diag *diag) {
    char needs[600], from[48] = "";
    if (p->header)
        snprintf(needs, sizeof needs, "the header %s", p->header);
    else
        snprintf(needs, sizeof needs, "the volume");
    uint64_t at = p->offset;
    if (p->byte_skip < 0) { /* NRRD "byte skip: -1": the data end the file */
        VXT__FAIL_IF(have < at || have - at < want, diag, VXT_ERR_TRUNCATED,
                     "%s: has %llu bytes, %s needs %llu", p->path, (unsigned long long)have, needs,
                     (unsigned long long)want);
        at = have - want;
    } else {
        if (fseeko(f, (off_t)at, SEEK_SET) != 0 || !skip_lines_raw(f, p->line_skip))
            return vxt__fail(diag, VXT_ERR_TRUNCATED, "%s: ends within the %ld line(s) %s skips", p->path,
                             p->line_skip, needs);
        at = (uint64_t)ftello(f) + (uint64_t)p->byte_skip;
    }
    if (at) snprintf(from, sizeof from, " from byte %llu", (unsigned long long)at);
    VXT__FAIL_IF(have < at || have - at < want, diag, VXT_ERR_TRUNCATED,
                 "%s: has %llu bytes, %s needs %llu%s", p->path, (unsigned long long)have, needs,
                 (unsigned long long)want, from);
    VXT__FAIL_IF(p->whole && have - at > want, diag, VXT_ERR_CORRUPT,
                 "%s: has %llu bytes, the dimensions %s%s say %llu%s (wrong sizes or type?)", p->path,
                 (unsigned long long)have, p->header ? "in " : "", p->header ? p->header : "",
                 (unsigned long long)want, from);
    VXT__FAIL_IF(fseeko(f, (off_t)at, SEEK_SET) != 0 || fread(dst, 1, (size_t)want, f) != want, diag,
                 VXT_ERR_IO, "%s: read failed", p->path);
    return VXT_OK;
}

vxt_result vxt__read_data(const vxt__data_part *p, uint8_t *dst, uint64_t want, vxt_diag *diag) {
    FILE *f;
    uint64_t have;
    VXT__FORWARD(vxt__open_regular(p->path, &f, &have, diag));
    vxt_result r = p->gz ? read_gz(p, f, dst, want, diag) : read_raw(p, f, have, dst, want, diag);
    fclose(f);
    return r;
}

static const char *type_name(vxt_voxel_type t) {
    return t == VXT_VOXEL_U8    ? "uint8"
           : t == VXT_VOXEL_U16 ? "uint16"
           : t == VXT_VOXEL_I16 ? "int16"
                                : "float32";
}

vxt_result vxt_volume_load_raw(const char *path, const uint32_t dims[3], vxt_voxel_type type, int big_endian,
                               const double spacing[3], const double origin[3], const vxt_volume_options *opt,
                               vxt_volume **out, vxt_diag *diag) {
    if (out) *out = NULL;
    VXT__FAIL_IF(!path || !dims || !out, diag, VXT_ERR_INVALID_ARG, "path, dims or out is NULL");
    vxt_volume_options o;
    uint64_t bytes;
    vxt_result r = vxt__volume_options(opt, &o, diag);
    if (r == VXT_OK) r = vxt__volume_check_dims(dims, type, &o, &bytes, diag);
    if (r != VXT_OK) return r;
    uint8_t *buf = vxt__malloc(o.alloc, (size_t)bytes);
    VXT__FAIL_IF(!buf, diag, VXT_ERR_NOMEM, "%s: out of memory for %llu bytes", path,
                 (unsigned long long)bytes);
    vxt__data_part part = {path, NULL, 0, 0, 0, 0, 1};
    r = vxt__read_data(&part, buf, bytes, diag);
    if (r == VXT_ERR_CORRUPT || r == VXT_ERR_TRUNCATED) {
        char m[sizeof diag->message];
        snprintf(m, sizeof m, "%s", diag ? diag->message : "");
        r = vxt__fail(diag, r, "%.180s; raw %u x %u x %u %s", m, dims[0], dims[1], dims[2], type_name(type));
    }
    double one[3] = {1, 1, 1};
    if (r == VXT_OK)
        r = vxt_volume_create(dims, type, big_endian, buf, (size_t)bytes, spacing ? spacing : one, origin, &o,
                              out, diag);
    vxt__free(o.alloc, buf);
    return r;
}
