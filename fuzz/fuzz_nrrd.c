/* libFuzzer target: the NRRD reader, on an attached-header file made of the
 * input (written to a private temporary file: the reader takes paths, as
 * detached headers name their data files relative to the header). */
#include "vxt.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* What a loaded volume answers: its grid and transform, densities, exact
 * and marched line integrals (finite and >= 0), and, for a small grid, a
 * one-cell bake through it and a trace of the result. */
static void queries(const vxt_volume *v, const uint8_t *data, size_t size) {
    uint32_t dims[3];
    double sp[3], org[3], m[12], lo[3], hi[3];
    vxt_volume_grid(v, dims, sp, org);
    vxt_volume_transform(v, m);
    vxt_volume_bounds(v, lo, hi);
    if (!(vxt_volume_max_density(v) >= 0)) abort();
    for (int i = 0; i < 8; i++) {
        const uint8_t *p = data + (size_t)i * 7 % (size > 8 ? size - 8 : 1);
        double a[3], d[3];
        for (int k = 0; k < 3; k++) {
            a[k] = lo[k] + (size > 8 ? p[k] / 255.0 * 1.4 - 0.2 : 0.5) * (hi[k] - lo[k]);
            d[k] = (size > 8 ? p[3 + k] / 255.0 : 0.3) - 0.5;
        }
        double x = vxt_volume_density(v, a), y = vxt_volume_integrate(v, a, d, 0, 2);
        double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        double z = vxt_volume_march(v, a, d, 0, 2, 2 * len / 128 + 1e-12); /* 128 steps at most */
        if (!(x >= 0) || !isfinite(x) || !(y >= 0) || !isfinite(y) || !(z >= 0) || !isfinite(z)) abort();
    }
    if ((uint64_t)dims[0] * dims[1] * dims[2] > 4096) return;
    vxt_source src;
    vxt_source_from_volume(v, &src);
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.cells = 1;
    o.levels = 1;
    o.threads = 1;
    vxt_texture *t = NULL;
    if (vxt_bake(&src, &o, &t, NULL) != VXT_OK) return;
    double c[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), lo[2] - 1}, d[3] = {0, 0, 1};
    if (!(vxt_trace(t, c, d, NULL) >= 0)) abort();
    vxt_texture_free(t);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    char path[64];
    snprintf(path, sizeof path, "/tmp/vxt-fuzz-nrrd-%ld.nrrd", (long)getpid());
    FILE *f = fopen(path, "wb");
    if (!f) return 0;
    fwrite(data, 1, size, f);
    fclose(f);
    vxt_volume_options o;
    vxt_volume_options_init(&o);
    o.max_voxels = 1 << 20; /* keep each run small */
    /* the last byte picks the nearest filter and a transfer function */
    uint8_t knob = size ? data[size - 1] : 0;
    static const double tv[3] = {0, 0.3, 1}, te[3] = {0, 2, 0.5};
    if (knob & 1) o.filter = VXT_FILTER_NEAREST;
    if (knob & 2) o.transfer_values = tv, o.transfer_extinction = te, o.transfer_count = 3;
    vxt_volume *v = NULL;
    vxt_diag d;
    vxt_result r = vxt_volume_load_nrrd(path, &o, &v, &d);
    if (r == VXT_OK) {
        double lo[3], hi[3], org[3], dir[3] = {0.48, 0.6, 0.64};
        vxt_volume_bounds(v, lo, hi);
        for (int i = 0; i < 3; i++)
            org[i] = lo[i] - (hi[i] - lo[i]);
        double tau = vxt_volume_integrate(v, org, dir, 0, INFINITY);
        if (!(tau >= 0) || !isfinite(tau)) abort();
        queries(v, data, size);
        vxt_volume_free(v);
    } else if (v || d.code != r || !d.message[0]) {
        abort();
    }
    /* the same bytes as raw voxels (no header): the largest cube of 8-bit or 16-bit voxels they hold */
    uint32_t side = 1;
    int u16 = knob & 4;
    while ((uint64_t)(side + 1) * (side + 1) * (side + 1) * (u16 ? 2 : 1) <= size && side < 64)
        side++;
    uint32_t dims[3] = {side, side, side};
    if (side >= 2 && vxt_volume_load_raw(path, dims, u16 ? VXT_VOXEL_U16 : VXT_VOXEL_U8, knob & 8, NULL, NULL,
                                         &o, &v, &d) == VXT_OK) {
        queries(v, data, size);
        vxt_volume_free(v);
    }
    unlink(path);
    return 0;
}
