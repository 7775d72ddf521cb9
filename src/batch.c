/* Batched traces.  Single lookups are bound by memory latency: a 256-tap
 * pair lookup touches about 64 cache lines spread over the table, and one
 * call's loads already fill the core's miss buffers, so prefetching cannot
 * hide more.  A batch can do what one call cannot: reorder.  Batches over a
 * kind with a locality order (face-pair Catmull-Rom) are looked up sorted by
 * it, so the rows one ray brings into cache serve the next rays of
 * neighbouring entry cells; other kinds request a block's rows before reading
 * them.  Either way every ray's answer is vxt_trace's, bit for bit. */
#include "kind.h"
#include "store.h"

#include <math.h>

/* Rays whose rows a block requests before its first lookup. */
#ifndef BATCH_BLOCK
#define BATCH_BLOCK 16
#endif
/* Level-0 tables this small stay in a core's cache: the prefetch pass
 * measured 0.73-0.85x of single calls at 0.2-0.4 MB. */
#ifndef BATCH_RESIDENT_BYTES
#define BATCH_RESIDENT_BYTES ((uint64_t)1 << 20)
#endif
/* Sorted batches: at least SORT_MIN rays (at 256 the sort measured no gain,
 * at 1024 1.1-1.3x), at most SORT_CHUNK at once: the scratch is 84 bytes a
 * ray (11 MB), and the gain grows with the rays per table row (23 MB of
 * tables, 200 000 rays: 1.8x in chunks of 32 768, 2.1x of 131 072). */
#ifndef SORT_MIN
#define SORT_MIN 1024
#endif
#ifndef SORT_CHUNK
#define SORT_CHUNK 131072
#endif

/* What a sorted batch keeps of a ray from outside: the line's table
 * coordinates (all a kind with an order reads) and where its answer goes. */
typedef struct vxt__line {
    double x[4];
    uint32_t ray;
    uint8_t f, g;
} vxt__line;

typedef struct sort_scratch {
    vxt__line *in, *out;
    uint32_t *key, *start; /* start: order_count + 1 bucket offsets */
    uint32_t buckets;
} sort_scratch;

static size_t scratch_bytes(uint32_t buckets, size_t chunk) {
    return 8 + chunk * (2 * sizeof(vxt__line) + sizeof(uint32_t)) + ((size_t)buckets + 1) * sizeof(uint32_t);
}

/* Equal parts of at most SORT_CHUNK rays: each part shares as much. */
static size_t chunk_for(size_t n) {
    size_t parts = (n + SORT_CHUNK - 1) / SORT_CHUNK;
    return (n + parts - 1) / parts;
}

/* The rays a block of `bytes` sorts at once, at most `want` (0: too few). */
static size_t chunk_fitting(uint32_t buckets, size_t want, size_t bytes) {
    size_t fixed = scratch_bytes(buckets, 0);
    if (bytes <= fixed) return 0;
    size_t fit = (bytes - fixed) / (2 * sizeof(vxt__line) + sizeof(uint32_t));
    size_t c = fit < want ? fit : want;
    return c >= SORT_MIN || c == want ? c : 0;
}

static void scratch_carve(void *block, uint32_t buckets, size_t chunk, sort_scratch *s) {
    uintptr_t p = ((uintptr_t)block + 7) & ~(uintptr_t)7;
    s->buckets = buckets;
    s->in = (vxt__line *)p;
    s->out = s->in + chunk;
    s->key = (uint32_t *)(s->out + chunk);
    s->start = s->key + chunk;
}

/* First pass over rays [c0, c0 + m): misses and rays from inside (their part
 * of the chord needs the whole entry) are answered at once, the others kept
 * with their keys and counted per bucket.  Returns how many were kept. */
static size_t sort_gather(const vxt_texture *t, const double *origins, const double *dirs, size_t c0,
                          size_t m, double *tau, sort_scratch *s) {
    const vxt__kind *K = vxt__kind_of(t);
    memset(s->start, 0, ((size_t)s->buckets + 1) * sizeof *s->start);
    size_t kept = 0;
    for (size_t i = 0; i < m; i++) {
        vxt__entry e;
        if (!vxt__ray_entry(t, origins + 3 * (c0 + i), dirs + 3 * (c0 + i), &e)) {
            tau[c0 + i] = 0;
        } else if (e.t0 < 0) {
            tau[c0 + i] = vxt__ray_part(t, &e, K->lookup(t, 0, &e));
        } else {
            vxt__line *r = &s->in[kept];
            memcpy(r->x, e.x, sizeof r->x);
            r->ray = (uint32_t)i;
            r->f = (uint8_t)e.f;
            r->g = (uint8_t)e.g;
            uint32_t k = K->order(t, &e);
            s->key[kept++] = k;
            s->start[k + 1]++;
        }
    }
    return kept;
}

