/* Batched traces and segments.  Single lookups are bound by memory latency:
 * a 256-tap pair lookup touches about 64 cache lines spread over the table,
 * and one call's loads already fill the core's miss buffers, so prefetching
 * cannot hide more.  A batch can do what one call cannot: reorder.  Batches
 * over a kind with a locality order (face-pair Catmull-Rom) are looked up
 * sorted by it, so the rows one query brings into cache serve the next
 * queries of neighbouring entry cells; other kinds request a block's rows
 * before reading them.  Either way every answer is the single call's, bit for
 * bit. */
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
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION /* fuzz and coverage builds: small inputs sort too */
#define BATCH_RESIDENT_BYTES 0
#else
#define BATCH_RESIDENT_BYTES ((uint64_t)1 << 20)
#endif
#endif
/* Sorted batches: at least SORT_MIN queries (at 256 the sort measured no
 * gain, at 1024 1.1-1.3x), at most SORT_CHUNK at once: the scratch is 116
 * bytes a query (15 MB), and the gain grows with the queries per table row
 * (23 MB of tables, 200 000 rays: 1.8x in chunks of 32 768, 2.1x of 131 072).
 * Sorting indices instead of copying the kept lines measured slower. */
#ifndef SORT_MIN
#define SORT_MIN 1024
#endif
/* Sorted segments: the depth profiles of the query this many ahead are
 * requested before the current lookup (24 bytes a line, six times the
 * chord's value, and their loads used to wait for the chord's: 100 000
 * segments, 20 cells, 580 -> 407 ns; 1 to 16 ahead measured alike). */
#ifndef PARTIAL_AHEAD
#define PARTIAL_AHEAD 2
#endif
#ifndef SORT_CHUNK
#define SORT_CHUNK 131072
#endif

/* What a sorted batch keeps of a query: the line's table coordinates (all a
 * kind with an order reads), the part of its chord asked for, and where the
 * answer goes. */
typedef struct vxt__line {
    double x[4];
    double fa, fb;
    uint32_t query;
    uint8_t f, g, entry_is_g;
} vxt__line;

/* A batch's queries: rays (origins, directions) or segments (a, b); rays
 * of a lit batch also answer their radiance into rgb (NULL: none). */
typedef struct batch_in {
    const double *p, *q;
    int segments;
    double *rgb;
} batch_in;

static int query_entry(const vxt_texture *t, const batch_in *in, size_t i, vxt__entry *e) {
    const double *p = in->p + 3 * i, *q = in->q + 3 * i;
    if (!in->segments) return vxt__ray_entry(t, p, q, e);
    double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}; /* as vxt_trace_segment */
    return vxt__ray_entry(t, p, d, e) && e->t0 < 1;
}

/* Query i if the light volume answers it (vxt__light_shadow). */
static int light_query(const vxt_texture *t, const batch_in *in, size_t i, double *tau) {
    if (!t->light) return 0;
    const double *p = in->p + 3 * i, *q = in->q + 3 * i;
    if (!in->segments) return vxt__light_shadow(t, p, q, INFINITY, tau);
    double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    return vxt__light_shadow(t, p, d, 1, tau);
}

typedef struct sort_scratch {
    vxt__line *line, *out;
    uint32_t *key, *start; /* start: order_count + 1 bucket offsets */
    uint32_t buckets, param;
} sort_scratch;

static size_t scratch_bytes(uint32_t buckets, size_t chunk) {
    return 8 + chunk * (2 * sizeof(vxt__line) + sizeof(uint32_t)) + ((size_t)buckets + 1) * sizeof(uint32_t);
}

/* Equal parts of at most SORT_CHUNK queries: each part shares as much. */
static size_t chunk_for(size_t n) {
    size_t parts = (n + SORT_CHUNK - 1) / SORT_CHUNK;
    return (n + parts - 1) / parts;
}

