/* The incremental decoder: every vector fed byte by byte and in random
 * splits; after each chunk every answer is valid and the error against the
 * whole-file texture never grows; the full feed equals the whole-file open;
 * damaged and short inputs are refused with the whole-file reader's codes. */
#include "testutil.h"

#include <dirent.h>
#include <pthread.h>

#define NRAYS 400

static unsigned char *slurp(const char *path, size_t *n) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *p = malloc(len > 0 ? (size_t)len : 1);
    *n = fread(p, 1, (size_t)len, f);
    fclose(f);
    return p;
}

typedef struct probe {
    double o[NRAYS][3], d[NRAYS][3], T[NRAYS];
} probe;

/* World-space rays through the box of t, and the whole-file texture's answers. */
static void make_probe(const vxt_texture *t, probe *p) {
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    uint64_t rng = 99;
    for (int i = 0; i < NRAYS; i++) {
        double o[3], d[3];
        vxt_random_line(&rng, in.box_min, in.box_max, o, d);
        for (int r = 0; r < 3; r++) {
            const double *m = in.object_to_world;
            p->o[i][r] = m[4 * r] * o[0] + m[4 * r + 1] * o[1] + m[4 * r + 2] * o[2] + m[4 * r + 3];
            p->d[i][r] = m[4 * r] * d[0] + m[4 * r + 1] * d[1] + m[4 * r + 2] * d[2];
        }
        p->T[i] = exp(-vxt_trace(t, p->o[i], p->d[i], NULL));
    }
}

/* RMS transmittance error of a partial texture against the final answers;
 * counts invalid answers into *bad and level-0 answers into *fine. */
static double probe_error(const vxt_texture *t, const probe *p, int *bad, int *fine) {
    double se = 0;
    *fine = 0;
    for (int i = 0; i < NRAYS; i++) {
        vxt_hit h = {.struct_size = sizeof h};
        double tau = vxt_trace(t, p->o[i], p->d[i], &h);
        int nodata = (h.flags & VXT_HIT_NODATA) != 0;
        if (!(tau >= 0) || !isfinite(tau) || (nodata && tau != 0) || (!nodata && !(h.level >= 0))) (*bad)++;
        if (!nodata && h.level == 0 && !(h.flags & VXT_HIT_COARSER)) (*fine)++;
        double e = exp(-tau) - p->T[i];
        se += e * e;
    }
    return sqrt(se / NRAYS);
}

static int same_texture(const vxt_texture *a, const vxt_texture *b, const probe *p) {
    vxt_info ia = {.struct_size = sizeof ia}, ib = {.struct_size = sizeof ib};
    vxt_texture_info(a, &ia);
    vxt_texture_info(b, &ib);
    if (ia.level_count != ib.level_count || ia.all_levels_value_count != ib.all_levels_value_count) return 0;
    for (int l = 0; l < ia.level_count; l++) {
        vxt_level_info la = {.struct_size = sizeof la};
        vxt_texture_level(a, l, &la);
        for (int f = 0; f < 6; f++)
            for (uint32_t k = 0; k < la.grid[f][1]; k++)
                for (uint32_t j = 0; j < la.grid[f][0]; j++)
                    for (uint32_t s = 0; s < la.angles[0] * la.angles[1]; s++) {
                        float x = vxt_sample_at(a, l, f, j, k, s % la.angles[0], s / la.angles[0]);
                        float y = vxt_sample_at(b, l, f, j, k, s % la.angles[0], s / la.angles[0]);
                        if (memcmp(&x, &y, sizeof x)) return 0;
                    }
    }
    for (int i = 0; i < NRAYS; i++)
        if (vxt_trace(a, p->o[i], p->d[i], NULL) != vxt_trace(b, p->o[i], p->d[i], NULL)) return 0;
    return 1;
}

/* Feed in pieces given by `next_piece`; check after every chunk. */
/* Random splittings of each vector: 20, or 4 in sanitizer builds (VXT_SANITIZED),
 * where each costs ten times as much; and the finest feeding, byte by byte, or
 * in sanitizer builds pieces of 1 to 16 bytes (every structure still arrives
 * split, with an eighth of the calls). */
