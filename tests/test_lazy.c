/* Lazy textures: only the header, the index and the chunks a query needs are
 * read; answers equal the whole-file texture's bit for bit, with any cache
 * size, from many threads, from callbacks, memory and mapped files. */
#include "testutil.h"

#include <pthread.h>

typedef struct counting {
    const unsigned char *p;
    size_t n;
    uint64_t bytes, end; /* bytes read, furthest byte read */
    size_t reads;
    uint64_t off[8192];
} counting;

static size_t count_read(void *user, uint64_t off, void *dst, size_t size) {
    counting *c = user;
    if (off > c->n || size > c->n - off) return 0;
    memcpy(dst, c->p + off, size);
    if (c->reads < 8192) c->off[c->reads] = off;
    c->reads++;
    c->bytes += size;
    if (off + size > c->end) c->end = off + size;
    return size;
}

/* Chunk index by offset, or -1. */
static long chunk_at(const vxt_texture *t, uint64_t off) {
    for (size_t i = 0; i < vxt_texture_chunk_count(t); i++) {
        vxt_chunk_info c = {.struct_size = sizeof c};
        vxt_texture_chunk(t, i, &c);
        if (c.offset == off) return (long)i;
    }
    return -1;
}

/* Rays from below the box that enter through face 4 (z = min) only. */
static void face4_ray(uint64_t *rng, double o[3], double d[3]) {
    o[0] = 0.15 + 0.7 * test_uniform(rng);
    o[1] = 0.15 + 0.7 * test_uniform(rng);
    o[2] = -0.05;
    d[0] = 0.4 * (test_uniform(rng) - 0.5);
    d[1] = 0.4 * (test_uniform(rng) - 0.5);
    d[2] = 1;
}

typedef struct job {
    const vxt_texture *lazy, *eager;
    uint64_t seed;
    int mismatches;
} job;

static void *trace_many(void *arg) {
    job *j = arg;
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(j->eager, &in);
    uint64_t rng = j->seed;
    for (int i = 0; i < 3000; i++) {
        double o[3], d[3];
        vxt_random_line(&rng, in.box_min, in.box_max, o, d);
        double lev = (i % 3) * 0.75;
        if (vxt_trace_level(j->lazy, o, d, lev, NULL) != vxt_trace_level(j->eager, o, d, lev, NULL))
            j->mismatches++;
    }
    return NULL;
}

/* What every case starts from: the baked texture, its file in memory, the
 * whole-file texture, and what opening and face 4's level-0 chunks cost. */
typedef struct fixture {
    vxt_scene *s;
    vxt_texture *baked, *eager;
    void *buf;
    size_t n;
    uint64_t open_bytes, face4_bytes, face4_chunks;
    vxt_open_options oo;
} fixture;

static void fixture_make(fixture *F) {
    F->s = test_cloud_scene();
    F->baked = test_bake_tiled(F->s, 16, 17, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 0, VXT_LAYOUT_NODES, 4);
    /* every ray read where it enters: the locality the one-face cases assert
     * (with oblique exits a grazing ray also reads the face it leaves by) */
    CHECK_RC(vxt_texture_set_oblique_exits(F->baked, 0), VXT_OK);
    CHECK_RC(vxt_write_memory(F->baked, &F->buf, &F->n, NULL), VXT_OK);
    F->eager = NULL;
    CHECK_RC(vxt_open_memory(F->buf, F->n, NULL, &F->eager, NULL), VXT_OK);
    vxt_chunk_info c0 = {.struct_size = sizeof c0};
    vxt_texture_chunk(F->eager, 0, &c0);
    F->open_bytes = c0.offset; /* header, blocks and index */
    F->face4_bytes = F->face4_chunks = 0;
    for (size_t i = 0; i < vxt_texture_chunk_count(F->eager); i++) {
        vxt_chunk_info c = {.struct_size = sizeof c};
        vxt_texture_chunk(F->eager, i, &c);
        if (c.level == 0 && c.face == 4) {
            F->face4_bytes += 32 + c.stored_size;
            F->face4_chunks++;
        }
    }
    vxt_open_options_init(&F->oo);
    F->oo.lazy = 1;
}

static void fixture_free(fixture *F) {
    free(F->buf);
    vxt_texture_free(F->eager);
    vxt_texture_free(F->baked);
    vxt_scene_free(F->s);
}