/* The queries a block of `bytes` sorts at once, at most `want` (0: too few). */
static size_t chunk_fitting(uint32_t buckets, size_t want, size_t bytes) {
    size_t fixed = scratch_bytes(buckets, 0);
    if (bytes <= fixed) return 0;
    size_t fit = (bytes - fixed) / (2 * sizeof(vxt__line) + sizeof(uint32_t));
    size_t c = fit < want ? fit : want;
    return c >= SORT_MIN || c == want ? c : 0;
}

static void scratch_carve(void *block, uint32_t buckets, uint32_t param, size_t chunk, sort_scratch *s) {
    uintptr_t p = ((uintptr_t)block + 7) & ~(uintptr_t)7;
    s->buckets = buckets;
    s->param = param;
    s->line = (vxt__line *)p;
    s->out = s->line + chunk;
    s->key = (uint32_t *)(s->out + chunk);
    s->start = s->key + chunk;
}

/* First pass over queries [c0, c0 + m): misses answered at once, the others
 * kept with their keys and counted per bucket.  Returns how many were kept. */
static size_t sort_gather(const vxt_texture *t, const batch_in *in, size_t c0, size_t m, double *tau,
                          sort_scratch *s) {
    const vxt__kind *K = vxt__kind_of(t);
    memset(s->start, 0, ((size_t)s->buckets + 1) * sizeof *s->start);
    size_t kept = 0;
    for (size_t i = 0; i < m; i++) {
        vxt__entry e;
        if (light_query(t, in, c0 + i, &tau[c0 + i])) continue;
        if (!query_entry(t, in, c0 + i, &e)) {
            tau[c0 + i] = 0;
            continue;
        }
        vxt__line *r = &s->line[kept];
        memcpy(r->x, e.x, sizeof r->x);
        vxt__chord_span(&e, in->segments ? 1 : INFINITY, &r->fa, &r->fb);
        r->query = (uint32_t)i;
        r->f = (uint8_t)e.f;
        r->g = (uint8_t)e.g;
        r->entry_is_g = e.face != e.f;
        uint32_t k = K->order(t, &e, s->param);
        s->key[kept++] = k;
        s->start[k + 1]++;
    }
    return kept;
}

/* A lit batch's ray i over a whole chord from outside (the part [fa, fb] of
 * it asked for), at entry e: tau and radiance as vxt_trace's lit hit answers
 * them (the same lookup, the direction the phase needs formed as the entry
 * forms it: the same bits).  0 for a line that carries no radiance, answered
 * as any other. */
static int lit_whole(const vxt_texture *t, const batch_in *in, size_t i, double fa, double fb, vxt__entry *e,
                     double *tau) {
    const vxt__kind *K = vxt__kind_of(t);
    if (!t->rad || !K->lookup_lit || fa > 0 || fb < 1) return 0;
    vxt__object_dir(t, in->q + 3 * i, e->dn);
    float S[2];
    double chord = K->lookup_lit(t, e, e->face == e->f, S);
    tau[i] = chord; /* the whole chord */
    vxt__chord_radiance(t, e, chord, S, in->rgb + 3 * i);
    return 1;
}

