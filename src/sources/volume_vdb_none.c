/* Built when OpenVDB was not found: the entry point exists and says why it
 * cannot work, so programs link the same either way. */
#include "internal.h"

int vxt_have_openvdb(void) {
    return 0;
}

vxt_result vxt_volume_load_vdb(const char *path, const char *grid_name, const vxt_volume_options *opt,
                               vxt_volume **out, vxt_diag *diag) {
    (void)grid_name;
    (void)opt;
    if (out) *out = NULL;
    return vxt__fail(diag, VXT_ERR_UNSUPPORTED,
                     "%s: this libvxt was built without OpenVDB (install libopenvdb-dev and rebuild), "
                     "or convert the grid to NRRD",
                     path ? path : "(null)");
}
