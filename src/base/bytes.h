/* Checked arithmetic, little-endian access and binary16 conversion (half.c). */
#ifndef VXT_BYTES_H
#define VXT_BYTES_H

#include <stdint.h>
#include <string.h>

/* ---- checked arithmetic: return 0 on overflow ---- */
/* splitmix64 (Steele, Lea, Flood 2014): the next 64 random bits of *state;
 * tiny, and the same sequence on every platform. */
static inline uint64_t vxt__splitmix64(uint64_t *state) {
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static inline int vxt__mul_u64(uint64_t a, uint64_t b, uint64_t *out) {
    if (a != 0 && b > UINT64_MAX / a) return 0;
    *out = a * b;
    return 1;
}
static inline int vxt__add_u64(uint64_t a, uint64_t b, uint64_t *out) {
    if (b > UINT64_MAX - a) return 0;
    *out = a + b;
    return 1;
}

/* ---- little-endian access ---- */
static inline uint16_t vxt__rd16(const uint8_t *p) {
    return (uint16_t)(p[0] | (p[1] << 8));
}
static inline uint32_t vxt__rd32(const uint8_t *p) {
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
static inline uint64_t vxt__rd64(const uint8_t *p) {
    return (uint64_t)vxt__rd32(p) | ((uint64_t)vxt__rd32(p + 4) << 32);
}
static inline double vxt__rdf64(const uint8_t *p) {
    uint64_t u = vxt__rd64(p);
    double d;
    memcpy(&d, &u, 8);
    return d;
}
static inline float vxt__rdf32(const uint8_t *p) {
    uint32_t u = vxt__rd32(p);
    float f;
    memcpy(&f, &u, 4);
    return f;
}
static inline void vxt__wr16(uint8_t *p, uint16_t v) {
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}
static inline void vxt__wr32(uint8_t *p, uint32_t v) {
    for (int i = 0; i < 4; i++)
        p[i] = (uint8_t)(v >> (8 * i));
}
static inline void vxt__wr64(uint8_t *p, uint64_t v) {
    for (int i = 0; i < 8; i++)
        p[i] = (uint8_t)(v >> (8 * i));
}
static inline void vxt__wrf32(uint8_t *p, float f) {
    uint32_t u;
    memcpy(&u, &f, 4);
    vxt__wr32(p, u);
}
static inline void vxt__wrf64(uint8_t *p, double d) {
    uint64_t u;
    memcpy(&u, &d, 8);
    vxt__wr64(p, u);
}

/* ---- binary16 (half.c) ---- */
uint16_t vxt__f32_to_f16(float f);
float vxt__f16_to_f32(uint16_t h);

#endif
