/* vxt trace: rays from a file or stdin against a texture (whole, lazy or streamed). */
#include "stats.h"
#include "tool.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* Read the texture from a pipe through the incremental decoder. */
static vxt_texture *stream_stdin_or_die(int partial) {
    vxt_stream *s;
    vxt_diag d;
    if (vxt_stream_create(NULL, &s, &d) != VXT_OK) {
        fprintf(stderr, "%s: %s\n", prog, d.message);
        exit(1);
    }
    static uint8_t buf[1 << 16];
    size_t n;
    vxt_result r = VXT_OK;
    while (r == VXT_OK && (n = fread(buf, 1, sizeof buf, stdin)) > 0)
        r = vxt_stream_feed(s, buf, n, &d);
    if (r == VXT_OK && ferror(stdin)) {
        fprintf(stderr, "%s: stdin: read error: %s\n", prog, strerror(errno));
        exit(1);
    }
    if (r == VXT_OK) r = vxt_stream_finish(s, &d);
    vxt_stream_status st = {.struct_size = sizeof st};
    vxt_stream_get_status(s, &st);
    if (r != VXT_OK) {
        if (r != VXT_ERR_TRUNCATED || !partial || !st.have_texture) {
            fprintf(stderr, "%s: stdin: %s (%s)%s\n", prog, d.message, vxt_strerror(r),
                    r == VXT_ERR_TRUNCATED && !partial ? "; --partial answers from what arrived" : "");
            exit(1);
        }
        fprintf(stderr,
                "%s: stdin: partial input: %llu of %llu bytes (%.1f %%), %zu of %zu chunks, finest complete "
                "level %d\n",
                prog, (unsigned long long)st.bytes_fed, (unsigned long long)st.file_size,
                st.file_size ? 100.0 * (double)st.bytes_fed / (double)st.file_size : 0.0, st.chunks_done,
                st.chunk_count, st.finest_complete);
    }
    vxt_texture *t = vxt_stream_take(s);
    vxt_stream_free(s);
    return t;
}

/* "ox oy oz dx dy dz" into v; 0 (with a message) if it is not six finite
 * numbers with a non-zero direction. */
static int parse_ray(char *p, double v[6], const char *rname, long ln, int segments) {
    int n = 0;
    char *e = p;
    for (; n < 6; n++) {
        errno = 0;
        v[n] = strtod(e, &p);
        if (p == e || errno || !isfinite(v[n])) break;
        e = p;
    }
    while (*e == ' ' || *e == '\t' || *e == '\r' || *e == '\n')
        e++;
    if (n != 6 || *e) {
        fprintf(stderr, "%s: %s:%ld: expected 6 finite numbers '%s'\n", prog, rname, ln,
                segments ? "ax ay az bx by bz" : "ox oy oz dx dy dz");
        return 0;
    }
    if (segments) return 1;                    /* a == b is a segment of length 0: tau 0 */
    if (v[3] == 0 && v[4] == 0 && v[5] == 0) { /* the library answers a miss; a user typed a mistake */
        fprintf(stderr, "%s: %s:%ld: the direction (dx dy dz) is zero\n", prog, rname, ln);
        return 0;
    }
    return 1;
}

/* How `vxt trace` asks: a hit's fields printed, segments or rays, a footprint. */
typedef struct trace_ask {
    int verbose, segments, have_fp;
    double fp[2];
} trace_ask;

static void print_hit(const vxt_hit *h, int verbose) {
    if (verbose && (h->flags & VXT_HIT_RADIANCE))
        printf("%.9g %.9g face=%d u=%.6g v=%.6g alpha=%.6g beta=%.6g flags=%u level=%g "
               "radiance=%.6g,%.6g,%.6g\n",
               h->tau, h->transmittance, h->face, h->u, h->v, h->alpha, h->beta, h->flags, h->level,
               h->radiance[0], h->radiance[1], h->radiance[2]);
    else if (verbose)
        printf("%.9g %.9g face=%d u=%.6g v=%.6g alpha=%.6g beta=%.6g flags=%u level=%g\n", h->tau,
               h->transmittance, h->face, h->u, h->v, h->alpha, h->beta, h->flags, h->level);
    else
        printf("%.9g %.9g\n", h->tau, h->transmittance);
}

/* Every ray (or segment) line of rf traced and printed; 1 at the first bad line. */
static int trace_lines(const vxt_texture *t, FILE *rf, const char *rname, const trace_ask *q) {
    char line[1024];
    long ln = 0;
    while (fgets(line, sizeof line, rf)) {
        ln++;
        char *p = line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '#' || *p == '\n' || *p == '\r' || !*p) continue;
        double v[6];
        if (!parse_ray(p, v, rname, ln, q->segments)) return 1;
        vxt_hit h = {.struct_size = sizeof h};
        if (q->segments)
            vxt_trace_segment(t, v, v + 3, &h);
        else if (q->have_fp)
            vxt_trace_footprint(t, v, v + 3, q->fp[0], q->fp[1], &h);
        else
            vxt_trace(t, v, v + 3, &h);
        print_hit(&h, q->verbose);
    }
    return 0;
}

