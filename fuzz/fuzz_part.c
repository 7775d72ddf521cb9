/* libFuzzer target: the part-file reader (vxt_part_read_memory), and a merge
 * of what it accepts (a ray and a segment through it); either refuses with a
 * message or yields a valid part. */
#include "vxt.h"

#include <stdint.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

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
    vxt_part_free(p);
    return 0;
}
