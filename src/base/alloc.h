/* Allocation through the allocator hooks, growable buffers and diagnostics (alloc.c). */
#ifndef VXT_ALLOC_H
#define VXT_ALLOC_H

#include "vxt.h"

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

/* ---- allocation (alloc.c) ---- */
void *vxt__malloc(const vxt_allocator *a, size_t n);
void *vxt__calloc(const vxt_allocator *a, size_t count, size_t size);
void *vxt__realloc(const vxt_allocator *a, void *p, size_t n);
void vxt__free(const vxt_allocator *a, void *p);
char *vxt__strdup(const vxt_allocator *a, const char *s);

/* ---- growable byte buffer (alloc.c); `failed` sticks after an allocation failure ---- */
typedef struct vxt__buf {
    uint8_t *p;
    size_t len, cap;
    const vxt_allocator *a;
    int failed;
} vxt__buf;
/* Append n zero bytes; returns where they start, or NULL. */
uint8_t *vxt__buf_grow(vxt__buf *b, size_t n);
/* Append n bytes; 0 on success. */
int vxt__buf_put(vxt__buf *b, const void *p, size_t n);

/* ---- size-tagged output structs (include/vxt.h "information") ---- */
/* The size of a struct as 1.0 defined it: up to the end of its last 1.0 member
 * (frozen: members added later come after it). */
#define VXT__SIZE_1_0(T, last) (offsetof(T, last) + sizeof(((T *)0)->last))
/* Copy `full` filled bytes of src into the caller's struct dst, whose first
 * member is struct_size: nothing at or past dst's struct_size is written (0
 * means v1, the 1.0 size), nor struct_size itself.  0 if struct_size is too
 * small to hold itself. */
int vxt__put_sized(void *dst, const void *src, size_t full, size_t v1);
/* The mirror for a struct the caller fills: its first min(struct_size, full)
 * bytes into dst (zeroed by the caller); 0 if struct_size is too small. */
int vxt__get_sized(void *dst, const void *src, size_t full, size_t v1);
/* An init of a struct the caller then fills: the first min(size, full) bytes
 * of the defaults in src into dst, its struct_size (the first member) set to
 * that count; nothing if size cannot hold struct_size. */
void vxt__init_sized(void *dst, size_t size, void *src, size_t full);

/* ---- files (alloc.c) ---- */
/* Open path for reading, refusing what is not a regular file (a directory,
 * a device) with a message naming it; *size is its length. */
vxt_result vxt__open_regular(const char *path, FILE **f, uint64_t *size, vxt_diag *diag);

/* Write path atomically: `produce` writes the bytes through write(sink, ..)
 * into a temporary file beside it, renamed over path on success; on failure
 * nothing is left and an existing path is untouched. */
vxt_result vxt__write_atomic(const char *path, const vxt_allocator *ap,
                             vxt_result (*produce)(void *user, vxt_write_fn write, void *sink,
                                                   vxt_diag *diag),
                             void *user, vxt_diag *diag);

/* A checksum mismatch.  Fuzzing builds accept bad checksums (as libpng's do)
 * so that mutations reach the parsers behind them; every other check still
 * runs. */
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
#define VXT__CRC_BAD(got, want) ((void)(got), (void)(want), 0)
#else
#define VXT__CRC_BAD(got, want) ((got) != (want))
#endif

/* ---- diagnostics (alloc.c) ---- */
/* Record code and a printf-style message in d (may be NULL); returns code. */
vxt_result vxt__fail(vxt_diag *d, vxt_result code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* The library's one error idiom (after zstd's RETURN_ERROR_IF and
 * FORWARD_IF_ERROR): VXT__FAIL_IF returns a new failure with its message;
 * VXT__FORWARD returns a callee's failure unchanged, its message already in
 * the diag.  Unconditional failures are `return vxt__fail(...)`. */
#define VXT__FAIL_IF(cond, diag, code, ...)                                                                  \
    do {                                                                                                     \
        if (cond) return vxt__fail((diag), (code), __VA_ARGS__);                                             \
    } while (0)
#define VXT__FORWARD(expr)                                                                                   \
    do {                                                                                                     \
        const vxt_result vxt__forwarded = (expr);                                                            \
        if (vxt__forwarded != VXT_OK) return vxt__forwarded;                                                 \
    } while (0)

#endif
