/* libFuzzer target: the incremental decoder and the lazy reader on arbitrary
 * bytes.  The input is fed in pieces whose sizes come from its own bytes; after
 * every piece the texture (once it exists) must answer with finite optical
 * depths >= 0.  The stream must accept exactly what the whole-file reader
 * accepts, and then answer exactly as it does; a lazy open of the same bytes
 * answers the same, or NaN / a coarser level where a chunk is damaged. */
#include "vxt.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void ray(const vxt_texture *t, const uint8_t *p, double o[3], double d[3]) {
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    for (int k = 0; k < 3; k++) {
        double c = 0.5 * (in.box_min[k] + in.box_max[k]), e = in.box_max[k] - in.box_min[k];
        o[k] = c + ((double)p[k] / 255 - 0.5) * 4 * e;
        d[k] = (double)p[3 + k] / 255 - 0.5;
    }
}

static void check_hit(const vxt_texture *t, const double o[3], const double d[3], double level) {
    vxt_hit h = {.struct_size = sizeof h};
    double tau = vxt_trace_level(t, o, d, level, &h);
    if (!(tau >= 0) || !isfinite(tau)) abort();
    if ((h.flags & VXT_HIT_NODATA) && tau != 0) abort();
}

/* The input's rays (most start in its header's bytes and miss), and rays at
 * the box's centre from 8 sides: with level 0 part-read, these meet missing
 * entry nodes and answer from a coarser level. */
static void probe(const vxt_texture *t, const uint8_t *data, size_t size) {
    for (size_t i = 0; i + 6 <= size && i < 6 * 16; i += 6) {
        double o[3], d[3];
        ray(t, data + i, o, d);
        check_hit(t, o, d, (double)(data[i] % 5) * 0.5);
    }
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    for (int i = 0; i < 8; i++) {
        double o[3], d[3];
        for (int k = 0; k < 3; k++) {
            double c = 0.5 * (in.box_min[k] + in.box_max[k]), e = in.box_max[k] - in.box_min[k];
            d[k] = ((i >> k & 1) ? 1 : -1) * (1 + 0.1 * k);
            o[k] = c - 2 * e * d[k] + (size > 3 ? data[size - 3] : 0) / 2550.0 * e;
        }
        check_hit(t, o, d, 0);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    vxt_open_options o;
    vxt_open_options_init(&o);
    o.max_decoded_bytes = 4u << 20;
    o.max_angles = 128;
    o.max_cells_per_axis = 1024;
    o.max_chunks = 4096;
    vxt_stream *s;
    if (vxt_stream_create(&o, &s, NULL) != VXT_OK) abort();
    uint32_t split = size >= 2 ? (uint32_t)(data[size - 1] | (data[size - 2] << 8)) : 1;
    size_t at = 0;
    vxt_result r = VXT_OK;
    while (at < size && r == VXT_OK) {
        size_t piece = 1 + (split & 1023);
        split = split * 1103515245u + 12345u;
        if (piece > size - at) piece = size - at;
        vxt_diag d;
        r = vxt_stream_feed(s, data + at, piece, &d);
        if (r != VXT_OK && (!d.message[0] || d.code != r)) abort();
        at += piece;
        const vxt_texture *t = vxt_stream_texture(s);
        if (t) probe(t, data, size);
        vxt_stream_status st = {.struct_size = sizeof st};
        if (vxt_stream_get_status(s, &st) != VXT_OK || (r == VXT_OK && st.bytes_fed != at)) abort();
    }
    if (r == VXT_OK) r = vxt_stream_finish(s, NULL);
    vxt_texture *whole = NULL;
    vxt_result rw = vxt_open_memory(data, size, &o, &whole, NULL);
    if ((r == VXT_OK) != (rw == VXT_OK)) abort();
    if (r == VXT_OK) {
        const vxt_texture *t = vxt_stream_texture(s);
        for (size_t i = 0; i + 6 <= size && i < 6 * 16; i += 6) {
            double o3[3], d3[3];
            ray(t, data + i, o3, d3);
            if (vxt_trace(t, o3, d3, NULL) != vxt_trace(whole, o3, d3, NULL)) abort();
        }
    }
    /* the texture taken from a finished stream outlives it; a refused one is destroyed */
    vxt_texture *taken = r == VXT_OK ? vxt_stream_take(s) : NULL;
    if ((r == VXT_OK) != (taken != NULL)) abort();
    if (taken) {
        vxt_stream_free(s);
        double o3[3], d3[3];
        ray(taken, data, o3, d3);
        if (size >= 6 && vxt_trace(taken, o3, d3, NULL) != vxt_trace(whole, o3, d3, NULL)) abort();
        vxt_texture_free(taken);
    } else {
        vxt_stream_destroy(s);
    }
    o.lazy = 1;
    o.cache_bytes = 1u << 16;
    vxt_texture *lazy = NULL;
    if (vxt_open_memory(data, size, &o, &lazy, NULL) == VXT_OK) {
        for (size_t i = 0; i + 6 <= size && i < 6 * 16; i += 6) {
            double o3[3], d3[3];
            ray(lazy, data + i, o3, d3);
            vxt_hit h = {.struct_size = sizeof h};
            double a = vxt_trace(lazy, o3, d3, &h);
            if (whole && a != vxt_trace(whole, o3, d3, NULL)) abort();
            if (!whole && !(isnan(a) || a >= 0)) abort();
        }
        if (whole && vxt_texture_status(lazy, NULL) != VXT_OK) abort();
    } else if (rw == VXT_OK) {
        abort(); /* lazy checks less at open, never more */
    }
    vxt_texture_free(lazy);
    vxt_texture_free(whole);
    return 0;
}