/* One chunk: gather, counting sort by key, look up in key order. */
static void sort_chunk(const vxt_texture *t, const double *origins, const double *dirs, size_t c0, size_t m,
                       double *tau, sort_scratch *s) {
    const vxt__kind *K = vxt__kind_of(t);
    size_t kept = sort_gather(t, origins, dirs, c0, m, tau, s);
    for (uint32_t b = 0; b < s->buckets; b++)
        s->start[b + 1] += s->start[b];
    for (size_t r = 0; r < kept; r++)
        s->out[s->start[s->key[r]]++] = s->in[r];
    vxt__entry e;
    e.have_axes = 0;
    for (size_t r = 0; r < kept; r++) {
        const vxt__line *q = &s->out[r];
        e.f = q->f;
        e.g = q->g;
        memcpy(e.x, q->x, sizeof e.x);
        tau[c0 + q->ray] = K->lookup(t, 0, &e);
    }
}

static void batch_sorted(const vxt_texture *t, size_t n, const double *origins, const double *dirs,
                         double *tau, void *block, uint32_t buckets, size_t chunk) {
    sort_scratch s;
    scratch_carve(block, buckets, chunk, &s);
    for (size_t c0 = 0; c0 < n; c0 += chunk)
        sort_chunk(t, origins, dirs, c0, n - c0 < chunk ? n - c0 : chunk, tau, &s);
}

/* A block's rows are all requested before the first lookup reads them. */
static void batch_prefetched(const vxt_texture *t, size_t n, const double *origins, const double *dirs,
                             double *tau) {
    const vxt__kind *K = vxt__kind_of(t);
    vxt__entry block[BATCH_BLOCK];
    int in[BATCH_BLOCK];
    for (size_t b0 = 0; b0 < n; b0 += BATCH_BLOCK) {
        size_t m = n - b0 < BATCH_BLOCK ? n - b0 : BATCH_BLOCK;
        for (size_t k = 0; k < m; k++) {
            in[k] = vxt__ray_entry(t, origins + 3 * (b0 + k), dirs + 3 * (b0 + k), &block[k]);
            if (in[k]) K->prefetch(t, &block[k]);
        }
        for (size_t k = 0; k < m; k++)
            tau[b0 + k] = in[k] ? vxt__ray_part(t, &block[k], K->lookup(t, 0, &block[k])) : 0;
    }
}

/* Complete level-0 tables too large for a core's cache. */
static int big_tables(const vxt_texture *t) {
    uint64_t bytes = 0;
    for (int f = 0; f < VXT_FACES; f++)
        bytes += vxt__level_face_values(&t->lv[0], f) * sizeof(float);
    return !vxt__incomplete(t) && bytes > BATCH_RESIDENT_BYTES;
}

static uint32_t order_buckets(const vxt_texture *t) {
    const vxt__kind *K = vxt__kind_of(t);
    return K->order_count ? K->order_count(t) : 0;
}

/* The order's buckets if a batch of n rays is to be sorted, else 0. */
static uint32_t sort_buckets(const vxt_texture *t, size_t n) {
    return n >= SORT_MIN && big_tables(t) ? order_buckets(t) : 0;
}

size_t vxt_batch_scratch_size(const vxt_texture *t, size_t n) {
    uint32_t buckets = t ? sort_buckets(t, n) : 0;
    return buckets ? scratch_bytes(buckets, chunk_for(n)) : 0;
}

void vxt_trace_batch_scratch(const vxt_texture *t, size_t n, const double *origins, const double *dirs,
                             double *tau, double *transmittance, void *scratch, size_t size) {
    uint32_t buckets = sort_buckets(t, n);
    size_t chunk = buckets && scratch ? chunk_fitting(buckets, chunk_for(n), size) : 0;
    if (chunk) {
        batch_sorted(t, n, origins, dirs, tau, scratch, buckets, chunk);
    } else if (vxt__kind_of(t)->prefetch && !order_buckets(t) && big_tables(t)) {
        batch_prefetched(t, n, origins, dirs, tau);
    } else {
        /* kinds with an order, unsorted (fewer than SORT_MIN rays, or no
         * scratch): their prefetch pass measured slower than single calls */
        for (size_t i = 0; i < n; i++)
            tau[i] = vxt_trace(t, origins + 3 * i, dirs + 3 * i, NULL);
    }
    if (transmittance)
        for (size_t i = 0; i < n; i++)
            transmittance[i] = exp(-tau[i]);
}

void vxt_trace_batch(const vxt_texture *t, size_t n, const double *origins, const double *dirs, double *tau,
                     double *transmittance) {
    size_t size = vxt_batch_scratch_size(t, n);
    void *scratch = size ? vxt__malloc(t->ap, size) : NULL; /* NULL: the batch runs unsorted */
    vxt_trace_batch_scratch(t, n, origins, dirs, tau, transmittance, scratch, size);
    vxt__free(t->ap, scratch);
}

void vxt_trace_segment_batch(const vxt_texture *t, size_t n, const double *a, const double *b, double *tau,
                             double *transmittance) {
    for (size_t i = 0; i < n; i++) {
        double v = vxt_trace_segment(t, a + 3 * i, b + 3 * i, NULL);
        tau[i] = v;
        if (transmittance) transmittance[i] = exp(-v);
    }
}
