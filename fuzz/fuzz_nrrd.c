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
        vxt_volume_free(v);
    } else if (v || d.code != r || !d.message[0]) {
        abort();
    }
    unlink(path);
    return 0;
}
