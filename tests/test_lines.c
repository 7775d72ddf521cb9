/* Lines stored once: the file holds every sample a lookup reads (a written
 * and re-read texture answers bit for bit what the baked one does, although
 * the samples no lookup reads are written as 0), reversed rays agree with the
 * exact answer as well as forward ones, the file is smaller, the flag
 * survives, and a re-read texture refuses to rebuild levels from its holes. */
#include "testutil.h"

static vxt_texture *bake(const vxt_scene *s, int cells, int angles, int once, vxt_interp ip, double max_error,
                         vxt_param param) {
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.cells = cells;
    o.angles = angles;
    o.lines_once = once;
    o.interp = ip;
    o.max_error = max_error;
    o.param = param;
    o.levels = 2;
    o.tile_cells = 4;
    o.threads = 2;
    return test_bake_with(s, &o);
}

static vxt_texture *reread(const vxt_texture *t, size_t *bytes) {
    void *buf = NULL;
    vxt_diag d;
    if (vxt_write_memory(t, &buf, bytes, &d) != VXT_OK) abort();
    vxt_texture *r = NULL;
    if (vxt_open_memory(buf, *bytes, NULL, &r, &d) != VXT_OK) {
        fprintf(stderr, "reopen: %s\n", d.message);
        abort();
    }
    free(buf);
    return r;
}

/* Flat float32 tables: every answer of the re-read texture equals the baked
 * one exactly, so no lookup reads a sample the file dropped. */
static void test_file_holds_what_lookups_read(void) {
    vxt_scene *s = test_cloud_scene();
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    for (int param = 0; param < 2; param++)
        for (int ip = 0; ip < 2; ip++) {
            vxt_texture *t = bake(s, 6, 17, 1, (vxt_interp)ip, 0, (vxt_param)param);
            size_t bytes = 0;
            vxt_texture *r = reread(t, &bytes);
            vxt_info in = {.struct_size = sizeof in};
            vxt_texture_info(r, &in);
            CHECK(in.lines_once == 1);
            uint64_t rng = 42;
            int differ = 0, reversed = 0, lookups_differ = 0;
            for (int i = 0; i < 40000; i++) {
                double o[3], d[3];
                vxt_random_line(&rng, lo, hi, o, d);
                if (d[0] < 0) reversed++;
                if (vxt_trace(r, o, d, NULL) != vxt_trace(t, o, d, NULL)) differ++;
                if (vxt_trace_level(r, o, d, 0.6, NULL) != vxt_trace_level(t, o, d, 0.6, NULL)) differ++;
                /* face-level lookups too, including the dropped half */
                int f = i % 6;
                double u = test_uniform(&rng) * in.faces[f].extent[0],
                       v = test_uniform(&rng) * in.faces[f].extent[1];
                double dl[3] = {2 * test_uniform(&rng) - 1, 2 * test_uniform(&rng) - 1, test_uniform(&rng)};
                if (vxt_lookup_dir(r, f, u, v, dl) != vxt_lookup_dir(t, f, u, v, dl)) lookups_differ++;
            }
            printf("param %d, %s: %zu bytes; re-read texture differs on %d traces and %d lookups (%d rays "
                   "reversed)\n",
                   param, ip ? "cubic" : "bilinear", bytes, differ, lookups_differ, reversed);
            CHECK(differ == 0);
            CHECK(lookups_differ == 0);
            CHECK(reversed > 15000);
            /* the +x face's samples are never read, and were written as 0 */
            CHECK(vxt_sample(r, 1, 3, 3, 8, 8) == 0 && vxt_sample(t, 1, 3, 3, 8, 8) > 0);
            vxt_diag dg;
            CHECK_RC(vxt_texture_build_levels(r, 0, &dg), VXT_ERR_UNSUPPORTED);
            CHECK(strstr(dg.message, "once") != NULL);
            vxt_texture_free(r);
            vxt_texture_free(t);
        }
    vxt_scene_free(s);
}

static double rms_dT(const vxt_texture *t, const vxt_scene *s, int reversed_only) {
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, sum = 0;
    uint64_t rng = 7;
    int n = 0;
    while (n < 20000) {
        double o[3], d[3];
        vxt_random_line(&rng, lo, hi, o, d);
        if (reversed_only && d[0] >= 0) continue;
        double e = exp(-vxt_trace(t, o, d, NULL)) - exp(-vxt_scene_integrate(s, o, d, 0, INFINITY));
        sum += e * e;
        n++;
    }
    return sqrt(sum / n);
}

/* Against the closed form: reversed rays are as good as stored ones, and the
 * files shrink, flat and quadtree. */
static void test_accuracy_and_size(void) {
    vxt_scene *s = test_cloud_scene();
    for (int qt = 0; qt < 2; qt++) {
        vxt_texture *both = bake(s, 12, 17, 0, VXT_INTERP_CUBIC, qt ? 0.01 : 0, VXT_PARAM_HEMIOCT);
        vxt_texture *once = bake(s, 12, 17, 1, VXT_INTERP_CUBIC, qt ? 0.01 : 0, VXT_PARAM_HEMIOCT);
        size_t b0 = 0, b1 = 0;
        vxt_texture *r0 = reread(both, &b0), *r1 = reread(once, &b1);
        double e0 = rms_dT(r0, s, 1), e1 = rms_dT(r1, s, 1);
        printf("%s: %zu bytes both ends, %zu once (%.0f%%); rms |dT| of rays with d.x < 0: %.4f, %.4f\n",
               qt ? "quadtree E=0.01" : "flat f32", b0, b1, 100.0 * b1 / b0, e0, e1);
        CHECK(b1 < (qt ? 0.9 : 0.8) * b0); /* measured 74 % flat, 82 % quadtree */
        CHECK(e1 < 1.25 * e0 && e0 < 1.25 * e1);
        vxt_texture_free(r0);
        vxt_texture_free(r1);
        vxt_texture_free(both);
        vxt_texture_free(once);
    }
    vxt_scene_free(s);
}

int main(int argc, char **argv) {
    TEST_CASE("file_holds_what_lookups_read", test_file_holds_what_lookups_read());
    TEST_CASE("accuracy_and_size", test_accuracy_and_size());
    return test_report("test_lines");
}
