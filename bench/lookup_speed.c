/* Lookup speed of .vxt files on the same random lines: single vxt_trace calls
 * against vxt_trace_batch, one thread, best of five passes.  Prints a
 * Markdown table.  usage: vxt_lookup_speed [--rays N] FILE.vxt...
 * Lines: isotropic uniform random lines through each file's box (vxt_random_line). */
#include "../tools/stats.h"
#include "vxt.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int main(int argc, char **argv) {
    size_t n = 200000;
    int first = 1;
    if (argc > 2 && !strcmp(argv[1], "--rays")) {
        n = (size_t)atol(argv[2]);
        first = 3;
    }
    if (first >= argc || n == 0) {
        fprintf(stderr, "usage: vxt_lookup_speed [--rays N] FILE.vxt...\n");
        return 2;
    }
    double *o = malloc(n * 3 * sizeof *o), *d = malloc(n * 3 * sizeof *d), *tau = malloc(n * sizeof *tau);
    if (!o || !d || !tau) return 1;
    printf(
        "| file | kind | interp | values | resident MB | single ns/ray | batch ns/ray | batch speed-up |\n");
    printf("|---|---|---|---|---|---|---|---|\n");
    for (int fi = first; fi < argc; fi++) {
        vxt_texture *t = NULL;
        vxt_diag dg;
        if (vxt_open_file(argv[fi], NULL, &t, &dg) != VXT_OK) {
            fprintf(stderr, "%s\n", dg.message);
            return 1;
        }
        vxt_info in;
        vxt_texture_info(t, &in);
        uint64_t rng = 2026;
        for (size_t i = 0; i < n; i++)
            vxt_random_line(&rng, in.box_min, in.box_max, o + 3 * i, d + 3 * i);
        double single = 1e30, batch = 1e30, sink = 0;
        for (int pass = 0; pass < 5; pass++) {
            double t0 = tool_now_s();
            for (size_t i = 0; i < n; i++)
                sink += vxt_trace(t, o + 3 * i, d + 3 * i, NULL);
            double t1 = tool_now_s();
            vxt_trace_batch(t, n, o, d, tau, NULL);
            double t2 = tool_now_s();
            sink += tau[n / 2];
            if (t1 - t0 < single) single = t1 - t0;
            if (t2 - t1 < batch) batch = t2 - t1;
        }
        printf("| %s | %s | %s | %llu | %.1f | %.0f | %.0f | %.2fx |\n", argv[fi], vxt_param_name(in.param),
               vxt_interp_name(in.interp), (unsigned long long)in.value_count, in.value_count * 4 / 1e6,
               1e9 * single / n, 1e9 * batch / n, single / batch);
        if (sink == -1) printf("(unreachable)\n");
        vxt_texture_free(t);
    }
    free(o);
    free(d);
    free(tau);
    return 0;
}
