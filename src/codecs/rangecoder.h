/* A binary adaptive range coder (LZMA's construction: 32-bit range, carry
 * through a cached byte, 11-bit probabilities adapting by 1/32), and the
 * binarization codec 5 uses for residuals (format-spec 6.5).  The decoder
 * never reads past its input: bytes beyond the end read as 0 and are counted,
 * so a stream that runs out is detected, not overrun. */
#ifndef VXT_RANGECODER_H
#define VXT_RANGECODER_H

#include "internal.h"

#define VXT__RC_BITS  11
#define VXT__RC_ONE   (1u << VXT__RC_BITS)
#define VXT__RC_SHIFT 5
#define VXT__RC_TOP   (1u << 24)

typedef uint16_t vxt__prob;

typedef struct vxt__rc_enc {
    vxt__buf *out;
    uint64_t low;
    uint32_t range;
    uint8_t cache;
    uint64_t pending; /* bytes of 0xFF (or the cache) not yet written */
} vxt__rc_enc;

typedef struct vxt__rc_dec {
    const uint8_t *p, *end;
    uint32_t range, code;
    size_t over; /* bytes read past the end */
} vxt__rc_dec;

static inline void vxt__rc_enc_init(vxt__rc_enc *e, vxt__buf *out) {
    e->out = out;
    e->low = 0;
    e->range = 0xFFFFFFFFu;
    e->cache = 0;
    e->pending = 1;
}

static inline void vxt__rc_shift_low(vxt__rc_enc *e) {
    if ((uint32_t)e->low < 0xFF000000u || (e->low >> 32) != 0) {
        uint8_t carry = (uint8_t)(e->low >> 32), c = e->cache;
        do {
            uint8_t b = (uint8_t)(c + carry);
            vxt__buf_put(e->out, &b, 1);
            c = 0xFF;
        } while (--e->pending != 0);
        e->cache = (uint8_t)(e->low >> 24);
    }
    e->pending++;
    e->low = (e->low & 0x00FFFFFFu) << 8;
}

static inline void vxt__rc_bit(vxt__rc_enc *e, vxt__prob *p, int bit) {
    uint32_t bound = (e->range >> VXT__RC_BITS) * *p;
    if (!bit) {
        e->range = bound;
        *p = (vxt__prob)(*p + ((VXT__RC_ONE - *p) >> VXT__RC_SHIFT));
    } else {
        e->low += bound;
        e->range -= bound;
        *p = (vxt__prob)(*p - (*p >> VXT__RC_SHIFT));
    }
    while (e->range < VXT__RC_TOP) {
        e->range <<= 8;
        vxt__rc_shift_low(e);
    }
}

/* n equiprobable bits, high first */
static inline void vxt__rc_direct(vxt__rc_enc *e, uint32_t v, int n) {
    for (int i = n - 1; i >= 0; i--) {
        e->range >>= 1;
        if ((v >> i) & 1) e->low += e->range;
        while (e->range < VXT__RC_TOP) {
            e->range <<= 8;
            vxt__rc_shift_low(e);
        }
    }
}

static inline void vxt__rc_enc_flush(vxt__rc_enc *e) {
    for (int i = 0; i < 5; i++)
        vxt__rc_shift_low(e);
}

static inline uint8_t vxt__rc_byte(vxt__rc_dec *d) {
    if (d->p < d->end) return *d->p++;
    d->over++;
    return 0;
}

static inline void vxt__rc_dec_init(vxt__rc_dec *d, const uint8_t *p, const uint8_t *end) {
    d->p = p;
    d->end = end;
    d->over = 0;
    d->range = 0xFFFFFFFFu;
    d->code = 0;
    for (int i = 0; i < 5; i++)
        d->code = (d->code << 8) | vxt__rc_byte(d);
}

static inline int vxt__rc_dec_bit(vxt__rc_dec *d, vxt__prob *p) {
    uint32_t bound = (d->range >> VXT__RC_BITS) * *p;
    int bit;
    if (d->code < bound) {
        d->range = bound;
        *p = (vxt__prob)(*p + ((VXT__RC_ONE - *p) >> VXT__RC_SHIFT));
        bit = 0;
    } else {
        d->code -= bound;
        d->range -= bound;
        *p = (vxt__prob)(*p - (*p >> VXT__RC_SHIFT));
        bit = 1;
    }
    while (d->range < VXT__RC_TOP) {
        d->range <<= 8;
        d->code = (d->code << 8) | vxt__rc_byte(d);
    }
    return bit;
}

static inline uint32_t vxt__rc_dec_direct(vxt__rc_dec *d, int n) {
    uint32_t v = 0;
    for (int i = 0; i < n; i++) {
        d->range >>= 1;
        uint32_t b = d->code >= d->range;
        if (b) d->code -= d->range;
        v = (v << 1) | b;
        while (d->range < VXT__RC_TOP) {
            d->range <<= 8;
            d->code = (d->code << 8) | vxt__rc_byte(d);
        }
    }
    return v;
}

/* Residual models: a value z is coded as its bit length e (0 .. 32) in unary,
 * each step's bit with its own probability in context c, then the bit below
 * the leading one with a probability per e, then the rest as direct bits.
 * The context is the bit lengths of the residual before it in the plan and
 * the larger of those at the same place in the neighbouring spatial samples
 * (left and above in the tile), each capped at 7. */
#define VXT__RC_CTX 64
typedef struct vxt__rc_model {
    vxt__prob len[VXT__RC_CTX][33];
    vxt__prob mant[33];
} vxt__rc_model;

static inline void vxt__rc_model_init(vxt__rc_model *m) {
    for (int c = 0; c < VXT__RC_CTX; c++)
        for (int i = 0; i < 33; i++)
            m->len[c][i] = VXT__RC_ONE / 2;
    for (int i = 0; i < 33; i++)
        m->mant[i] = VXT__RC_ONE / 2;
}

static inline int vxt__bitlen(uint32_t z) {
    int e = 0;
    while (z) {
        e++;
        z >>= 1;
    }
    return e;
}

static inline int vxt__rc_ctx(int e_before, int e_nbr) {
    return (e_before > 7 ? 7 : e_before) * 8 + (e_nbr > 7 ? 7 : e_nbr);
}

static inline void vxt__rc_put(vxt__rc_enc *e, vxt__rc_model *m, int ctx, uint32_t z) {
    int n = vxt__bitlen(z);
    for (int i = 0; i < 33; i++) {
        int more = i < n;
        vxt__rc_bit(e, &m->len[ctx][i], more);
        if (!more) break;
    }
    if (n >= 2) {
        vxt__rc_bit(e, &m->mant[n], (int)((z >> (n - 2)) & 1));
        if (n >= 3) vxt__rc_direct(e, z & ((1u << (n - 2)) - 1), n - 2);
    }
}

/* -1 if the length runs past 32 (a damaged stream). */
static inline int64_t vxt__rc_get(vxt__rc_dec *d, vxt__rc_model *m, int ctx) {
    int n = 0;
    while (vxt__rc_dec_bit(d, &m->len[ctx][n])) {
        if (++n > 32) return -1;
    }
    if (n == 0) return 0;
    if (n == 1) return 1;
    uint32_t z = 2u | (uint32_t)vxt__rc_dec_bit(d, &m->mant[n]);
    if (n >= 3) z = (z << (n - 2)) | vxt__rc_dec_direct(d, n - 2);
    return z;
}

#endif