/* One chunk: gather, counting sort by key, look up in key order. */
static void sort_chunk(const vxt_texture *t, const batch_in *in, size_t c0, size_t m, double *tau,
                       sort_scratch *s) {
    const vxt__kind *K = vxt__kind_of(t);
    size_t kept = sort_gather(t, in, c0, m, tau, s);
    for (uint32_t b = 0; b < s->buckets; b++)
        s->start[b + 1] += s->start[b];
    for (size_t r = 0; r < kept; r++)
        s->out[s->start[s->key[r]]++] = s->line[r];
    vxt__entry e, ahead;
    e.have_axes = 0;
    ahead.have_axes = 0;
    for (size_t r = 0; r < kept; r++) {
        const vxt__line *q = &s->out[r];
        if (K->prefetch_partial && r + PARTIAL_AHEAD < kept) {
            const vxt__line *n = &s->out[r + PARTIAL_AHEAD];
            if (n->fa > 0 || n->fb < 1) {
                ahead.f = n->f;
                ahead.g = n->g;
                memcpy(ahead.x, n->x, sizeof ahead.x);
                K->prefetch_partial(t, &ahead);
            }
        }
        e.f = q->f;
        e.g = q->g;
        e.face = q->entry_is_g ? q->g : q->f;
        memcpy(e.x, q->x, sizeof e.x);
        /* a sketch walks the chord in object space, which a kept line does not
         * hold: a part of a chord finds its entry again (the walk costs more) */
        if (t->sketch && (q->fa > 0 || q->fb < 1)) {
            vxt__entry full;
            query_entry(t, in, c0 + q->query, &full);
            memcpy(e.p0, full.p0, sizeof e.p0);
            memcpy(e.dn, full.dn, sizeof e.dn);
            e.len = full.len;
        }
        unsigned flags = 0;
        if (in->rgb && lit_whole(t, in, c0 + q->query, q->fa, q->fb, &e, tau)) continue;
        tau[c0 + q->query] = vxt__chord_part(t, &e, K->lookup(t, 0, &e), q->fa, q->fb, &flags);
    }
}

/* A block's rows are all requested before the first lookup reads them (a lit
 * batch's radiance rows too). */
static void batch_prefetched(const vxt_texture *t, size_t n, const batch_in *in, double *tau) {
    const vxt__kind *K = vxt__kind_of(t);
    void (*prefetch)(const vxt_texture *, vxt__entry *) =
        in->rgb && t->rad && K->prefetch_lit ? K->prefetch_lit : K->prefetch;
    vxt__entry block[BATCH_BLOCK];
    int hit[BATCH_BLOCK];
    for (size_t b0 = 0; b0 < n; b0 += BATCH_BLOCK) {
        size_t m = n - b0 < BATCH_BLOCK ? n - b0 : BATCH_BLOCK;
        for (size_t k = 0; k < m; k++) {
            hit[k] = light_query(t, in, b0 + k, &tau[b0 + k]) ? -1 : query_entry(t, in, b0 + k, &block[k]);
            if (hit[k] > 0) prefetch(t, &block[k]);
        }
        for (size_t k = 0; k < m; k++) {
            double fa, fb, chord;
            unsigned flags = 0;
            if (hit[k] < 0) continue; /* answered by the light volume */
            if (!hit[k]) {
                tau[b0 + k] = 0;
                continue;
            }
            vxt__chord_span(&block[k], in->segments ? 1 : INFINITY, &fa, &fb);
            if (in->rgb && lit_whole(t, in, b0 + k, fa, fb, &block[k], tau)) continue;
            chord = K->lookup(t, 0, &block[k]);
            tau[b0 + k] = vxt__chord_part(t, &block[k], chord, fa, fb, &flags);
        }
    }
}

/* Complete level-0 tables too large for a core's cache. */
static int big_tables(const vxt_texture *t) {
    uint64_t bytes = 0;
    for (int f = 0; f < VXT_FACES; f++)
        bytes += vxt__level_face_values(&t->lv[0], f) * (t->q8     ? 1
                                                         : t->half ? sizeof(uint16_t)
                                                                   : sizeof(float));
    return !vxt__incomplete(t) && bytes > BATCH_RESIDENT_BYTES;
}

static uint32_t order_buckets(const vxt_texture *t, uint32_t *param) {
    const vxt__kind *K = vxt__kind_of(t);
    *param = 0;
    return K->order_count ? K->order_count(t, param) : 0;
}

/* The order's buckets if a batch of n queries is to be sorted, else 0. */
static uint32_t sort_buckets(const vxt_texture *t, size_t n, uint32_t *param) {
    *param = 0;
    return n >= SORT_MIN && big_tables(t) ? order_buckets(t, param) : 0;
}

size_t vxt_batch_scratch_size(const vxt_texture *t, size_t n) {
    uint32_t param, buckets = t ? sort_buckets(t, n, &param) : 0;
    return buckets ? scratch_bytes(buckets, chunk_for(n)) : 0;
}

