/* Allocator hooks, diagnostics and result strings. */
#include "alloc.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

void *vxt__malloc(const vxt_allocator *a, size_t n) {
    if (n == 0) n = 1;
    return a ? a->malloc_fn(a->user, n) : malloc(n);
}

void *vxt__calloc(const vxt_allocator *a, size_t count, size_t size) {
    if (size != 0 && count > SIZE_MAX / size) return NULL;
    size_t n = count * size;
    void *p = vxt__malloc(a, n);
    if (p) memset(p, 0, n > 0 ? n : 1);
    return p;
}

void *vxt__realloc(const vxt_allocator *a, void *p, size_t n) {
    if (n == 0) n = 1;
    return a ? a->realloc_fn(a->user, p, n) : realloc(p, n);
}

void vxt__free(const vxt_allocator *a, void *p) {
    if (!p) return;
    if (a)
        a->free_fn(a->user, p);
    else
        free(p);
}

char *vxt__strdup(const vxt_allocator *a, const char *s) {
    size_t n = strlen(s) + 1;
    char *d = vxt__malloc(a, n);
    if (d) memcpy(d, s, n);
    return d;
}

uint8_t *vxt__buf_grow(vxt__buf *b, size_t n) {
    if (b->failed) return NULL;
    if (n > SIZE_MAX - b->len) {
        b->failed = 1;
        return NULL;
    }
    if (b->len + n > b->cap) {
        size_t cap = b->cap ? b->cap : 1024;
        while (cap < b->len + n)
            cap = cap > SIZE_MAX / 2 ? b->len + n : cap * 2;
        uint8_t *q = vxt__realloc(b->a, b->p, cap);
        if (!q) {
            b->failed = 1;
            return NULL;
        }
        b->p = q;
        b->cap = cap;
    }
    uint8_t *at = b->p + b->len;
    memset(at, 0, n);
    b->len += n;
    return at;
}

int vxt__buf_put(vxt__buf *b, const void *p, size_t n) {
    uint8_t *at = vxt__buf_grow(b, n);
    if (!at) return -1;
    if (n) memcpy(at, p, n);
    return 0;
}

vxt_result vxt__fail(vxt_diag *d, vxt_result code, const char *fmt, ...) {
    if (d) {
        va_list ap;
        va_start(ap, fmt);
        d->code = code;
        vsnprintf(d->message, sizeof d->message, fmt, ap);
        va_end(ap);
    }
    return code;
}

const char *vxt_version(int *major, int *minor, int *patch, int *format_major, int *format_minor) {
    if (major) *major = VXT_VERSION_MAJOR;
    if (minor) *minor = VXT_VERSION_MINOR;
    if (patch) *patch = VXT_VERSION_PATCH;
    if (format_major) *format_major = VXT_FORMAT_MAJOR;
    if (format_minor) *format_minor = VXT_FORMAT_MINOR;
    return VXT_VERSION_STRING;
}

int vxt__put_sized(void *dst, const void *src, size_t full, size_t v1) {
    size_t n;
    memcpy(&n, dst, sizeof n);
    if (n == 0) n = v1;
    if (n < sizeof n) return 0;
    if (n > full) n = full;
    memcpy((char *)dst + sizeof n, (const char *)src + sizeof n, n - sizeof n);
    return 1;
}

void vxt__init_sized(void *dst, size_t size, void *src, size_t full) {
    if (!dst || size < sizeof size) return;
    size_t n = size < full ? size : full;
    memcpy(src, &n, sizeof n);
    memcpy(dst, src, n);
}

int vxt__get_sized(void *dst, const void *src, size_t full, size_t v1) {
    size_t n;
    memcpy(&n, src, sizeof n);
    if (n == 0) n = v1;
    if (n < sizeof n) return 0;
    memcpy(dst, src, n < full ? n : full);
    return 1;
}

const char *vxt_strerror(vxt_result r) {
    switch (r) {
    case VXT_OK: return "success";
    case VXT_ERR_INVALID_ARG: return "invalid argument";
    case VXT_ERR_NOMEM: return "out of memory";
    case VXT_ERR_IO: return "input/output error";
    case VXT_ERR_TRUNCATED: return "input is truncated";
    case VXT_ERR_MAGIC: return "not a .vxt file (bad magic)";
    case VXT_ERR_VERSION: return "unsupported container version";
    case VXT_ERR_UNSUPPORTED: return "unsupported required feature";
    case VXT_ERR_CRC: return "checksum mismatch";
    case VXT_ERR_CORRUPT: return "invalid field value";
    case VXT_ERR_LIMIT: return "declared size exceeds a limit";
    case VXT_ERR_INFLATE: return "compressed data is invalid";
    case VXT_ERR_CANCELLED: return "cancelled";
    case VXT_ERR_PARSE: return "parse error";
    }
    return "unknown error";
}

vxt_result vxt__open_regular(const char *path, FILE **f, uint64_t *size, vxt_diag *diag) {
    *f = fopen(path, "rb");
    VXT__FAIL_IF(!*f, diag, VXT_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(*f), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(*f);
        *f = NULL;
        return vxt__fail(diag, VXT_ERR_IO, "%s: not a regular file (a directory or a device?)", path);
    }
    *size = (uint64_t)st.st_size;
    return VXT_OK;
}

typedef struct file_sink {
    int fd;
} file_sink;

static int fd_write(void *user, const void *data, size_t size) {
    file_sink *s = user;
    const uint8_t *p = data;
    while (size) {
        ssize_t n = write(s->fd, p, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return -1;
        p += n;
        size -= (size_t)n;
    }
    return 0;
}

vxt_result vxt__write_atomic(const char *path, const vxt_allocator *ap,
                             vxt_result (*produce)(void *user, vxt_write_fn write, void *sink,
                                                   vxt_diag *diag),
                             void *user, vxt_diag *diag) {
    size_t n = strlen(path);
    char *tmp = vxt__malloc(ap, n + 16);
    VXT__FAIL_IF(!tmp, diag, VXT_ERR_NOMEM, "out of memory");
    memcpy(tmp, path, n);
    memcpy(tmp + n, ".tmp.XXXXXX", 12);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        vxt_result r = vxt__fail(diag, VXT_ERR_IO, "%s: cannot create a temporary file beside it: %s", path,
                                 strerror(errno));
        vxt__free(ap, tmp);
        return r;
    }
    file_sink s = {fd};
    vxt_result r = produce(user, fd_write, &s, diag);
    if (r == VXT_ERR_IO)
        r = vxt__fail(diag, VXT_ERR_IO, "%s: write failed: %s", path, strerror(errno ? errno : EIO));
    if (r == VXT_OK && fsync(fd) != 0 && errno != EINVAL)
        r = vxt__fail(diag, VXT_ERR_IO, "%s: fsync failed: %s", path, strerror(errno));
    if (close(fd) != 0 && r == VXT_OK)
        r = vxt__fail(diag, VXT_ERR_IO, "%s: close failed: %s", path, strerror(errno));
    if (r == VXT_OK) {
        chmod(tmp, 0644); /* mkstemp made it 0600 */
        if (rename(tmp, path) != 0)
            r = vxt__fail(diag, VXT_ERR_IO, "%s: rename from temporary failed: %s", path, strerror(errno));
    }
    if (r != VXT_OK) unlink(tmp);
    vxt__free(ap, tmp);
    return r;
}
