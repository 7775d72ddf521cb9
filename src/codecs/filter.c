/* Lossless pre-compression filter: each cell's samples minus the previous
 * cell's (as integers on the little-endian bit patterns, modulo 2^(8w)), then
 * the bytes split into w planes.  Neighbouring cells see nearly the same lines,
 * and non-negative floats order like their bit patterns, so the deltas are
 * small and the high-byte planes compress to almost nothing. */
#include "internal.h"

static uint32_t load_word(const uint8_t *p, size_t w) {
    return w == 2 ? vxt__rd16(p) : vxt__rd32(p);
}

void vxt__filter_encode(const uint8_t *in, uint8_t *out, size_t cells, size_t per_cell, size_t w) {
    size_t count = cells * per_cell;
    uint32_t mask = w == 2 ? 0xffffu : 0xffffffffu;
    for (size_t i = 0; i < count; i++) {
        uint32_t v = load_word(in + i * w, w);
        if (i >= per_cell) v = (v - load_word(in + (i - per_cell) * w, w)) & mask;
        for (size_t b = 0; b < w; b++)
            out[b * count + i] = (uint8_t)(v >> (8 * b));
    }
}

void vxt__filter_decode(const uint8_t *in, uint8_t *out, size_t cells, size_t per_cell, size_t w) {
    size_t count = cells * per_cell;
    uint32_t mask = w == 2 ? 0xffffu : 0xffffffffu;
    for (size_t i = 0; i < count; i++) {
        uint32_t v = 0;
        for (size_t b = 0; b < w; b++)
            v |= (uint32_t)in[b * count + i] << (8 * b);
        if (i >= per_cell) v = (v + load_word(out + (i - per_cell) * w, w)) & mask;
        if (w == 2)
            vxt__wr16(out + i * w, (uint16_t)v);
        else
            vxt__wr32(out + i * w, v);
    }
}