#ifdef VXT_SANITIZED
#define SPLIT_SEEDS     4
#define TINY_PIECE(rng) (1 + (size_t)(test_uniform(rng) * 16))
#define DAMAGE_STRIDE   61 /* bit flips fed to the stream: every byte of the first 384, then every 61st */
#else
#define SPLIT_SEEDS     20
#define TINY_PIECE(rng) ((void)(rng), (size_t)1)
#define DAMAGE_STRIDE   7
#endif

static void feed_checked(const unsigned char *buf, size_t n, const vxt_texture *whole, const probe *p,
                         uint64_t seed, const char *name) {
    vxt_stream *s;
    CHECK_RC(vxt_stream_create(NULL, &s, NULL), VXT_OK);
    size_t at = 0, last_chunks = 0;
    double last_err = INFINITY;
    int last_fine = -1, grew = 0, grew_much = 0, bad = 0, fewer = 0, checks = 0, last_level = -1,
        level_worse = 0;
    double level_err = INFINITY, worst_growth = 0;
    uint64_t rng = seed;
    while (at < n) {
        size_t piece = seed ? 1 + (size_t)(test_uniform(&rng) * 700) : TINY_PIECE(&rng);
        if (piece > n - at) piece = n - at;
        vxt_diag d;
        vxt_result r = vxt_stream_feed(s, buf + at, piece, &d);
        if (r != VXT_OK) {
            fprintf(stderr, "%s: feed at %zu: %s\n", name, at, d.message);
            CHECK(0);
            break;
        }
        at += piece;
        vxt_stream_status st = {.struct_size = sizeof st};
        vxt_stream_get_status(s, &st);
        const vxt_texture *t = vxt_stream_texture(s);
        CHECK(st.bytes_fed == at && (t != NULL) == (st.have_texture != 0));
        if (t && (st.chunks_done != last_chunks || checks == 0)) {
            int fine = 0;
            double e = probe_error(t, p, &bad, &fine);
            /* A finer level is not closer to the final answer on every ray, so a tile
             * that moves some rays up a level can raise the RMS slightly; a level
             * as a whole must lower it. */
            if (e > last_err) {
                grew++;
                if (e > last_err * 1.01 + 1e-9) grew_much++;
            }
            if (st.finest_complete != last_level) {
                if (!(e < level_err || (e == 0 && level_err == 0))) level_worse++;
                level_err = e;
                last_level = st.finest_complete;
            }
            if (e > last_err) worst_growth = fmax(worst_growth, e - last_err);
            if (fine < last_fine) fewer++;
            last_err = e;
            last_fine = fine;
            last_chunks = st.chunks_done;
            checks++;
        }
    }
    vxt_stream_status st = {.struct_size = sizeof st};
    vxt_stream_get_status(s, &st);
    CHECK_RC(vxt_stream_finish(s, NULL), VXT_OK);
    CHECK(st.done && st.finest_complete == 0 && st.chunks_done == st.chunk_count && st.file_size == n);
    CHECK(bad == 0);
    CHECK(grew_much == 0);
    CHECK(level_worse == 0);
    CHECK(fewer == 0);
    CHECK(last_err == 0);
    const vxt_texture *t = vxt_stream_texture(s);
    CHECK(t && same_texture(t, whole, p));
    if (bad || grew || fewer || !seed)
        printf("%s: %s, %d checkpoints, invalid %d, RMS error grew %d times (by at most %.2g), fewer level-0 "
               "answers %d times\n",
               name, seed ? "random splits" : "byte by byte", checks, bad, grew, worst_growth, fewer);
    vxt_stream_free(s);
}

/* Feeding stops short at every chunk boundary: finish says truncated, the
 * texture still answers, and vxt_stream_take hands it over. */
