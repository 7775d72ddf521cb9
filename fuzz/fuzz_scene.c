/* libFuzzer target: the scene text parser, then a tiny bake of what parsed. */
#include "vxt.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The same text from a file (vxt_scene_load): the same outcome, a refusal
 * naming the file. */
static void load_by_path(const uint8_t *data, size_t size, vxt_result want) {
    char path[64];
    snprintf(path, sizeof path, "/tmp/vxt-fuzz-scene-%ld.scene", (long)getpid());
    FILE *f = fopen(path, "wb");
    if (!f) return;
    int ok = fwrite(data, 1, size, f) == size;
    if (fclose(f) != 0 || !ok) {
        unlink(path);
        return;
    }
    vxt_scene *s = NULL;
    if (vxt_scene_create(NULL, &s) != VXT_OK) abort();
    vxt_diag d;
    vxt_result r = vxt_scene_load(s, path, &d);
    unlink(path);
    if (r != want || (r != VXT_OK && !strstr(d.message, "vxt-fuzz-scene"))) abort();
    vxt_scene_free(s);
}

/* What the exact integrals of a parsed scene cost, read back from its text
 * (which parsed): noise.c integrates a noise item of o octaves and least radius
 * r in panels r / 2^o / 8 long, at most 32 * 2^o a line, each panel 4 density
 * samples of o noise evaluations.  *whole: octave-panels of a whole line,
 * *rate: octave-panels a unit of length. */
static void exact_cost(const uint8_t *data, size_t size, double *whole, double *rate) {
    char *text = malloc(size + 1);
    if (!text) abort();
    for (size_t i = 0; i < size; i++) /* NUL bytes may sit in comments: not the end of the text here */
        text[i] = data[i] ? (char)data[i] : ' ';
    text[size] = 0;
    *whole = *rate = 0;
    for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
        double v[8]; /* octaves as the parser reads them: any number form ("012", "1.2e1") */
        if (sscanf(line, " noise %lf %lf %lf %lf %lf %lf %lf %lf", v, v + 1, v + 2, v + 3, v + 4, v + 5,
                   v + 6, v + 7) == 8 &&
            v[7] >= 1 && v[7] <= 12) {
            int oct = (int)v[7];
            double rmin = fmin(fabs(v[3]), fmin(fabs(v[4]), fabs(v[5])));
            *whole += oct * ldexp(32, oct);
            *rate += rmin > 0 ? oct * ldexp(8, oct) / rmin : INFINITY;
        }
    }
    free(text);
}

/* The part of o + t d inside [lo, hi]: [*t0, *t1], 0 if it misses. */
static int box_chord(const double lo[3], const double hi[3], const double o[3], const double d[3], double *t0,
                     double *t1) {
    double a = 0, b = INFINITY;
    for (int i = 0; i < 3; i++) {
        if (d[i] == 0) {
            if (o[i] < lo[i] || o[i] > hi[i]) return 0;
            continue;
        }
        double x = (lo[i] - o[i]) / d[i], y = (hi[i] - o[i]) / d[i];
        a = fmax(a, fmin(x, y));
        b = fmin(b, fmax(x, y));
    }
    *t0 = a, *t1 = b;
    return b > a;
}

/* A line's exact integral: all of it, or (len finite) its first len inside the box. */
static double exact_part(const vxt_scene *s, const double lo[3], const double hi[3], const double o[3],
                         const double d[3], double len) {
    double t0, t1;
    if (!isfinite(len)) return vxt_scene_integrate(s, o, d, 0, INFINITY);
    if (!box_chord(lo, hi, o, d, &t0, &t1)) return 0;
    return vxt_scene_integrate(s, o, d, t0, fmin(t1, t0 + len));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    vxt_scene *s = NULL;
    if (vxt_scene_create(NULL, &s) != VXT_OK) abort();
    vxt_diag d;
    vxt_result r = vxt_scene_parse(s, (const char *)data, size, "fuzz", &d);
    /* what a scene costs is its content's: a noise item of 12 octaves needs up
     * to 131 072 panels a line (noise.c), 2.2 s for this harness's five lines
     * under the sanitizers, and fuzzed scenes of three or forty such items timed
     * out.  The parser sees every scene; each exact line is whole within a budget
     * of 2^16 octave-panels (about 0.03 s), else the part of it the budget pays
     * for; the bake, for scenes of at most 8 items, through coarse numeric panels */
    if (r != VXT_OK) {
        if (d.code != r || !d.message[0]) abort();
    } else if (vxt_scene_item_count(s) <= 8) {
        double whole, rate, budget = 65536;
        exact_cost(data, size, &whole, &rate);
        double part = whole <= budget ? INFINITY : budget / rate;
        double lo[3], hi[3], c[3], dir[3] = {0.3, 0.5, 0.8};
        vxt_scene_box(s, lo, hi);
        for (int i = 0; i < 3; i++)
            c[i] = lo[i] - (hi[i] - lo[i]);
        double tau = exact_part(s, lo, hi, c, dir, part);
        if (isnan(tau) || tau < 0) abort();
        /* through the box's centre along each axis (every item kind met) */
        for (int a = 0; a < 3; a++) {
            double m[3], u[3] = {0, 0, 0};
            for (int i = 0; i < 3; i++)
                m[i] = 0.5 * (lo[i] + hi[i]);
            m[a] = lo[a] - 1;
            u[a] = 1;
            double x = exact_part(s, lo, hi, m, u, part), q = vxt_scene_density(s, m);
            if (isnan(x) || x < 0 || !(q >= 0)) abort();
        }
        vxt_source src;
        vxt_source_from_scene(s, &src);
        /* the source's own integral (as short) and a 64-step march of it: finite, >= 0 */
        double t0, t1, x = 0;
        if (box_chord(lo, hi, c, dir, &t0, &t1))
            x = vxt_source_integrate(&src, c, dir, t0, fmin(t1, t0 + part));
        double len = 3 * fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
        double y = vxt_source_march(&src, c, dir, 0, len, len / 64);
        if (!(x >= 0) || !(y >= 0) || isinf(y)) abort();
        src.integrate = NULL; /* Gauss-Legendre panels: with no step, a 256th of the box's least edge */
        src.step = 0;         /* at most 1024 such panels (a segment ending past the box is clipped to it) */
        double least = fmin(hi[0] - lo[0], fmin(hi[1] - lo[1], hi[2] - lo[2]));
        if (box_chord(lo, hi, c, dir, &t0, &t1) &&
            !(vxt_source_integrate(&src, c, dir, t0, fmin(t1 + 1, t0 + 4 * least)) >= 0))
            abort();
        src.step = 0.25 * fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2])); /* the bake's, coarse */
        vxt_bake_options o;
        vxt_bake_options_init(&o);
        o.param = VXT_PARAM_HEMIOCT;
        o.cells = 1;
        o.angles = 2;
        o.threads = 1;
        vxt_texture *t = NULL;
        if (vxt_bake(&src, &o, &t, NULL) == VXT_OK) vxt_texture_free(t);
    }
    vxt_scene_free(s);
    if (size && (data[size - 1] & 7) == 1) load_by_path(data, size, r);
    return 0;
}