/* The texture: streamed from stdin ("-"), read lazily, or whole (held as `resident`). */
static vxt_texture *trace_open(const char *path, int from_pipe, int partial, int lazy, int resident) {
    if (from_pipe) return stream_stdin_or_die(partial);
    if (!lazy) return open_or_die(path, resident);
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.lazy = 1;
    vxt_texture *t;
    vxt_diag d;
    if (vxt_open_file(path, &oo, &t, &d) != VXT_OK) {
        fprintf(stderr, "%s: %s\n", prog, d.message);
        exit(1);
    }
    return t;
}

/* What a lazy read fetched, and its first failed read (1) if any. */
static int lazy_report(const vxt_texture *t, const char *path) {
    vxt_io_stats io = {.struct_size = sizeof io};
    vxt_texture_io_stats(t, &io);
    struct stat st;
    long long fsize = stat(path, &st) == 0 ? (long long)st.st_size : -1;
    fprintf(stderr, "%s: lazy: read %llu of %lld bytes (%llu chunks fetched of %zu)\n", prog,
            (unsigned long long)io.bytes_read, fsize, (unsigned long long)io.chunks_fetched,
            vxt_texture_chunk_count(t));
    vxt_diag d;
    if (vxt_texture_status(t, &d) == VXT_OK) return 0;
    fprintf(stderr, "%s: %s\n", prog, d.message);
    return 1;
}

int cmd_trace(int argc, char **argv) {
    const char *path = NULL, *rays = NULL;
    int partial = 0, lazy = 0, resident = 0;
    trace_ask q = {0, 0, 0, {0, 0}};
    const opt opts[] = {
        {"--hit", NULL, OPT_SET, &q.verbose, 0, 0, 1, NULL, NULL, NULL},
        {"--partial", NULL, OPT_SET, &partial, 0, 0, 1, NULL, NULL, NULL},
        {"--lazy", NULL, OPT_SET, &lazy, 0, 0, 1, NULL, NULL, NULL},
        {"--half", NULL, OPT_SET, &resident, 0, 0, VXT_RESIDENT_F16, NULL, NULL, NULL},
        {"--resident", NULL, OPT_CHOICE, &resident, 0, 0, 0, NULL, parse_resident, "'f32', 'f16' or 'q8'"},
        {"--segments", NULL, OPT_SET, &q.segments, 0, 0, 1, NULL, NULL, NULL},
        {"--rays", NULL, OPT_STRING, &rays, 0, 0, 0, NULL, NULL, NULL},
        {"--footprint", NULL, OPT_PAIR, q.fp, 1, 0, 0, &q.have_fp, NULL, NULL}};
    parse_args("trace", argc, argv, opts, sizeof opts / sizeof *opts, NULL, &path, 1);
    if (q.have_fp && !(q.fp[0] >= 0 && q.fp[1] >= 0))
        die_usage("%s", "--footprint expects WIDTH SPREAD >= 0");
    if (!path)
        die_usage("%s",
                  "usage: vxt trace FILE|- [--rays RAYS] [--segments] [--hit] [--partial] [--lazy | --half | "
                  "--resident f32|f16|q8] "
                  "[--footprint WIDTH SPREAD] (rays: ox oy oz dx dy dz per line, from stdin without --rays; "
                  "--segments: ax ay az bx by bz)");
    if (q.segments && q.have_fp) die_usage("%s", "--footprint applies to rays, not to --segments");
    int from_pipe = !strcmp(path, "-");
    if (from_pipe && !rays)
        die_usage("%s", "trace -: the texture comes from stdin, so the rays need --rays FILE");
    if (resident && (from_pipe || lazy))
        die_usage("%s", "--half and --resident hold a file read whole: not with '-' or --lazy");
    if (partial && !from_pipe) die_usage("%s", "--partial applies to a texture read from stdin ('-')");
    FILE *rf = stdin;
    const char *rname = "stdin";
    if (rays && strcmp(rays, "-")) {
        rf = fopen(rays, "r");
        rname = rays;
        if (!rf) {
            fprintf(stderr, "%s: %s: cannot open: %s\n", prog, rays, strerror(errno));
            return 1;
        }
    }
    vxt_texture *t = trace_open(path, from_pipe, partial, lazy, resident);
    int rc = trace_lines(t, rf, rname, &q);
    if (rf != stdin) fclose(rf);
    if (lazy && lazy_report(t, path)) rc = 1;
    vxt_texture_free(t);
    return rc;
}

/* ---------------------------------------------------------------- render */
