/* What the peer benchmarks share (peer_common.h): camera rays, the volume
 * loaded or a scene voxelized, its dense grid, best-of timing and the cost of
 * a march family at a given error. */
#include "peer_common.h"

#include "../tools/stats.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* CAMERAS pinhole cameras 2 box diagonals from the centre, aimed at it, each
 * a square image whose field of view holds the box's bounding sphere; rays in
 * scanline order, as a renderer shoots them. */
void peer_camera_rays(const double lo[3], const double hi[3], rays *R) {
    size_t w = (size_t)sqrt((double)R->n / CAMERAS);
    R->n = CAMERAS * w * w;
    double c[3], diag = 0;
    for (int a = 0; a < 3; a++) {
        c[a] = 0.5 * (lo[a] + hi[a]);
        diag += (hi[a] - lo[a]) * (hi[a] - lo[a]);
    }
    diag = sqrt(diag);
    uint64_t rng = 7;
    size_t k = 0;
    for (int cam = 0; cam < CAMERAS; cam++) {
        double z = 2 * vxt_random_uniform(&rng) - 1, ph = 6.283185307179586 * vxt_random_uniform(&rng);
        double s = sqrt(1 - z * z), f[3] = {-s * cos(ph), -s * sin(ph), -z}; /* forward */
        double eye[3] = {c[0] - 2 * diag * f[0], c[1] - 2 * diag * f[1], c[2] - 2 * diag * f[2]};
        double up0[3] = {fabs(f[2]) < 0.9 ? 0 : 1, 0, fabs(f[2]) < 0.9 ? 1 : 0}, r[3], u[3];
        r[0] = f[1] * up0[2] - f[2] * up0[1];
        r[1] = f[2] * up0[0] - f[0] * up0[2];
        r[2] = f[0] * up0[1] - f[1] * up0[0];
        double rl = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
        for (int a = 0; a < 3; a++)
            r[a] /= rl;
        u[0] = r[1] * f[2] - r[2] * f[1];
        u[1] = r[2] * f[0] - r[0] * f[2];
        u[2] = r[0] * f[1] - r[1] * f[0];
        double half = tan(asin(0.5 / 2.0)); /* the sphere of radius diag/2 seen from 2 diag */
        for (size_t py = 0; py < w; py++)
            for (size_t px = 0; px < w; px++, k++) {
                double sx = half * (2 * (px + 0.5) / w - 1), sy = half * (2 * (py + 0.5) / w - 1), l = 0;
                double *o = R->o + 3 * k, *d = R->d + 3 * k;
                for (int a = 0; a < 3; a++) {
                    o[a] = eye[a];
                    d[a] = f[a] + sx * r[a] + sy * u[a];
                    l += d[a] * d[a];
                }
                for (int a = 0; a < 3; a++)
                    d[a] /= sqrt(l);
            }
    }
}

double peer_now_best(double *best, double t0) {
    double el = tool_now_s() - t0;
    if (el < *best) *best = el;
    return el;
}

/* A march row with a cheaper one of its family at the same step (the dense
 * march with and without the skip: their p99 differ in the last digits). */
static int slower_twin(const row *rows, int nr, const row *r) {
    for (int i = 0; i < nr; i++)
        if (&rows[i] != r && rows[i].family == r->family && rows[i].step == r->step && rows[i].ns < r->ns)
            return 1;
    return 0;
}

/* The cost of a march family at p99 `p` (log-log between the steps that
 * bracket it); *bound: -1 when no step is that accurate (the finest step's
 * cost, a lower bound), +1 when every step is (the coarsest's, an upper bound). */
double peer_cost_at(const row *rows, int nr, int family, double p, int *bound) {
    const row *fine = NULL, *coarse = NULL;
    for (int i = 0; i < nr; i++) {
        const row *r = &rows[i];
        if (r->family != family || slower_twin(rows, nr, r)) continue;
        if (r->p99 <= p && (!fine || r->ns < fine->ns)) fine = r; /* the cheapest accurate enough */
        if (r->p99 > p && (!coarse || r->p99 < coarse->p99 || (r->p99 == coarse->p99 && r->ns < coarse->ns)))
            coarse = r; /* the most accurate too coarse, the cheaper of equals */
    }
    *bound = 0;
    if (!fine) {
        *bound = -1;
        return coarse ? coarse->ns : NAN;
    }
    if (!coarse || coarse->ns >= fine->ns || !(fine->p99 > 0)) {
        *bound = coarse ? 0 : 1;
        return fine->ns;
    }
    double s = (log(p) - log(fine->p99)) / (log(coarse->p99) - log(fine->p99));
    return exp(log(fine->ns) + s * (log(coarse->ns) - log(fine->ns)));
}

