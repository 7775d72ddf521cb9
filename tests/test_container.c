/* Container round trips: memory, file and callback readers decode exactly
 * what was baked; lookups at stored samples reproduce the stored values;
 * metadata and transforms survive; writes are atomic. */
#include "testutil.h"

#include <dirent.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

static int same_samples(const vxt_texture *a, const vxt_texture *b) {
    vxt_info ia = {.struct_size = sizeof ia}, ib = {.struct_size = sizeof ib};
    vxt_texture_info(a, &ia);
    vxt_texture_info(b, &ib);
    if (ia.value_count != ib.value_count || ia.angles[0] != ib.angles[0]) return 0;
    for (int f = 0; f < 6; f++)
        for (uint32_t k = 0; k < ia.faces[f].grid[1]; k++)
            for (uint32_t j = 0; j < ia.faces[f].grid[0]; j++)
                for (uint32_t bb = 0; bb < ia.angles[1]; bb++)
                    for (uint32_t aa = 0; aa < ia.angles[0]; aa++)
                        if (vxt_sample(a, f, j, k, aa, bb) != vxt_sample(b, f, j, k, aa, bb)) return 0;
    return 1;
}

typedef struct cb_src {
    const unsigned char *p;
    size_t n;
    int calls;
} cb_src;

static size_t cb_read(void *u, uint64_t off, void *dst, size_t size) {
    cb_src *s = u;
    s->calls++;
    if (off > s->n) return 0;
    if (size > s->n - off) size = s->n - (size_t)off;
    memcpy(dst, s->p + off, size);
    return size;
}

