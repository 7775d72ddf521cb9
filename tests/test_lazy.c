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
        vxt_chunk_info c;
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
    vxt_info in;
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

int main(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_texture *baked =
        test_bake_tiled(s, 16, 17, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 0, VXT_LAYOUT_NODES, 4);
    void *buf;
    size_t n;
    CHECK_RC(vxt_write_memory(baked, &buf, &n, NULL), VXT_OK);
    vxt_texture *eager = NULL;
    CHECK_RC(vxt_open_memory(buf, n, NULL, &eager, NULL), VXT_OK);
    vxt_chunk_info c0;
    vxt_texture_chunk(eager, 0, &c0);
    uint64_t data_offset = c0.offset;

    /* 1. one face at one level: the header, the index and those chunks */
    static counting cnt;
    cnt.p = buf;
    cnt.n = n;
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.lazy = 1;
    vxt_texture *lazy = NULL;
    CHECK_RC(vxt_open_callbacks(count_read, &cnt, n, &oo, &lazy, NULL), VXT_OK);
    CHECK(cnt.end == data_offset); /* opening reads nothing past the index */
    size_t after_open = cnt.reads;
    uint64_t open_bytes = cnt.bytes;
    uint64_t rng = 5;
    int mism = 0;
    for (int i = 0; i < 2000; i++) {
        double o[3], d[3];
        face4_ray(&rng, o, d);
        vxt_hit h;
        double a = vxt_trace(lazy, o, d, &h), b = vxt_trace(eager, o, d, NULL);
        if (a != b || h.face != 4 || h.level != 0) mism++;
    }
    CHECK(mism == 0);
    uint64_t face4_bytes = 0, face4_chunks = 0;
    for (size_t i = 0; i < vxt_texture_chunk_count(eager); i++) {
        vxt_chunk_info c;
        vxt_texture_chunk(eager, i, &c);
        if (c.level == 0 && c.face == 4) {
            face4_bytes += 32 + c.stored_size;
            face4_chunks++;
        }
    }
    int stray = 0;
    for (size_t i = after_open; i < cnt.reads; i++) {
        long ci = chunk_at(eager, cnt.off[i]);
        vxt_chunk_info c;
        if (ci < 0 || !vxt_texture_chunk(eager, (size_t)ci, &c) || c.level != 0 || c.face != 4) stray++;
    }
    CHECK(stray == 0);
    CHECK(cnt.bytes <= open_bytes + face4_bytes && cnt.bytes > open_bytes);
    vxt_io_stats io;
    vxt_texture_io_stats(lazy, &io);
    CHECK(io.bytes_read == cnt.bytes && io.chunks_fetched == cnt.reads - after_open && io.evictions == 0);
    printf("one face, level 0: read %llu of %zu bytes (header + index %llu, %llu of %llu face-4 chunks)\n",
           (unsigned long long)cnt.bytes, n, (unsigned long long)open_bytes,
           (unsigned long long)io.chunks_fetched, (unsigned long long)face4_chunks);
    /* the same rays at level 2 read only level-2 chunks of face 4 */
    size_t before = cnt.reads;
    rng = 5;
    for (int i = 0; i < 2000; i++) {
        double o[3], d[3];
        face4_ray(&rng, o, d);
        vxt_hit h;
        if (vxt_trace_level(lazy, o, d, 2, &h) != vxt_trace_level(eager, o, d, 2, NULL) || h.level != 2)
            mism++;
    }
    CHECK(mism == 0);
    for (size_t i = before; i < cnt.reads; i++) {
        long ci = chunk_at(eager, cnt.off[i]);
        vxt_chunk_info c;
        if (ci < 0 || !vxt_texture_chunk(eager, (size_t)ci, &c) || c.level != 2 || c.face != 4) stray++;
    }
    CHECK(stray == 0 && cnt.reads > before);
    /* samples and writes */
    CHECK(vxt_sample_at(lazy, 1, 3, 2, 5, 4, 4) == vxt_sample_at(eager, 1, 3, 2, 5, 4, 4));
    CHECK(vxt_sample(lazy, 0, 16, 16, 16, 0) == vxt_sample(eager, 0, 16, 16, 16, 0));
    void *out;
    size_t on;
    CHECK_RC(vxt_write_memory(lazy, &out, &on, NULL), VXT_ERR_INVALID_ARG);
    CHECK_RC(vxt_texture_status(lazy, NULL), VXT_OK);
    vxt_texture_free(lazy);

    /* 2. a cache of two tiles: evictions, bounded memory, the same answers */
    vxt_chunk_info big;
    vxt_texture_chunk(eager, vxt_texture_chunk_count(eager) - 1, &big);
    uint64_t tile = 4ull * 4 * 17 * 17 * sizeof(float);
    oo.cache_bytes = 2 * tile;
    CHECK_RC(vxt_open_memory(buf, n, &oo, &lazy, NULL), VXT_OK);
    job j1 = {lazy, eager, 11, 0};
    trace_many(&j1);
    CHECK(j1.mismatches == 0);
    vxt_texture_io_stats(lazy, &io);
    CHECK(io.evictions > 0 && io.cached_bytes <= 2 * tile);
    printf("2-tile cache: %llu chunk reads, %llu evictions, %llu bytes cached\n",
           (unsigned long long)io.chunks_fetched, (unsigned long long)io.evictions,
           (unsigned long long)io.cached_bytes);

    /* 3. four threads on one lazy texture with a small cache */
    pthread_t th[4];
    job jobs[4];
    for (int i = 0; i < 4; i++) {
        jobs[i] = (job){lazy, eager, 100 + (uint64_t)i, 0};
        pthread_create(&th[i], NULL, trace_many, &jobs[i]);
    }
    for (int i = 0; i < 4; i++) {
        pthread_join(th[i], NULL);
        CHECK(jobs[i].mismatches == 0);
    }
    vxt_texture_free(lazy);

    /* 4. a damaged chunk: the query falls back to a coarser level, and the
     * texture's status names the chunk */
    unsigned char *bad = malloc(n);
    memcpy(bad, buf, n);
    size_t victim = 0;
    for (size_t i = 0; i < vxt_texture_chunk_count(eager); i++) {
        vxt_chunk_info c;
        vxt_texture_chunk(eager, i, &c);
        if (c.level == 0 && c.face == 4 && c.j0 == 4 && c.k0 == 4) {
            victim = i;
            bad[c.offset + 40] ^= 0x20;
        }
    }
    oo.cache_bytes = 0;
    CHECK_RC(vxt_open_memory(bad, n, &oo, &lazy, NULL), VXT_OK);
    double o[3] = {0.375, 0.375, -0.5}, d[3] = {0, 0, 1};
    vxt_hit h;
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

    /* 5. a mapped file */
    const char *path = VXT_BINARY_DIR "/lazy-test.vxt";
    CHECK_RC(vxt_write_file(baked, path, NULL), VXT_OK);
    CHECK_RC(vxt_open_file(path, &oo, &lazy, NULL), VXT_OK);
    rng = 5;
    mism = 0;
    for (int i = 0; i < 500; i++) {
        double o2[3], d2[3];
        face4_ray(&rng, o2, d2);
        if (vxt_trace(lazy, o2, d2, NULL) != vxt_trace(eager, o2, d2, NULL)) mism++;
    }
    CHECK(mism == 0);
    vxt_texture_io_stats(lazy, &io);
    CHECK(io.bytes_read > open_bytes && io.bytes_read <= open_bytes + face4_bytes);
    vxt_texture_free(lazy);
    remove(path);
    /* a missing file and a bad header are refused at open, as without lazy */
    CHECK_RC(vxt_open_file(VXT_BINARY_DIR "/no-such.vxt", &oo, &lazy, NULL), VXT_ERR_IO);
    ((unsigned char *)buf)[20] ^= 1;
    CHECK_RC(vxt_open_memory(buf, n, &oo, &lazy, NULL), VXT_ERR_CRC);

    free(buf);
    vxt_texture_free(eager);
    vxt_texture_free(baked);
    vxt_scene_free(s);
    return test_report("test_lazy");
}
