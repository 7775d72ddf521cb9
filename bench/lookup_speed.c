/* Lookup speed of .vxt files on the same random lines: single vxt_trace calls
 * against vxt_trace_batch, one thread, best of five passes.  Prints a
 * Markdown table.  usage: vxt_lookup_speed [--rays N] [--half] [--q8] [--view | --camera] FILE.vxt...
 * Lines: isotropic uniform random lines through each file's box (vxt_random_line),
 * with --view view rays from around it (vxt_random_view_ray), with --camera the
 * peer benchmarks' camera rays (peer_camera_rays: 8 pinhole cameras, scanline
 * order, misses included; N rounded down to 8 squares).
 * --half, --q8: each face-pair file also with its tables held as binary16, in 8 bits.
 * The `hit` column: vxt_trace filling a vxt_hit, with its radiance when the file
 * has radiance tables (a lit lookup); `lit batch`: vxt_trace_batch_lit on such a
 * file (tau and radiance, bit for bit the hits'). */
#include "../tools/stats.h"
#include "peer_common.h"
#include "vxt.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* One row: file `path` opened with its tables held as `form`, timed on the n lines o, d. */
static int time_file(const char *path, int form, int view, size_t n, double *o, double *d, double *tau,
                     double *rgb) { /* view: 0 IUR lines, 1 view rays, 2 camera rays */
    vxt_texture *t = NULL;
    vxt_diag dg;
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.resident = form;
    if (vxt_open_file(path, &oo, &t, &dg) != VXT_OK) {
        fprintf(stderr, "%s\n", dg.message);
        return 1;
    }
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    if (form && (int)in.resident != form) { /* per-face: float32 only, measured already */
        vxt_texture_free(t);
        return 0;
    }
    uint64_t rng = 2026;
    if (view == 2) {
        rays R = {"camera", n, o, d, NULL};
        peer_camera_rays(in.box_min, in.box_max, &R);
        n = R.n;
    }
    for (size_t i = 0; i < n && view < 2; i++)
        if (view)
            vxt_random_view_ray(&rng, in.box_min, in.box_max, o + 3 * i, d + 3 * i);
        else
            vxt_random_line(&rng, in.box_min, in.box_max, o + 3 * i, d + 3 * i);
    double single = 1e30, batch = 1e30, hit = 1e30, litb = 1e30, sink = 0;
    for (int pass = 0; pass < 5; pass++) {
        double t0 = tool_now_s();
        for (size_t i = 0; i < n; i++)
            sink += vxt_trace(t, o + 3 * i, d + 3 * i, NULL);
        double t1 = tool_now_s();
        vxt_trace_batch(t, n, o, d, tau, NULL);
        double t2 = tool_now_s();
        sink += tau[n / 2];
        for (size_t i = 0; i < n; i++) {
            vxt_hit h = {.struct_size = sizeof h};
            sink += vxt_trace(t, o + 3 * i, d + 3 * i, &h) + h.radiance[0];
        }
        double t3 = tool_now_s();
        if (in.radiance) vxt_trace_batch_lit(t, n, o, d, tau, rgb);
        double t4 = tool_now_s();
        sink += rgb[n];
        if (t1 - t0 < single) single = t1 - t0;
        if (t2 - t1 < batch) batch = t2 - t1;
        if (t3 - t2 < hit) hit = t3 - t2;
        if (t4 - t3 < litb) litb = t4 - t3;
    }
    char lb[32] = "—";
    if (in.radiance) snprintf(lb, sizeof lb, "%.0f", 1e9 * litb / n);
    printf("| %s | %s | %s | %s | %llu | %.1f | %.0f | %.0f | %.2fx | %.0f%s | %s |\n", path,
           vxt_param_name(in.param), vxt_interp_name(in.interp),
           in.resident == VXT_RESIDENT_Q8 ? "q8"
           : in.half_tables               ? "binary16"
                                          : "float32",
           (unsigned long long)in.value_count,
           in.value_count *
               (in.resident == VXT_RESIDENT_Q8 ? 1
                : in.half_tables               ? 2
                                               : 4) /
               1e6,
           1e9 * single / n, 1e9 * batch / n, single / batch, 1e9 * hit / n, in.radiance ? " (lit)" : "", lb);
    if (sink == -1) printf("(unreachable)\n");
    vxt_texture_free(t);
    return 0;
}

int main(int argc, char **argv) {
    size_t n = 200000;
    int first = 1, forms = 1, view = 0; /* bit f: measure form f */
    for (; first < argc && argv[first][0] == '-'; first++) {
        if (!strcmp(argv[first], "--rays") && first + 1 < argc)
            n = (size_t)atol(argv[++first]);
        else if (!strcmp(argv[first], "--half"))
            forms |= 1 << VXT_RESIDENT_F16;
        else if (!strcmp(argv[first], "--q8"))
            forms |= 1 << VXT_RESIDENT_Q8;
        else if (!strcmp(argv[first], "--view"))
            view = 1;
        else if (!strcmp(argv[first], "--camera"))
            view = 2;
        else
            break;
    }
    if (first >= argc || n == 0 || (view == 2 && n < 8)) { /* --camera: 8 squares of rays */
        fprintf(stderr,
                "usage: vxt_lookup_speed [--rays N] [--half] [--q8] [--view | --camera] FILE.vxt...\n");
        return 2;
    }
    double *o = malloc(n * 3 * sizeof *o), *d = malloc(n * 3 * sizeof *d), *tau = malloc(n * sizeof *tau),
           *rgb = calloc(n * 3, sizeof *rgb);
    if (!o || !d || !tau || !rgb) return 1;
    printf("| file | kind | interp | tables | values | resident MB | single ns/ray | batch ns/ray | batch "
           "speed-up | hit ns/ray | lit batch ns/ray |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    int rc = 0;
    for (int fi = first; fi < argc && !rc; fi++)
        for (int f = VXT_RESIDENT_F32; f <= VXT_RESIDENT_Q8 && !rc; f++)
            if (forms >> f & 1) rc = time_file(argv[fi], f, view, n, o, d, tau, rgb);
    free(rgb);
    free(o);
    free(d);
    free(tau);
    return rc;
}
