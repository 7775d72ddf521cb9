/* The C side of bench/python_batch.sh: time vxt_trace_batch on rays from a
 * file, the same arrays the Python side traces, and write the answers so the
 * two can be compared bit for bit.
 * usage: vxt_batch_time FILE.vxt RAYS.f64 TAU_OUT.f64 [REPEATS]
 *   RAYS.f64: n origins then n directions, 3n float64 each (native order). */
#include "stats.h"
#include "vxt.h"

#include <stdio.h>
#include <stdlib.h>

static double *read_all(const char *path, size_t *count) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    double *p = n > 0 ? malloc((size_t)n) : NULL;
    if (p && fread(p, 1, (size_t)n, f) != (size_t)n) {
        free(p);
        p = NULL;
    }
    fclose(f);
    *count = n > 0 ? (size_t)n / sizeof *p : 0;
    return p;
}

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr, "usage: vxt_batch_time FILE.vxt RAYS.f64 TAU_OUT.f64 [REPEATS]\n");
        return 2;
    }
    int reps = argc > 4 ? atoi(argv[4]) : 5;
    vxt_texture *t;
    vxt_diag d;
    if (vxt_open_file(argv[1], NULL, &t, &d) != VXT_OK) {
        fprintf(stderr, "vxt_batch_time: %s\n", d.message);
        return 1;
    }
    size_t m;
    double *rays = read_all(argv[2], &m);
    if (!rays || m % 6) {
        fprintf(stderr, "vxt_batch_time: %s: not 6n float64 values\n", argv[2]);
        return 1;
    }
    size_t n = m / 6;
    double *tau = malloc(n * sizeof *tau), best = 1e30;
    for (int r = 0; r < reps; r++) {
        double t0 = tool_now_s();
        vxt_trace_batch(t, n, rays, rays + 3 * n, tau, NULL); /* as the Python side: tau only */
        double s = tool_now_s() - t0;
        best = s < best ? s : best;
    }
    FILE *f = fopen(argv[3], "wb");
    int ok = f && fwrite(tau, sizeof *tau, n, f) == n;
    if (f) fclose(f);
    printf("%zu rays, best of %d: %.6f s, %.1f ns a ray\n", n, reps, best, best * 1e9 / (double)n);
    free(rays);
    free(tau);
    vxt_texture_free(t);
    return ok ? 0 : 1;
}
