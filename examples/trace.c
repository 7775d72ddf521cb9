/* The README's quick start: open a .vxt file and trace one world-space ray.
 * cc examples/trace.c $(pkg-config --cflags --libs vxt) -o trace && ./trace cloud.vxt */
#include <stdio.h>
#include <vxt.h>

int main(int argc, char **argv) {
    const char *path = argc > 1 ? argv[1] : "cloud.vxt";
    vxt_texture *t;
    vxt_diag d;
    if (vxt_open_file(path, NULL, &t, &d) != VXT_OK) {
        fprintf(stderr, "%s\n", d.message); /* names the file, the field and what was expected */
        return 1;
    }
    double o[3] = {0.5, 0.5, -2}, dir[3] = {0, 0, 1};
    vxt_hit h = {.struct_size = sizeof h};
    double tau = vxt_trace(t, o, dir, &h); /* h.transmittance = exp(-tau) */
    printf("tau %.6f, transmittance %.6f\n", tau, h.transmittance);
    vxt_texture_free(t);
    return 0;
}
