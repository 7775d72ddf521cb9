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

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    vxt_scene *s = NULL;
    if (vxt_scene_create(NULL, &s) != VXT_OK) abort();
    vxt_diag d;
    vxt_result r = vxt_scene_parse(s, (const char *)data, size, "fuzz", &d);
    /* what a scene costs is its content's: a noise item of 12 octaves needs up
     * to 131 072 panels a line (noise.c), so dozens of them take seconds a line
     * (two fuzzed scenes did); the parser sees every scene, the integrals and
     * the bake scenes of at most 8 items, the bake through coarse numeric panels */
    if (r != VXT_OK) {
        if (d.code != r || !d.message[0]) abort();
    } else if (vxt_scene_item_count(s) <= 8) {
        double lo[3], hi[3], c[3], dir[3] = {0.3, 0.5, 0.8};
        vxt_scene_box(s, lo, hi);
        for (int i = 0; i < 3; i++)
            c[i] = lo[i] - (hi[i] - lo[i]);
        double tau = vxt_scene_integrate(s, c, dir, 0, INFINITY);
        if (isnan(tau) || tau < 0) abort();
        /* through the box's centre along each axis (every item kind met), for scenes of at most 4
         * items: a line through eight 12-octave noise items costs ~0.4 s under the sanitizers */
        for (int a = 0; a < 3 && vxt_scene_item_count(s) <= 4; a++) {
            double m[3], u[3] = {0, 0, 0};
            for (int i = 0; i < 3; i++)
                m[i] = 0.5 * (lo[i] + hi[i]);
            m[a] = lo[a] - 1;
            u[a] = 1;
            double x = vxt_scene_integrate(s, m, u, 0, INFINITY), q = vxt_scene_density(s, m);
            if (isnan(x) || x < 0 || !(q >= 0)) abort();
        }
        vxt_source src;
        vxt_source_from_scene(s, &src);
        /* the source's own integral and a 64-step march of it: finite, >= 0 */
        double x = vxt_source_integrate(&src, c, dir, 0, INFINITY);
        double len = 3 * fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
        double y = vxt_source_march(&src, c, dir, 0, len, len / 64);
        if (!(x >= 0) || !(y >= 0) || isinf(y)) abort();
        src.integrate = NULL; /* the baker's own Gauss-Legendre panels, src.step long */
        src.step = 0.25 * fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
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