static void test_round_trip(vxt_param p, vxt_sample_type ty) {
    vxt_scene *s = test_cloud_scene();
    vxt_texture *t = test_bake(s, 9, 6, p, ty, 2); /* 9 cells over tiles of 4: ragged tiles */
    CHECK_RC(vxt_texture_set_meta(t, "user:note", "h\xc3\xa9llo"), VXT_OK);
    CHECK_RC(vxt_texture_set_meta(t, "a", "first"), VXT_OK);
    void *mem;
    size_t n;
    CHECK_RC(vxt_write_memory(t, &mem, &n, NULL), VXT_OK);
    vxt_texture *m = NULL, *c = NULL, *f = NULL;
    vxt_diag d;
    CHECK_RC(vxt_open_memory(mem, n, NULL, &m, &d), VXT_OK);
    cb_src cs = {mem, n, 0};
    CHECK_RC(vxt_open_callbacks(cb_read, &cs, n, NULL, &c, &d), VXT_OK);
    CHECK(cs.calls > 3);
    char path[256];
    snprintf(path, sizeof path, "%s/rt-%d-%d.vxt", VXT_BINARY_DIR, (int)p, (int)ty);
    CHECK_RC(vxt_write_file(t, path, &d), VXT_OK);
    CHECK_RC(vxt_open_file(path, NULL, &f, &d), VXT_OK);
    struct stat st;
    CHECK(stat(path, &st) == 0 && (size_t)st.st_size == n);
    if (m && c && f) {
        CHECK(same_samples(t, m) && same_samples(t, c) && same_samples(t, f));
        CHECK(!strcmp(vxt_texture_meta(m, "user:note"), "h\xc3\xa9llo"));
        CHECK(!strcmp(vxt_texture_meta(m, "vxt:bake.cells"), "9"));
        CHECK(vxt_texture_meta(m, "missing") == NULL);
        const char *k0, *v0;
        vxt_texture_meta_at(m, 0, &k0, &v0);
        CHECK(!strcmp(k0, "a") && !strcmp(v0, "first")); /* sorted */
        vxt_info in = {.struct_size = sizeof in};
        vxt_texture_info(m, &in);
        CHECK(in.param == p && in.type == ty && in.format_major == 1 && in.tile_cells == 4);
        /* the chunk index as read: canonical order, contiguous, covering every sample */
        size_t nc = vxt_texture_chunk_count(m);
        uint64_t covered = 0, next = 0;
        int ordered = nc > 6;
        for (size_t i = 0; i < nc; i++) {
            vxt_chunk_info ci = {.struct_size = sizeof ci};
            CHECK(vxt_texture_chunk(m, i, &ci) == VXT_OK);
            if (i && ci.offset != next) ordered = 0;
            next = ci.offset + 32 + ci.stored_size;
            covered += (uint64_t)ci.nj * ci.nk;
            if (ci.codec != 1 || ci.face > 5) ordered = 0;
        }
        uint64_t samples = 0;
        CHECK(in.level_count >= 2); /* the default pyramid */
        for (int l = 0; l < in.level_count; l++) {
            vxt_level_info li = {.struct_size = sizeof li};
            CHECK(vxt_texture_level(m, l, &li) == VXT_OK);
            for (int fc = 0; fc < 6; fc++)
                samples += (uint64_t)li.grid[fc][0] * li.grid[fc][1];
        }
        CHECK(ordered && covered == samples && next == n);
        vxt_chunk_info none = {.struct_size = sizeof none};
        CHECK(vxt_texture_chunk(m, nc, &none) == VXT_ERR_INVALID_ARG);
        CHECK(vxt_texture_chunk_count(t) == 0); /* baked, not read */
        /* lookups at stored sample points give the stored value exactly */
        int exact = 1, checked = 0;
        uint64_t rng = 5;
        for (int i = 0; i < 2000; i++) {
            int face = (int)(test_uniform(&rng) * 6);
            const vxt_face_info *F = &in.faces[face];
            uint32_t j = (uint32_t)(test_uniform(&rng) * F->grid[0]);
            uint32_t k = (uint32_t)(test_uniform(&rng) * F->grid[1]);
            uint32_t a = (uint32_t)(test_uniform(&rng) * in.angles[0]);
            uint32_t b = (uint32_t)(test_uniform(&rng) * in.angles[1]);
            double uv[2];
            vxt_sample_position(m, face, j, k, uv);
            double u = uv[0], v = uv[1];
            double dl[3];
            vxt_sample_direction(m, a, b, dl);
            float want = vxt_sample(m, face, j, k, a, b);
            float got = vxt_lookup_dir(m, face, u, v, dl);
            if (fabsf(got - want) > 1e-6f * (1 + want)) exact = 0;
            if (p == VXT_PARAM_PAPER) { /* the paper's own angle entry point */
                double al = -M_PI / 2 + a * M_PI / (in.angles[0] - 1),
                       be = -M_PI / 2 + b * M_PI / (in.angles[1] - 1);
                float g2 = vxt_lookup(m, face, u, v, al, be);
                if (fabsf(g2 - want) > 1e-6f * (1 + want)) exact = 0;
            }
            checked++;
        }
        CHECK(exact && checked == 2000);
    }
    vxt_texture_free(m);
    vxt_texture_free(c);
    vxt_texture_free(f);
    vxt_texture_free(t);
    free(mem);
    unlink(path);
    vxt_scene_free(s);
}

static void test_half_precision(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_texture *t32 = test_bake(s, 5, 5, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 1);
    vxt_texture *t16 = test_bake(s, 5, 5, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F16, 1);
    double worst = 0;
    for (int f = 0; f < 6; f++)
        for (uint32_t j = 0; j < 5; j++)
            for (uint32_t a = 0; a < 5; a++) {
                double x = vxt_sample(t32, f, j, 2, a, 3), y = vxt_sample(t16, f, j, 2, a, 3);
                double e = fabs(x - y) / (x + 1e-4);
                worst = e > worst ? e : worst;
            }
    CHECK(worst < 1.0 / 1024); /* binary16 has 11 significant bits */
    void *m16, *m32;
    size_t n16, n32;
    vxt_write_memory(t16, &m16, &n16, NULL);
    vxt_write_memory(t32, &m32, &n32, NULL);
    CHECK(n16 < n32);
    free(m16);
    free(m32);
    vxt_texture_free(t32);
    vxt_texture_free(t16);
    vxt_scene_free(s);
}

