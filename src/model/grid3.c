/* Node grids over the box (grid3.h): geometry and payloads (the baker fills
 * them: bake/grid3_fill.c). */
#include "grid3.h"

#include <math.h>
#include <string.h>
#include <zlib.h>

vxt_result vxt__grid3_init(vxt__grid3 *g, const uint32_t n[3], const double lo[3], const double hi[3],
                           const vxt_allocator *a) {
    memset(g, 0, sizeof *g);
    memcpy(g->n, n, sizeof g->n);
    g->step = INFINITY;
    for (int k = 0; k < 3; k++) {
        g->lo[k] = lo[k];
        g->inv[k] = (n[k] - 1) / (hi[k] - lo[k]);
        double h = (hi[k] - lo[k]) / (n[k] - 1);
        g->step = h < g->step ? h : g->step;
    }
    g->stride[0] = 1;
    g->stride[1] = n[0];
    g->stride[2] = n[0] * n[1];
    g->v = vxt__malloc(a, vxt__grid3_count(g) * sizeof *g->v);
    return g->v ? VXT_OK : VXT_ERR_NOMEM;
}

void vxt__grid3_free(vxt__grid3 *g, const vxt_allocator *a) {
    vxt__free(a, g->v);
    g->v = NULL;
}

vxt_result vxt__grid3_check_dims(const uint32_t n[3], size_t bytes_per_node, uint64_t max_bytes,
                                 const char *what, vxt_diag *diag) {
    for (int k = 0; k < 3; k++)
        VXT__FAIL_IF(n[k] < VXT__GRID_MIN_NODES || n[k] > VXT__GRID_MAX_NODES, diag, VXT_ERR_CORRUPT,
                     "%s.nodes[%d] = %u: expected %d .. %d", what, k, n[k], VXT__GRID_MIN_NODES,
                     VXT__GRID_MAX_NODES);
    uint64_t count = (uint64_t)n[0] * n[1] * n[2];
    VXT__FAIL_IF(count * (bytes_per_node + sizeof(float)) > max_bytes, diag, VXT_ERR_LIMIT,
                 "%s: %u x %u x %u nodes decode past max_decoded_bytes %llu", what, n[0], n[1], n[2],
                 (unsigned long long)max_bytes);
    return VXT_OK;
}

vxt_result vxt__grid3_inflate(const uint8_t *in, size_t n, uint8_t *out, size_t want, const char *what,
                              vxt_diag *diag) {
    z_stream z;
    memset(&z, 0, sizeof z);
    int rc = inflateInit(&z);
    if (rc == Z_OK) {
        z.next_in = (Bytef *)in;
        z.avail_in = (uInt)n;
        z.next_out = out;
        z.avail_out = (uInt)want;
        rc = inflate(&z, Z_FINISH);
    }
    int whole = rc == Z_STREAM_END && z.total_out == want && z.avail_in == 0;
    unsigned long got = z.total_out;
    inflateEnd(&z);
    VXT__FAIL_IF(!whole, diag, VXT_ERR_INFLATE,
                 "%s: the zlib stream %s (%lu bytes out, %zu expected; zlib %d)", what,
                 rc == Z_STREAM_END ? "has bytes after its end or ends short" : "is damaged", got, want, rc);
    return VXT_OK;
}

void vxt__grid3_deflate(vxt__buf *b, const uint8_t *p, size_t count) {
    uLongf z = compressBound((uLong)count);
    size_t at = b->len;
    if (!vxt__buf_grow(b, (size_t)z)) return;
    if (compress2(b->p + at, &z, p, (uLong)count, 9) != Z_OK) {
        b->failed = 1;
        return;
    }
    b->len = at + (size_t)z;
}