static void truncations(const unsigned char *buf, size_t n, const vxt_texture *whole, const probe *p) {
    size_t nc = vxt_texture_chunk_count(whole);
    for (size_t i = 0; i <= nc; i++) {
        vxt_chunk_info c = {.struct_size = sizeof c};
        size_t cut;
        if (i < nc) {
            vxt_texture_chunk(whole, i, &c);
            cut = (size_t)c.offset + 5; /* inside the chunk's leader */
        } else {
            cut = n - 1;
        }
        vxt_stream *s;
        vxt_stream_create(NULL, &s, NULL);
        CHECK_RC(vxt_stream_feed(s, buf, cut, NULL), VXT_OK);
        vxt_diag d;
        CHECK_RC(vxt_stream_finish(s, &d), VXT_ERR_TRUNCATED);
        CHECK(strstr(d.message, "input ended") != NULL);
        CHECK_RC(vxt_stream_feed(s, buf + cut, 1, NULL), VXT_ERR_TRUNCATED); /* sticky */
        vxt_stream_status st = {.struct_size = sizeof st};
        vxt_stream_get_status(s, &st);
        /* chunk_count counts a file's depth-profile chunks too (they come last) */
        CHECK(st.chunk_count >= nc && st.chunks_done == (i < nc ? i : st.chunk_count - 1) && !st.done);
        vxt_texture *t = vxt_stream_take(s);
        CHECK(t != NULL && vxt_stream_texture(s) == NULL);
        int bad = 0, fine;
        probe_error(t, p, &bad, &fine);
        CHECK(bad == 0);
        void *out;
        size_t on;
        CHECK_RC(vxt_write_memory(t, &out, &on, NULL), VXT_ERR_INVALID_ARG); /* incomplete: not rewritable */
        vxt_texture_free(t);
        vxt_stream_free(s);
    }
}

/* Damaged input: the stream refuses it (while feeding or at the end) with
 * the code the whole-file reader gives. */
static void damaged(const unsigned char *buf, size_t n, const char *name) {
    unsigned char *b = malloc(n + 1);
    long flips = 0, refused = 0, same_code = 0;
    for (size_t i = 0; i < n; i += (n > 4000 && i >= 384 ? DAMAGE_STRIDE : 1))
        for (int bit = 0; bit < 8; bit += 3) {
            memcpy(b, buf, n);
            b[i] ^= (unsigned char)(1u << bit);
            vxt_texture *w = NULL;
            vxt_result rw = vxt_open_memory(b, n, NULL, &w, NULL);
            vxt_texture_free(w);
            vxt_stream *s;
            vxt_stream_create(NULL, &s, NULL);
            vxt_result r = vxt_stream_feed(s, b, n, NULL);
            if (r == VXT_OK) r = vxt_stream_finish(s, NULL);
            vxt_stream_free(s);
            flips++;
            refused += r != VXT_OK;
            /* the whole-file reader sees the file size first; the stream, the header's own claim */
            same_code += r == rw || (r == VXT_ERR_TRUNCATED || rw == VXT_ERR_TRUNCATED) ||
                         (r == VXT_ERR_CORRUPT && rw == VXT_ERR_CORRUPT);
        }
    CHECK(refused == flips);
    CHECK(same_code == flips);
    printf("%s: %ld bit flips fed to the stream, %ld refused, %ld with the whole-file reader's code\n", name,
           flips, refused, same_code);
    /* bytes after the end */
    memcpy(b, buf, n);
    b[n] = 0;
    vxt_stream *s;
    vxt_stream_create(NULL, &s, NULL);
    vxt_diag d;
    CHECK_RC(vxt_stream_feed(s, b, n + 1, &d), VXT_ERR_CORRUPT);
    CHECK(strstr(d.message, "after the end") != NULL);
    vxt_stream_free(s);
    free(b);
}

typedef struct feeder {
    const unsigned char *buf;
    size_t n;
    vxt_stream *s;
} feeder;

static void *feed_thread(void *arg) {
    feeder *f = arg;
    for (size_t at = 0; at < f->n; at += 97)
        vxt_stream_feed(f->s, f->buf + at, f->n - at < 97 ? f->n - at : 97, NULL);
    return NULL;
}

/* One thread feeds while this one queries: answers stay valid (run under
 * ThreadSanitizer in CI). */
static void concurrent(const unsigned char *buf, size_t n, const probe *p) {
    vxt_stream *s;
    vxt_stream_create(NULL, &s, NULL);
    /* the header, blocks and index first, so the texture exists */
    vxt_texture *w = NULL;
    vxt_open_memory(buf, n, NULL, &w, NULL);
    vxt_chunk_info c0 = {.struct_size = sizeof c0};
    vxt_texture_chunk(w, 0, &c0);
    vxt_texture_free(w);
    vxt_stream_feed(s, buf, (size_t)c0.offset, NULL);
    const vxt_texture *t = vxt_stream_texture(s);
    CHECK(t != NULL);
    feeder f = {buf + c0.offset, n - (size_t)c0.offset, s};
    pthread_t th;
    pthread_create(&th, NULL, feed_thread, &f);
    int bad = 0, fine;
    for (int round = 0; round < 20 && t; round++)
        probe_error(t, p, &bad, &fine);
    pthread_join(th, NULL);
    CHECK(bad == 0);
    CHECK_RC(vxt_stream_finish(s, NULL), VXT_OK);
    vxt_stream_free(s);
}

