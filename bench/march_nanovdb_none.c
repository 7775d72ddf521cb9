/* NanoVDB not found at configure: the peer's rows are left out. */
#include "march.h"

#include <stddef.h>

int march_nano_available(void) {
    return 0;
}
march_nano *march_nano_create(const march_dense *g) {
    (void)g;
    return NULL;
}
void march_nano_free(march_nano *m) {
    (void)m;
}
size_t march_nano_bytes(const march_nano *m) {
    (void)m;
    return 0;
}
double march_nano_tau(const march_nano *m, const double o[3], const double d[3], double step) {
    (void)m, (void)o, (void)d, (void)step;
    return 0;
}