static void test_transform(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_texture *t = test_bake(s, 8, 9, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 2);
    /* rotate 90 degrees about z, scale 2, translate (5, -1, 3) */
    double m[12] = {0, -2, 0, 5, 2, 0, 0, -1, 0, 0, 2, 3};
    CHECK_RC(vxt_texture_set_transform(t, m), VXT_OK);
    void *mem;
    size_t n;
    vxt_write_memory(t, &mem, &n, NULL);
    vxt_texture *r = NULL;
    CHECK_RC(vxt_open_memory(mem, n, NULL, &r, NULL), VXT_OK);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(r, &in);
    CHECK(in.has_transform == 1);
    /* the object-space ray o + t d appears in the world as M o + t M d */
    double o[3] = {-1, 0.4, 0.55}, d[3] = {1, 0.1, -0.05};
    double wo[3], wd[3];
    for (int i = 0; i < 3; i++) {
        wo[i] = m[4 * i] * o[0] + m[4 * i + 1] * o[1] + m[4 * i + 2] * o[2] + m[4 * i + 3];
        wd[i] = m[4 * i] * d[0] + m[4 * i + 1] * d[1] + m[4 * i + 2] * d[2];
    }
    double identity[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    vxt_texture *plain = test_bake(s, 8, 9, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 2);
    double a = vxt_trace(plain, o, d, NULL), b = vxt_trace(r, wo, wd, NULL);
    CHECK(a > 0.1);
    CHECK_NEAR(a, b, 1e-9);
    double sing[12] = {1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0};
    CHECK_RC(vxt_texture_set_transform(r, sing), VXT_ERR_INVALID_ARG);
    CHECK_RC(vxt_texture_set_transform(r, identity), VXT_OK);
    vxt_texture_info(r, &in);
    CHECK(in.has_transform == 0);
    free(mem);
    vxt_texture_free(plain);
    vxt_texture_free(r);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

static void test_atomic_write(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_texture *t = test_bake(s, 3, 3, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 1);
    vxt_diag d;
    /* a directory that does not exist: clear error, nothing created */
    CHECK_RC(vxt_write_file(t, "/nonexistent-dir/x.vxt", &d), VXT_ERR_IO);
    CHECK(strstr(d.message, "/nonexistent-dir/x.vxt") != NULL);
    /* an existing file is replaced whole, never left half-written */
    char path[256];
    snprintf(path, sizeof path, "%s/atomic.vxt", VXT_BINARY_DIR);
    FILE *f = fopen(path, "wb");
    fputs("old contents", f);
    fclose(f);
    CHECK_RC(vxt_write_file(t, path, &d), VXT_OK);
    vxt_texture *r = NULL;
    CHECK_RC(vxt_open_file(path, NULL, &r, &d), VXT_OK);
    vxt_texture_free(r);
    /* a sink that fails half way: vxt_write reports it */
    unlink(path);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* A disk that fills up: the file-size limit makes write() fail with EFBIG
 * part way through, as ENOSPC would.  In a child, so the limit stays there. */
static void test_disk_full(void) {
    char path[256];
    snprintf(path, sizeof path, "%s/full.vxt", VXT_BINARY_DIR);
    FILE *f = fopen(path, "wb");
    fputs("precious old contents", f);
    fclose(f);
    /* A full disk is a file-size limit on this process for the write alone
     * (the soft limit, raised back after).  No fork: the test binaries carry
     * OpenVDB's logging thread pool from startup, and a child forked while one
     * of its threads held the sanitizer allocator's lock hung in malloc. */
    vxt_scene *s = test_cloud_scene();
    vxt_texture *t = test_bake(s, 8, 9, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 1);
    void (*old_handler)(int) = signal(SIGXFSZ, SIG_IGN);
    struct rlimit saved, rl;
    CHECK(getrlimit(RLIMIT_FSIZE, &saved) == 0);
    rl = saved;
    rl.rlim_cur = 4096;
    CHECK(setrlimit(RLIMIT_FSIZE, &rl) == 0);
    vxt_diag d;
    vxt_result r = vxt_write_file(t, path, &d);
    CHECK(setrlimit(RLIMIT_FSIZE, &saved) == 0);
    signal(SIGXFSZ, old_handler);
    CHECK(r == VXT_ERR_IO && strstr(d.message, "full.vxt") != NULL);
    vxt_texture_free(t);
    vxt_scene_free(s);
    /* the old file is untouched and no temporary is left beside it */
    f = fopen(path, "rb");
    char buf[64] = {0};
    CHECK(f && fgets(buf, sizeof buf, f) && !strcmp(buf, "precious old contents"));
    if (f) fclose(f);
    DIR *dir = opendir(VXT_BINARY_DIR);
    struct dirent *e;
    int leftovers = 0;
    while (dir && (e = readdir(dir)))
        if (!strncmp(e->d_name, "full.vxt.tmp", 12)) leftovers++;
    if (dir) closedir(dir);
    CHECK(leftovers == 0);
    unlink(path);
}

static int failing_sink(void *u, const void *data, size_t n) {
    (void)data;
    size_t *budget = u;
    if (n > *budget) return -1;
    *budget -= n;
    return 0;
}

static void test_failing_sink(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_texture *t = test_bake(s, 8, 5, VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32, 1);
    size_t budget = 1000;
    vxt_diag d;
    CHECK_RC(vxt_write(t, failing_sink, &budget, &d), VXT_ERR_IO);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

static void test_paper_size_example(void) {
    /* The paper's accounting: 1000^3 volume, one cell per voxel, 30 degree
     * angles: 6e6 cells x 25 interior values = 150e6 values.  With tangent
     * rows stored (n = 7 samples a side) we store 49 per cell. */
    uint64_t cells = 6ull * 1000 * 1000, interior = 5 * 5, stored = 7 * 7;
    CHECK(cells * interior == 150000000ull);
    /* check the library's own accounting on a small box of the same shape */
    vxt_scene *s = test_cloud_scene();
    vxt_texture *t = test_bake_layout(s, 10, 7, VXT_PARAM_PAPER, VXT_SAMPLE_F32, 2, VXT_LAYOUT_CENTRES);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    CHECK(in.value_count == 6ull * 10 * 10 * stored);
    double d[3];
    vxt_sample_direction(t, 4, 3, d); /* alpha = +30 */
    CHECK_NEAR(atan2(d[0], d[2]), M_PI / 6, 1e-12);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

/* The header's NULL convention: destructors ignore NULL, fallible calls say
 * VXT_ERR_INVALID_ARG, getters give zeros. */
static void test_null_handles(void) {
    vxt_texture_free(NULL);
    vxt_scene_free(NULL);
    vxt_volume_free(NULL);
    vxt_stream_free(NULL);
    double m[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}, lo[3] = {1, 1, 1}, hi[3] = {2, 2, 2};
    CHECK_RC(vxt_texture_set_meta(NULL, "k", "v"), VXT_ERR_INVALID_ARG);
    CHECK_RC(vxt_texture_set_interp(NULL, VXT_INTERP_CUBIC), VXT_ERR_INVALID_ARG);
    CHECK_RC(vxt_texture_set_transform(NULL, m), VXT_ERR_INVALID_ARG);
    CHECK_RC(vxt_texture_set_error_budget(NULL, VXT_ERROR_TAU, 0.1), VXT_ERR_INVALID_ARG);
    CHECK_RC(vxt_texture_build_levels(NULL, 0, NULL), VXT_ERR_INVALID_ARG);
    CHECK_RC(vxt_write_file(NULL, "x.vxt", NULL), VXT_ERR_INVALID_ARG);
    CHECK_RC(vxt_scene_set_box(NULL, lo, hi), VXT_ERR_INVALID_ARG);
    CHECK(vxt_texture_meta(NULL, "k") == NULL);
    CHECK(vxt_texture_meta_count(NULL) == 0);
    const char *k = "x", *v = "y";
    vxt_texture_meta_at(NULL, 0, &k, &v);
    CHECK(k == NULL && v == NULL);
    vxt_info info = {.struct_size = sizeof info};
    memset(&info, 0xff, sizeof info);
    info.struct_size = sizeof info;
    CHECK(vxt_texture_info(NULL, &info) == VXT_ERR_INVALID_ARG);
    CHECK(info.level_count == 0 && info.value_count == 0);
    vxt_level_info li = {.struct_size = sizeof li};
    CHECK(vxt_texture_level(NULL, 0, &li) == VXT_ERR_INVALID_ARG);
    CHECK(vxt_texture_chunk_count(NULL) == 0);
    vxt_chunk_info ci = {.struct_size = sizeof ci};
    CHECK(vxt_texture_chunk(NULL, 0, &ci) == VXT_ERR_INVALID_ARG);
    vxt_scene_box(NULL, lo, hi);
    CHECK(lo[0] == 0 && hi[2] == 0);
    uint32_t dims[3] = {7, 7, 7};
    vxt_volume_grid(NULL, dims, NULL, NULL);
    CHECK(dims[0] == 0 && dims[2] == 0);
    CHECK(vxt_volume_bounds(NULL, lo, hi) == 0);
    CHECK(vxt_volume_max_density(NULL) == 0);
    CHECK(vxt_stream_texture(NULL) == NULL && vxt_stream_take(NULL) == NULL);
    vxt_io_stats io = {.struct_size = sizeof io};
    vxt_texture_io_stats(NULL, &io);
    CHECK(io.bytes_read == 0);
    CHECK_RC(vxt_texture_status(NULL, NULL), VXT_ERR_INVALID_ARG);
}

/* The run-time version: the library's own numbers, and files it writes within
 * the container version it names. */
static void test_version(void) {
    int ma = -1, mi = -1, pa = -1, fma = -1, fmi = -1;
    const char *s = vxt_version(&ma, &mi, &pa, &fma, &fmi);
    char want[32];
    snprintf(want, sizeof want, "%d.%d.%d", ma, mi, pa);
    CHECK(s && !strcmp(s, want) && !strcmp(s, VXT_VERSION_STRING));
    CHECK(ma == VXT_VERSION_MAJOR && mi == VXT_VERSION_MINOR && pa == VXT_VERSION_PATCH);
    CHECK(fma == VXT_FORMAT_MAJOR && fmi == VXT_FORMAT_MINOR && fmi >= 9);
    CHECK(vxt_version(NULL, NULL, NULL, NULL, NULL) == s);
    vxt_scene *sc = test_cloud_scene();
    vxt_bake_options o;
    test_options(&o, VXT_PARAM_PAIRS, 3, 0, 0);
    o.light_dir[0] = 0.3, o.light_dir[1] = 0.9, o.light_dir[2] = 0.3;
    o.radiance = 1; /* with emission, the newest feature: the file's minor is the library's */
    vxt_source glow;
    vxt_source_from_scene(sc, &glow);
    o.emission = &glow;
    vxt_texture *t = test_bake_with(sc, &o);
    void *mem = NULL;
    size_t n = 0;
    CHECK_RC(vxt_write_memory(t, &mem, &n, NULL), VXT_OK);
    vxt_texture *r = NULL;
    CHECK_RC(vxt_open_memory(mem, n, NULL, &r, NULL), VXT_OK);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(r, &in);
    CHECK(in.format_major == fma && in.format_minor == fmi);
    vxt_texture_free(r);
    vxt_texture_free(t);
    free(mem);
    vxt_scene_free(sc);
}

int main(int argc, char **argv) {
    TEST_CASE("round_trip_hemioct_f32", test_round_trip(VXT_PARAM_HEMIOCT, VXT_SAMPLE_F32));
    TEST_CASE("round_trip_paper_f32", test_round_trip(VXT_PARAM_PAPER, VXT_SAMPLE_F32));
    TEST_CASE("round_trip_hemioct_f16", test_round_trip(VXT_PARAM_HEMIOCT, VXT_SAMPLE_F16));
    TEST_CASE("half_precision", test_half_precision());
    TEST_CASE("transform", test_transform());
    TEST_CASE("atomic_write", test_atomic_write());
    TEST_CASE("failing_sink", test_failing_sink());
    TEST_CASE("disk_full", test_disk_full());
    TEST_CASE("paper_size_example", test_paper_size_example());
    TEST_CASE("null_handles", test_null_handles());
    TEST_CASE("version", test_version());
    return test_report("test_container");
}
