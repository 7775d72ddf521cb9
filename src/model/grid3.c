/* Node grids over the box (grid3.h): geometry, threaded filling, payloads. */
#include "grid3.h"

#include <math.h>
#include <pthread.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

int vxt__grid3_dims(const double lo[3], const double hi[3], int cells, uint32_t n[3]) {
    if (cells < 1 || cells > VXT__GRID_MAX_NODES - 1) return 0;
    double ext = 0;
    for (int k = 0; k < 3; k++)
        ext = hi[k] - lo[k] > ext ? hi[k] - lo[k] : ext;
    for (int k = 0; k < 3; k++) {
        double c = ceil(cells * (hi[k] - lo[k]) / ext - 1e-9);
        n[k] = 1 + (uint32_t)(c < 1 ? 1 : c > cells ? cells : c);
    }
    return 1;
}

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

void vxt__grid3_node(const vxt__grid3 *g, const double hi[3], const uint32_t ix[3], double p[3]) {
    for (int k = 0; k < 3; k++)
        p[k] = ix[k] == g->n[k] - 1 ? hi[k] : g->lo[k] + (hi[k] - g->lo[k]) * ix[k] / (g->n[k] - 1);
}

typedef struct fill_job {
    const vxt__grid3 *g;
    const double *hi;
    vxt__node_fn fn;
    const void *ctx;
    double *out;
    uint32_t z0, z1;
} fill_job;

static void *fill_slab(void *arg) {
    const fill_job *j = arg;
    const vxt__grid3 *g = j->g;
    for (uint32_t z = j->z0; z < j->z1; z++)
        for (uint32_t y = 0; y < g->n[1]; y++)
            for (uint32_t x = 0; x < g->n[0]; x++) {
                uint32_t ix[3] = {x, y, z};
                double p[3];
                vxt__grid3_node(g, j->hi, ix, p);
                j->out[((size_t)z * g->n[1] + y) * g->n[0] + x] = j->fn(j->ctx, p, ix);
            }
    return NULL;
}

void vxt__grid3_fill(const vxt__grid3 *g, const double hi[3], vxt__node_fn fn, const void *ctx, double *out,
                     int threads) {
    enum { MAXT = 64 };
    fill_job jobs[MAXT];
    pthread_t tid[MAXT];
    int started[MAXT] = {0};
    if (threads <= 0) {
        long c = sysconf(_SC_NPROCESSORS_ONLN);
        threads = c < 1 ? 1 : c > MAXT ? MAXT : (int)c;
    }
    int n = threads > MAXT ? MAXT : threads;
    if ((uint32_t)n > g->n[2]) n = (int)g->n[2];
    for (int i = 0; i < n; i++) {
        jobs[i] = (fill_job){g,
                             hi,
                             fn,
                             ctx,
                             out,
                             (uint32_t)((uint64_t)g->n[2] * i / n),
                             (uint32_t)((uint64_t)g->n[2] * (i + 1) / n)};
        if (i) started[i] = pthread_create(&tid[i], NULL, fill_slab, &jobs[i]) == 0;
    }
    fill_slab(&jobs[0]);
    for (int i = 1; i < n; i++)
        if (started[i])
            pthread_join(tid[i], NULL);
        else
            fill_slab(&jobs[i]); /* no thread: the caller takes its slab */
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