static void batch_run(const vxt_texture *t, size_t n, const batch_in *in, double *tau, double *transmittance,
                      void *scratch, size_t size) {
    uint32_t param, buckets = sort_buckets(t, n, &param);
    size_t chunk = buckets && scratch ? chunk_fitting(buckets, chunk_for(n), size) : 0;
    if (chunk) {
        sort_scratch s;
        scratch_carve(scratch, buckets, param, chunk, &s);
        for (size_t c0 = 0; c0 < n; c0 += chunk)
            sort_chunk(t, in, c0, n - c0 < chunk ? n - c0 : chunk, tau, &s);
    } else if (vxt__kind_of(t)->prefetch && !order_buckets(t, &param) && big_tables(t)) {
        batch_prefetched(t, n, in, tau);
    } else {
        /* kinds with an order, unsorted (fewer than SORT_MIN queries, or no
         * scratch): their prefetch pass measured slower than single calls */
        for (size_t i = 0; i < n; i++) {
            vxt_hit h = {.struct_size = sizeof h}, *hp = in->rgb ? &h : NULL;
            tau[i] = in->segments ? vxt_trace_segment(t, in->p + 3 * i, in->q + 3 * i, hp)
                                  : vxt_trace(t, in->p + 3 * i, in->q + 3 * i, hp);
            if (hp) memcpy(in->rgb + 3 * i, h.radiance, sizeof h.radiance);
        }
    }
    if (transmittance)
        for (size_t i = 0; i < n; i++)
            transmittance[i] = exp(-tau[i]);
}

/* With scratch from the texture's allocator; NULL (refused): unsorted. */
static void batch_alloc(const vxt_texture *t, size_t n, const batch_in *in, double *tau,
                        double *transmittance) {
    size_t size = vxt_batch_scratch_size(t, n);
    void *scratch = size ? vxt__malloc(t->ap, size) : NULL;
    batch_run(t, n, in, tau, transmittance, scratch, size);
    vxt__free(t->ap, scratch);
}

void vxt_trace_batch_scratch(const vxt_texture *t, size_t n, const double *origins, const double *dirs,
                             double *tau, double *transmittance, void *scratch, size_t size) {
    batch_in in = {origins, dirs, 0, NULL};
    batch_run(t, n, &in, tau, transmittance, scratch, size);
}

void vxt_trace_batch(const vxt_texture *t, size_t n, const double *origins, const double *dirs, double *tau,
                     double *transmittance) {
    batch_in in = {origins, dirs, 0, NULL};
    batch_alloc(t, n, &in, tau, transmittance);
}

void vxt_trace_batch_lit(const vxt_texture *t, size_t n, const double *origins, const double *dirs,
                         double *tau, double *radiance) {
    batch_in in = {origins, dirs, 0, radiance};
    memset(radiance, 0, n * 3 * sizeof *radiance); /* misses, rays from inside: none */
    batch_alloc(t, n, &in, tau, NULL);
}

void vxt_trace_batch_lit_scratch(const vxt_texture *t, size_t n, const double *origins, const double *dirs,
                                 double *tau, double *radiance, void *scratch, size_t size) {
    batch_in in = {origins, dirs, 0, radiance};
    memset(radiance, 0, n * 3 * sizeof *radiance);
    batch_run(t, n, &in, tau, NULL, scratch, size);
}

void vxt_trace_segment_batch_scratch(const vxt_texture *t, size_t n, const double *a, const double *b,
                                     double *tau, double *transmittance, void *scratch, size_t size) {
    batch_in in = {a, b, 1, NULL};
    batch_run(t, n, &in, tau, transmittance, scratch, size);
}

void vxt_trace_segment_batch(const vxt_texture *t, size_t n, const double *a, const double *b, double *tau,
                             double *transmittance) {
    batch_in in = {a, b, 1, NULL};
    batch_alloc(t, n, &in, tau, transmittance);
}