int main(void) {
    const char *dir = VXT_SOURCE_DIR "/format-spec/vectors";
    DIR *dp = opendir(dir);
    CHECK(dp != NULL);
    if (!dp) return test_report("test_stream");
    struct dirent *e;
    int good = 0;
    static probe p;
    while ((e = readdir(dp))) {
        size_t l = strlen(e->d_name);
        if (l < 5 || strcmp(e->d_name + l - 4, ".vxt")) continue;
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        size_t n;
        unsigned char *buf = slurp(path, &n);
        CHECK(buf != NULL);
        if (!buf) continue;
        vxt_texture *whole = NULL;
        vxt_result rw = vxt_open_memory(buf, n, NULL, &whole, NULL);
        if (!strncmp(e->d_name, "bad-", 4)) { /* refused by the stream too, with the same code */
            vxt_stream *s;
            vxt_stream_create(NULL, &s, NULL);
            vxt_result r = vxt_stream_feed(s, buf, n, NULL);
            if (r == VXT_OK) r = vxt_stream_finish(s, NULL);
            CHECK(rw != VXT_OK && r == rw);
            printf("%s: refused by the stream: %s\n", e->d_name, vxt_strerror(r));
            vxt_stream_free(s);
            free(buf);
            continue;
        }
        CHECK(rw == VXT_OK);
        if (!whole) {
            free(buf);
            continue;
        }
        good++;
        make_probe(whole, &p);
        feed_checked(buf, n, whole, &p, 0, e->d_name);
        for (uint64_t seed = 1; seed <= SPLIT_SEEDS; seed++)
            feed_checked(buf, n, whole, &p, seed, e->d_name);
        truncations(buf, n, whole, &p);
        damaged(buf, n, e->d_name);
        concurrent(buf, n, &p);
        vxt_texture_free(whole);
        free(buf);
    }
    closedir(dp);
    CHECK(good >= 4);
    { /* a larger pyramid: 16 cells, 17 directions, 4 levels, many tiles; flat and quadtree */
        vxt_scene *sc = test_cloud_scene();
        for (int qt = 0; qt < 2; qt++) {
            vxt_texture *t =
                test_bake_tiled(sc, 16, 17, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 0, VXT_LAYOUT_NODES, 4);
            if (qt) vxt_texture_set_error_budget(t, VXT_ERROR_TRANSMITTANCE, 0.005);
            void *buf;
            size_t n;
            CHECK_RC(vxt_write_memory(t, &buf, &n, NULL), VXT_OK);
            vxt_texture *whole = NULL;
            CHECK_RC(vxt_open_memory(buf, n, NULL, &whole, NULL), VXT_OK);
            vxt_info in = {.struct_size = sizeof in};
            vxt_texture_info(whole, &in);
            CHECK(in.level_count == 4);
            make_probe(whole, &p);
            for (uint64_t seed = 0; seed < 3; seed++)
                feed_checked(buf, n, whole, &p, seed * 1000,
                             qt ? "cloud 16/17 quadtree" : "cloud 16/17 flat");
            vxt_texture_free(whole);
            vxt_texture_free(t);
            free(buf);
        }
        vxt_scene_free(sc);
    }
    /* argument errors */
    vxt_stream *s;
    CHECK_RC(vxt_stream_create(NULL, NULL, NULL), VXT_ERR_INVALID_ARG);
    vxt_stream_create(NULL, &s, NULL);
    CHECK_RC(vxt_stream_feed(s, NULL, 3, NULL), VXT_ERR_INVALID_ARG);
    CHECK_RC(vxt_stream_finish(s, NULL), VXT_ERR_TRUNCATED);
    vxt_stream_free(s);
    vxt_stream_free(NULL);
    vxt_stream_destroy(NULL); /* the 0.1 name */
    return test_report("test_stream");
}