/* Reads after index `from` that are not chunks of (level, face 4). */
static int stray_reads(const fixture *F, const counting *cnt, size_t from, uint32_t level) {
    int stray = 0;
    for (size_t i = from; i < cnt->reads; i++) {
        long ci = chunk_at(F->eager, cnt->off[i]);
        vxt_chunk_info c = {.struct_size = sizeof c};
        if (ci < 0 || vxt_texture_chunk(F->eager, (size_t)ci, &c) != VXT_OK || c.level != level ||
            c.face != 4)
            stray++;
    }
    return stray;
}

/* 1. one face at one level: the header, the index and those chunks */
static void test_one_face(fixture *F) {
    static counting cnt;
    memset(&cnt, 0, sizeof cnt);
    cnt.p = F->buf;
    cnt.n = F->n;
    vxt_texture *lazy = NULL;
    CHECK_RC(vxt_open_callbacks(count_read, &cnt, F->n, &F->oo, &lazy, NULL), VXT_OK);
    CHECK(cnt.end == F->open_bytes); /* opening reads nothing past the index */
    size_t after_open = cnt.reads;
    uint64_t rng = 5;
    int mism = 0;
    for (int i = 0; i < 2000; i++) {
        double o[3], d[3];
        face4_ray(&rng, o, d);
        vxt_hit h = {.struct_size = sizeof h};
        double a = vxt_trace(lazy, o, d, &h), b = vxt_trace(F->eager, o, d, NULL);
        if (a != b || h.face != 4 || h.level != 0) mism++;
    }
    CHECK(mism == 0);
    CHECK(stray_reads(F, &cnt, after_open, 0) == 0);
    CHECK(cnt.bytes <= F->open_bytes + F->face4_bytes && cnt.bytes > F->open_bytes);
    vxt_io_stats io = {.struct_size = sizeof io};
    vxt_texture_io_stats(lazy, &io);
    CHECK(io.bytes_read == cnt.bytes && io.chunks_fetched == cnt.reads - after_open && io.evictions == 0);
    printf("one face, level 0: read %llu of %zu bytes (header + index %llu, %llu of %llu face-4 chunks)\n",
           (unsigned long long)cnt.bytes, F->n, (unsigned long long)F->open_bytes,
           (unsigned long long)io.chunks_fetched, (unsigned long long)F->face4_chunks);
    /* the same rays at level 2 read only level-2 chunks of face 4 */
    size_t before = cnt.reads;
    rng = 5;
    for (int i = 0; i < 2000; i++) {
        double o[3], d[3];
        face4_ray(&rng, o, d);
        vxt_hit h = {.struct_size = sizeof h};
        if (vxt_trace_level(lazy, o, d, 2, &h) != vxt_trace_level(F->eager, o, d, 2, NULL) || h.level != 2)
            mism++;
    }
    CHECK(mism == 0);
    CHECK(stray_reads(F, &cnt, before, 2) == 0 && cnt.reads > before);
    /* samples and writes */
    CHECK(vxt_sample_at(lazy, 1, 3, 2, 5, 4, 4) == vxt_sample_at(F->eager, 1, 3, 2, 5, 4, 4));
    CHECK(vxt_sample(lazy, 0, 16, 16, 16, 0) == vxt_sample(F->eager, 0, 16, 16, 16, 0));
    void *out;
    size_t on;
    CHECK_RC(vxt_write_memory(lazy, &out, &on, NULL), VXT_ERR_INVALID_ARG);
    CHECK_RC(vxt_texture_status(lazy, NULL), VXT_OK);
    vxt_texture_free(lazy);
}

/* 2. a cache of two tiles: evictions, bounded memory, the same answers */
static void test_small_cache(fixture *F) {
    uint64_t tile = 4ull * 4 * 17 * 17 * sizeof(float);
    F->oo.cache_bytes = 2 * tile;
    vxt_texture *lazy = NULL;
    CHECK_RC(vxt_open_memory(F->buf, F->n, &F->oo, &lazy, NULL), VXT_OK);
    job j1 = {lazy, F->eager, 11, 0};
    trace_many(&j1);
    CHECK(j1.mismatches == 0);
    vxt_io_stats io = {.struct_size = sizeof io};
    vxt_texture_io_stats(lazy, &io);
    CHECK(io.evictions > 0 && io.cached_bytes <= 2 * tile);
    printf("2-tile cache: %llu chunk reads, %llu evictions, %llu bytes cached\n",
           (unsigned long long)io.chunks_fetched, (unsigned long long)io.evictions,
           (unsigned long long)io.cached_bytes);
    vxt_texture_free(lazy);
}

