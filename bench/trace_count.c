/* Instructions a lookup: n single vxt_trace calls, no hit, on view rays
 * (vxt_random_view_ray, seed 1) or IUR lines (vxt_random_line), in one
 * function for callgrind to count alone:
 *   valgrind --tool=callgrind --toggle-collect=trace_all build/vxt_trace_count FILE.vxt 20000 [iur]
 * then the collected count / n.  Prints the sum of the answers (so two builds'
 * answers can be compared too). */
#include "vxt.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

__attribute__((noinline)) static double trace_all(const vxt_texture *t, size_t n, const double *o,
                                                  const double *d) {
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += vxt_trace(t, o + 3 * i, d + 3 * i, NULL);
    return s;
}

int main(int argc, char **argv) {
    if (argc < 3 || atol(argv[2]) < 1) {
        fprintf(stderr, "usage: vxt_trace_count FILE.vxt N [iur]\n");
        return 2;
    }
    vxt_texture *t = NULL;
    vxt_diag dg;
    if (vxt_open_file(argv[1], NULL, &t, &dg) != VXT_OK) {
        fprintf(stderr, "%s\n", dg.message);
        return 1;
    }
    size_t n = (size_t)atol(argv[2]);
    int iur = argc > 3 && !strcmp(argv[3], "iur");
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    double *o = malloc(3 * n * sizeof *o), *d = malloc(3 * n * sizeof *d);
    if (!o || !d) return 1;
    uint64_t seed = 1;
    for (size_t i = 0; i < n; i++) {
        if (iur)
            vxt_random_line(&seed, in.box_min, in.box_max, o + 3 * i, d + 3 * i);
        else
            vxt_random_view_ray(&seed, in.box_min, in.box_max, o + 3 * i, d + 3 * i);
    }
    printf("%zu %s, sum of tau %.17g\n", n, iur ? "IUR lines" : "view rays", trace_all(t, n, o, d));
    free(o);
    free(d);
    vxt_texture_free(t);
    return 0;
}
