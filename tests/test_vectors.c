/* Every file in format-spec/vectors decodes to the values in its .expected
 * (or fails with the error it names). */
#include "testutil.h"

#include <dirent.h>

static int check_vector(const char *dir, const char *name) {
    char path[1024], epath[1024];
    snprintf(path, sizeof path, "%s/%s.vxt", dir, name);
    snprintf(epath, sizeof epath, "%s/%s.expected", dir, name);
    FILE *f = fopen(epath, "r");
    if (!f) {
        fprintf(stderr, "%s: no .expected file\n", name);
        return 1;
    }
    vxt_texture *t = NULL;
    vxt_diag d;
    vxt_result r = vxt_open_file(path, NULL, &t, &d);
    char line[1024];
    long samples = 0, lookups = 0, traces = 0, bad = 0, lsamples = 0, ltraces = 0, segments = 0, snodes = 0,
         lnodes = 0, shadows = 0;
    int want_levels = 1, lv;
    int want_error = -1, have_interp = 0;
    vxt_info in;
    if (t) vxt_texture_info(t, &in);
    while (fgets(line, sizeof line, f)) {
        int fc;
        unsigned j, k, a, b;
        double v, u, vv, x[6];
        char s1[256], s2[512];
        if (line[0] == '#') continue;
        if (sscanf(line, "error %d", &want_error) == 1) continue;
        if (!t) continue;
        if (sscanf(line, "lsample %d %d %u %u %u %u %lf", &lv, &fc, &j, &k, &a, &b, &v) == 7) {
            lsamples++;
            if ((double)vxt_sample_at(t, lv, fc, j, k, a, b) != (double)(float)v) bad++;
        } else if (sscanf(line, "trace_level %lf %lf %lf %lf %lf %lf %lf %lf", &u, &x[0], &x[1], &x[2], &x[3],
                          &x[4], &x[5], &v) == 8) {
            ltraces++;
            if (fabs(vxt_trace_level(t, x, x + 3, u, NULL) - v) > 1e-5 * (1 + v)) bad++;
        } else if (sscanf(line, "levels %d", &want_levels) == 1) {
            if (want_levels != in.level_count) bad++;
        } else if (sscanf(line, "sample %d %u %u %u %u %lf", &fc, &j, &k, &a, &b, &v) == 6) {
            samples++;
            if ((double)vxt_sample(t, fc, j, k, a, b) != (double)(float)v) bad++;
        } else if (sscanf(line, "lookup %d %lf %lf %lf %lf %lf %lf", &fc, &u, &vv, &x[0], &x[1], &x[2], &v) ==
                   7) {
            lookups++;
            if (fabs(vxt_lookup_dir(t, fc, u, vv, x) - v) > 1e-5 * (1 + v)) bad++;
        } else if (sscanf(line, "trace %lf %lf %lf %lf %lf %lf %lf", &x[0], &x[1], &x[2], &x[3], &x[4], &x[5],
                          &v) == 7) {
            traces++;
            if (fabs(vxt_trace(t, x, x + 3, NULL) - v) > 1e-5 * (1 + v)) bad++;
        } else if (sscanf(line, "segment %lf %lf %lf %lf %lf %lf %lf", &x[0], &x[1], &x[2], &x[3], &x[4],
                          &x[5], &v) == 7) {
            segments++;
            if (fabs(vxt_trace_segment(t, x, x + 3, NULL) - v) > 1e-5 * (1 + v)) bad++;
        } else if (sscanf(line, "sketch %u %u %u %lf", &a, &b, &j, &v) == 4) {
            if (a != in.sketch_nodes[0] || b != in.sketch_nodes[1] || j != in.sketch_nodes[2] ||
                v != in.sketch_scale)
                bad++;
        } else if (sscanf(line, "snode %u %u %u %lf", &a, &b, &j, &v) == 4) {
            snodes++;
            uint32_t ix[3] = {a, b, j};
            double p[3];
            for (int q = 0; q < 3; q++)
                p[q] = in.box_min[q] + (in.box_max[q] - in.box_min[q]) * ix[q] / (in.sketch_nodes[q] - 1);
            if (!in.sketch_nodes[0] || fabs(vxt_sketch_density(t, p) - v) > 1e-6 * (1 + v)) bad++;
        } else if (sscanf(line, "light %u %u %u %lf %lf %lf", &a, &b, &j, &x[0], &x[1], &x[2]) == 6) {
            if (a != in.light_nodes[0] || b != in.light_nodes[1] || j != in.light_nodes[2] ||
                memcmp(x, in.light_dir, sizeof in.light_dir))
                bad++;
        } else if (sscanf(line, "lnode %u %u %u %lf", &a, &b, &j, &v) == 4) {
            lnodes++;
            uint32_t ix[3] = {a, b, j};
            double p[3];
            for (int q = 0; q < 3; q++)
                p[q] = in.box_min[q] + (in.box_max[q] - in.box_min[q]) * ix[q] / (in.light_nodes[q] - 1);
            if (!in.light_nodes[0] || fabs(vxt_light_transmittance(t, p) - v) > 1e-6) bad++;
        } else if (sscanf(line, "shadow %lf %lf %lf %lf", &x[0], &x[1], &x[2], &v) == 4) {
            shadows++;
            vxt_hit h;
            if (fabs(vxt_trace(t, x, in.light_dir, &h) - v) > 1e-5 * (1 + v) || !(h.flags & VXT_HIT_LIGHT))
                bad++;
        } else if (sscanf(line, "profiles %u", &a) == 1) {
            if ((int)a != in.profiles || !in.profiles_ready) bad++;
        } else if (sscanf(line, "lines_once %u", &a) == 1) {
            if ((int)a != in.lines_once) bad++;
        } else if (sscanf(line, "interp %255s", s1) == 1) {
            if (strcmp(s1, in.interp == VXT_INTERP_CUBIC ? "cubic" : "bilinear")) bad++;
            have_interp = 1;
        } else if (sscanf(line, "param %255s", s1) == 1) {
            if (strcmp(s1, vxt_param_name(in.param))) bad++;
        } else if (sscanf(line, "angles %u %u", &a, &b) == 2) {
            if (a != in.angles[0] || b != in.angles[1]) bad++;
        } else if (sscanf(line, "cells %d %u %u", &fc, &j, &k) == 3) {
            if (fc < 0 || fc > 5 || in.faces[fc].grid[0] != j || in.faces[fc].grid[1] != k) bad++;
        } else if (sscanf(line, "meta %255s %511[^\n]", s1, s2) == 2) {
            const char *m = vxt_texture_meta(t, s1);
            if (!m || strcmp(m, s2)) bad++;
        }
    }
    fclose(f);
    int fail = 0;
    if (want_error >= 0) {
        fail = (int)r != want_error;
        printf("%s: refused with %d (%s): %s\n", name, (int)r, vxt_strerror(r), r ? d.message : "");
    } else {
        fail = r != VXT_OK || bad || samples == 0 || lookups == 0 || traces == 0 || !have_interp ||
               (want_levels > 1 && (lsamples == 0 || ltraces == 0)) || (t && in.profiles && segments == 0) ||
               (t && in.sketch_nodes[0] &&
                (segments == 0 ||
                 snodes != (long)in.sketch_nodes[0] * in.sketch_nodes[1] * in.sketch_nodes[2])) ||
               (t && in.light_nodes[0] &&
                (shadows == 0 || lnodes != (long)in.light_nodes[0] * in.light_nodes[1] * in.light_nodes[2]));
        printf(
            "%s: %s, %s, %d levels, %ld samples (+%ld coarse), %ld lookups, %ld traces (+%ld at levels), %ld "
            "segments, %ld shadow rays, %ld mismatches\n",
            name, r == VXT_OK ? "decoded" : d.message,
            t && in.interp == VXT_INTERP_CUBIC ? "Catmull-Rom" : "bilinear", want_levels, samples, lsamples,
            lookups, traces, ltraces, segments, shadows, bad);
    }
    vxt_texture_free(t);
    return fail;
}

int main(void) {
    const char *dir = VXT_SOURCE_DIR "/format-spec/vectors";
    DIR *dp = opendir(dir);
    CHECK(dp != NULL);
    if (!dp) return test_report("test_vectors");
    int n = 0, good = 0, bad = 0;
    struct dirent *e;
    while ((e = readdir(dp))) {
        size_t l = strlen(e->d_name);
        if (l < 5 || strcmp(e->d_name + l - 4, ".vxt")) continue;
        char name[256];
        snprintf(name, sizeof name, "%.*s", (int)(l - 4), e->d_name);
        n++;
        if (check_vector(dir, name)) {
            fprintf(stderr, "vector %s FAILED\n", name);
            test_failures++;
        }
        if (!strncmp(name, "bad-", 4))
            bad++;
        else
            good++;
    }
    closedir(dp);
    CHECK(good >= 3 && bad >= 3);
    return test_report("test_vectors");
}