/* 3. four threads on one lazy texture with a cache of two tiles */
static void test_threads(fixture *F) {
    F->oo.cache_bytes = 2ull * 4 * 4 * 17 * 17 * sizeof(float);
    vxt_texture *lazy = NULL;
    CHECK_RC(vxt_open_memory(F->buf, F->n, &F->oo, &lazy, NULL), VXT_OK);
    pthread_t th[4];
    job jobs[4];
    for (int i = 0; i < 4; i++) {
        jobs[i] = (job){lazy, F->eager, 100 + (uint64_t)i, 0};
        pthread_create(&th[i], NULL, trace_many, &jobs[i]);
    }
    for (int i = 0; i < 4; i++) {
        pthread_join(th[i], NULL);
        CHECK(jobs[i].mismatches == 0);
    }
    vxt_io_stats io = {.struct_size = sizeof io};
    vxt_texture_io_stats(lazy, &io);
    CHECK(io.evictions > 0);
    vxt_texture_free(lazy);
}

/* 4. a damaged chunk: the query falls back to a coarser level, and the
 * texture's status names the chunk */
static void test_damaged_chunk(fixture *F) {
    unsigned char *bad = malloc(F->n);
    memcpy(bad, F->buf, F->n);
    size_t victim = 0;
    for (size_t i = 0; i < vxt_texture_chunk_count(F->eager); i++) {
        vxt_chunk_info c = {.struct_size = sizeof c};
        vxt_texture_chunk(F->eager, i, &c);
        if (c.level == 0 && c.face == 4 && c.j0 == 4 && c.k0 == 4) {
            victim = i;
            bad[c.offset + 40] ^= 0x20;
        }
    }
    vxt_texture *lazy = NULL;
    CHECK_RC(vxt_open_memory(bad, F->n, &F->oo, &lazy, NULL), VXT_OK);
    double o[3] = {0.375, 0.375, -0.5}, d[3] = {0, 0, 1};
    vxt_hit h = {.struct_size = sizeof h};
    double tau = vxt_trace(lazy, o, d, &h);
    CHECK(isfinite(tau) && tau >= 0 && (h.flags & VXT_HIT_COARSER) && h.level >= 1);
    vxt_diag dg;
    CHECK_RC(vxt_texture_status(lazy, &dg), VXT_ERR_CRC);
    char want[64];
    snprintf(want, sizeof want, "chunk %zu", victim);
    CHECK(strstr(dg.message, want) != NULL);
    printf("damaged chunk: answered from level %g; status: %s\n", h.level, dg.message);
    vxt_texture_free(lazy);
    free(bad);
}

/* 5. a mapped file, and what is refused at open as without lazy */
static void test_mapped_file(fixture *F) {
    const char *path = VXT_BINARY_DIR "/lazy-test.vxt";
    vxt_texture *lazy = NULL;
    CHECK_RC(vxt_write_file(F->baked, path, NULL), VXT_OK);
    CHECK_RC(vxt_open_file(path, &F->oo, &lazy, NULL), VXT_OK);
    uint64_t rng = 5;
    int mism = 0;
    for (int i = 0; i < 500; i++) {
        double o[3], d[3];
        face4_ray(&rng, o, d);
        if (vxt_trace(lazy, o, d, NULL) != vxt_trace(F->eager, o, d, NULL)) mism++;
    }
    CHECK(mism == 0);
    vxt_io_stats io = {.struct_size = sizeof io};
    vxt_texture_io_stats(lazy, &io);
    CHECK(io.bytes_read > F->open_bytes && io.bytes_read <= F->open_bytes + F->face4_bytes);
    vxt_texture_free(lazy);
    remove(path);
    CHECK_RC(vxt_open_file(VXT_BINARY_DIR "/no-such.vxt", &F->oo, &lazy, NULL), VXT_ERR_IO);
    ((unsigned char *)F->buf)[20] ^= 1;
    CHECK_RC(vxt_open_memory(F->buf, F->n, &F->oo, &lazy, NULL), VXT_ERR_CRC);
    ((unsigned char *)F->buf)[20] ^= 1;
}

int main(int argc, char **argv) {
    fixture F;
    fixture_make(&F);
    TEST_CASE("one_face", test_one_face(&F));
    TEST_CASE("small_cache", test_small_cache(&F));
    TEST_CASE("threads", test_threads(&F));
    TEST_CASE("damaged_chunk", test_damaged_chunk(&F));
    TEST_CASE("mapped_file", test_mapped_file(&F));
    fixture_free(&F);
    return test_report("test_lazy");
}
