/* Filling node grids (grid3.h) at bake time: their node counts and
 * positions, and every node's value from a callback, threaded in z slabs.
 * Nothing a reader runs: a file's grids are decoded by model/grid3.c. */
#include "grid3.h"

#include <math.h>
#include <pthread.h>
#include <unistd.h>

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
