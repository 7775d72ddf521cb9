/* The registry of chunk codecs (codec.h): a new codec is its file and one line
 * here. */
#include "codec.h"

#include <stdio.h>

static const vxt__codec *const registry[] = {
    &vxt__codec_none,       /* 0: flat samples as stored (format-spec 5) */
    &vxt__codec_zlib,       /* 1: flat samples, zlib, filter 0 or 1 (5, 6.1) */
    &vxt__codec_quadtree,   /* 2: quadtree tables of tau (6.2) */
    &vxt__codec_qt_opacity, /* 3: quadtree tables of a map of tau (6.3) */
    &vxt__codec_quant,      /* 4: quantized and predicted, byte planes, zlib (6.4) */
    &vxt__codec_quant_rc,   /* 5: quantized, predicted and range-coded (6.5) */
};

void vxt__codec_list(char *buf, size_t n) {
    size_t count = sizeof registry / sizeof *registry, at = 0;
    buf[0] = 0;
    for (size_t i = 0; i < count && at < n; i++) {
        int w = snprintf(buf + at, n - at, "%s%u (%s)",
                         i == 0           ? ""
                         : i + 1 == count ? " or "
                                          : ", ",
                         registry[i]->id, registry[i]->name);
        at += w > 0 ? (size_t)w : 0;
    }
}

const vxt__codec *vxt__codec_find(uint32_t id) {
    for (size_t i = 0; i < sizeof registry / sizeof *registry; i++)
        if (registry[i]->id == id) return registry[i];
    return NULL;
}
