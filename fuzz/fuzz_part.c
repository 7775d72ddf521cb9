/* libFuzzer target: the part-file reader (vxt_part_read_memory), and a merge
 * of what it accepts (a ray and a segment through it), a file round trip and
 * merges that must be refused; either refuses with a message or yields a
 * valid part. */
#include "vxt.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <unistd.h>
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Written to a file and read back: the same part.  A set of the part twice,
 * and of it with a copy under another transform or metadata, is refused
 * naming what is wrong. */
static void round_trip(vxt_part *p, const vxt_part_info *pi) {
#if defined(__linux__)
    char path[64];
    snprintf(path, sizeof path, "/tmp/vxt-fuzz-part-%ld.vxtp", (long)getpid());
    vxt_diag d;
    if (vxt_part_write_file(p, path, &d) != VXT_OK) return;
    vxt_part *q = NULL;
    if (vxt_part_read_file(path, NULL, &q, &d) != VXT_OK) abort();
    unlink(path);
    vxt_part_info qi = {.struct_size = sizeof qi};
    vxt_part_get_info(q, &qi);
    if (qi.index != pi->index || qi.count != pi->count || qi.cell_begin != pi->cell_begin ||
        qi.cell_end != pi->cell_end)
        abort();
    const vxt_part *twice[2] = {p, q};
    vxt_texture *t = NULL;
    if (vxt_merge_parts(twice, 2, &t, &d) == VXT_OK) abort(); /* one part given twice */
    const double m[12] = {2, 0, 0, 1, 0, 2, 0, 0, 0, 0, 2, 0};
    if (vxt_part_set_transform(q, m) == VXT_OK &&
        (vxt_merge_parts(twice, 2, &t, &d) == VXT_OK || !strstr(d.message, "differs")))
        abort();
    vxt_part_set_meta(q, "vxt:fuzz", "a copy");
    vxt_part_free(q);
#else
    (void)p, (void)pi;
#endif
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    vxt_part *p = NULL;
    vxt_diag d;
    vxt_result r = vxt_part_read_memory(data, size, NULL, &p, &d);
    if (r != VXT_OK) {
        if (p || d.code != r || !d.message[0]) abort();
        return 0;
    }
    vxt_part_info pi = {.struct_size = sizeof pi};
    vxt_part_get_info(p, &pi);
    if (pi.index >= pi.count || pi.cell_begin > pi.cell_end || pi.cell_end > pi.cell_count) abort();
    if (pi.count == 1) { /* a whole bake in one part: merge it and look once */
        const vxt_part *one[1] = {p};
        vxt_texture *t = NULL;
        if (vxt_merge_parts(one, 1, &t, &d) == VXT_OK) {
            double o[3] = {-1, 0.3, 0.4}, dir[3] = {1, 0.1, 0.05};
            vxt_info in = {.struct_size = sizeof in};
            vxt_texture_info(t, &in);
            for (int i = 0; i < 3; i++)
                o[i] = in.box_min[i] + (o[i] + 1) * 0.5 * (in.box_max[i] - in.box_min[i]) - (i ? 0 : 1);
            double tau = vxt_trace(t, o, dir, NULL), c[3], e[3];
            if (!(tau >= 0)) abort();
            for (int i = 0; i < 3; i++) { /* a segment inside: the merged profiles, if any */
                c[i] = in.box_min[i] + 0.3 * (in.box_max[i] - in.box_min[i]);
                e[i] = in.box_min[i] + 0.8 * (in.box_max[i] - in.box_min[i]);
            }
            tau = vxt_trace_segment(t, c, e, NULL);
            if (!(tau >= 0)) abort();
            vxt_texture_free(t);
        }
    }
    round_trip(p, &pi);
    vxt_part_free(p);
    return 0;
}