typedef struct vox_job {
    const vxt_scene *sc;
    uint32_t n[3];
    double org[3], sp[3];
    float *val;
    uint32_t next; /* the next z slab, under mu */
    pthread_mutex_t mu;
} vox_job;

static void *vox_worker(void *arg) {
    vox_job *J = arg;
    for (;;) {
        pthread_mutex_lock(&J->mu);
        uint32_t z = J->next++;
        pthread_mutex_unlock(&J->mu);
        if (z >= J->n[2]) return NULL;
        for (uint32_t y = 0; y < J->n[1]; y++)
            for (uint32_t x = 0; x < J->n[0]; x++) {
                double p[3] = {J->org[0] + x * J->sp[0], J->org[1] + y * J->sp[1], J->org[2] + z * J->sp[2]};
                J->val[x + J->n[0] * (y + (size_t)J->n[1] * z)] = (float)vxt_scene_density(J->sc, p);
            }
    }
}

/* A scene's density at the centres of N voxels along its box's longest edge
 * (proportionally on the others), float32, sampled on two threads. */
static vxt_volume *voxelize(const char *path, int N) {
    vxt_scene *sc = NULL;
    vxt_diag dg;
    if (vxt_scene_create(NULL, &sc) != VXT_OK || vxt_scene_load(sc, path, &dg) != VXT_OK) {
        fprintf(stderr, "%s\n", dg.message);
        vxt_scene_free(sc);
        return NULL;
    }
    vox_job J = {.sc = sc, .next = 0};
    double lo[3], hi[3];
    vxt_scene_box(sc, lo, hi);
    double e = fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2])), h = e / N;
    for (int a = 0; a < 3; a++) {
        J.n[a] = (uint32_t)fmax(2, lround((hi[a] - lo[a]) / h));
        J.sp[a] = (hi[a] - lo[a]) / J.n[a];
        J.org[a] = lo[a] + 0.5 * J.sp[a];
    }
    size_t total = (size_t)J.n[0] * J.n[1] * J.n[2];
    J.val = malloc(total * sizeof *J.val);
    if (!J.val) return NULL;
    pthread_mutex_init(&J.mu, NULL);
    pthread_t tid;
    int two = pthread_create(&tid, NULL, vox_worker, &J) == 0;
    vox_worker(&J);
    if (two) pthread_join(tid, NULL);
    pthread_mutex_destroy(&J.mu);
    vxt_volume_options vo;
    vxt_volume_options_init(&vo);
    vxt_volume *v = NULL;
    vxt_result r =
        vxt_volume_create(J.n, VXT_VOXEL_F32, 0, J.val, total * sizeof *J.val, J.sp, J.org, &vo, &v, &dg);
    free(J.val);
    vxt_scene_free(sc);
    if (r != VXT_OK) fprintf(stderr, "%s: %s\n", path, dg.message);
    return r == VXT_OK ? v : NULL;
}

vxt_volume *peer_load(const char *path, double scale, const char *grid, int voxels) {
    vxt_volume_options vo;
    vxt_volume_options_init(&vo);
    vo.scale = scale;
    vxt_volume *v = NULL;
    vxt_diag dg;
    const char *dot = strrchr(path, '.');
    if (dot && !strcmp(dot, ".scene")) return voxelize(path, voxels);
    vxt_result r = dot && !strcmp(dot, ".vdb") ? vxt_volume_load_vdb(path, grid, &vo, &v, &dg)
                                               : vxt_volume_load_nrrd(path, &vo, &v, &dg);
    if (r != VXT_OK) {
        fprintf(stderr, "%s\n", dg.message);
        return NULL;
    }
    double m[12];
    if (vxt_volume_transform(v, m)) {
        fprintf(stderr, "%s: a volume under a transform is not marched here\n", path);
        vxt_volume_free(v);
        return NULL;
    }
    return v;
}

/* The volume's voxels as the dense grid both marches read. */
int peer_dense_of(const vxt_volume *v, march_dense *g) {
    uint32_t n[3];
    double sp[3], org[3];
    vxt_volume_grid(v, n, sp, org);
    size_t total = (size_t)n[0] * n[1] * n[2];
    float *val = malloc(total * sizeof *val);
    if (!val) return 0;
    for (size_t i = 0; i < total; i++) {
        size_t x = i % n[0], y = i / n[0] % n[1], z = i / ((size_t)n[0] * n[1]);
        double p[3] = {org[0] + x * sp[0], org[1] + y * sp[1], org[2] + z * sp[2]};
        val[i] = (float)vxt_volume_density(v, p); /* exact at a centre */
    }
    if (march_dense_init(g, n, org, sp, val)) return 1;
    free(val);
    return 0;
}
