/* Bakes in parts: for the demo cloud, a noise cloud and the Disney cloud
 * (../shared/data), both table kinds, flat and coded within an error budget,
 * N = 1, 2, 7 and 64 parts written to files, read back and merged give the
 * bytes vxt_bake writes; the split is balanced; hostile parts (truncated,
 * flipped, of another bake, repeated, missing, a forged range) are refused;
 * with depth profiles too (part file version 2), a forged knot refused. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <unistd.h>
#include <zlib.h>

static const char *WDAS = TEST_WDAS;

typedef struct source_case {
    const char *name;
    vxt_scene *scene;
    vxt_volume *volume;
    vxt_source src;
} source_case;

static void source_demo(source_case *c) {
    memset(c, 0, sizeof *c);
    c->name = "demo cloud";
    c->scene = test_cloud_scene();
    vxt_source_from_scene(c->scene, &c->src);
}

static void source_noise(source_case *c) {
    memset(c, 0, sizeof *c);
    c->name = "noise cloud";
    double ce[3] = {0.5, 0.5, 0.5}, r[3] = {0.45, 0.35, 0.4};
    if (vxt_scene_create(NULL, &c->scene) != VXT_OK) abort();
    CHECK_RC(vxt_scene_add_noise(c->scene, ce, r, 6, 4, 7), VXT_OK);
    vxt_source_from_scene(c->scene, &c->src);
}

static int source_wdas(source_case *c) {
    memset(c, 0, sizeof *c);
    c->name = "Disney cloud";
    vxt_volume_options o;
    vxt_volume_options_init(&o);
    o.scale = 0.05;
    vxt_diag d;
    if (vxt_volume_load_nrrd(WDAS, &o, &c->volume, &d) != VXT_OK) {
        fprintf(stderr, "%s: %s\n", WDAS, d.message);
        return 0;
    }
    vxt_source_from_volume(c->volume, &c->src);
    return 1;
}

static void source_free(source_case *c) {
    vxt_scene_free(c->scene);
    vxt_volume_free(c->volume);
}

static void *file_bytes(const char *path, size_t *n) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    *n = (size_t)ftell(f);
    fseek(f, 0, SEEK_SET);
    void *p = malloc(*n ? *n : 1);
    if (p && fread(p, 1, *n, f) != *n) {
        free(p);
        p = NULL;
    }
    fclose(f);
    return p;
}

static char tmpdir[64];

static void part_path(char *buf, size_t n, uint32_t i) {
    snprintf(buf, n, "%s/p%u.vxtp", tmpdir, i);
}

/* Bake N parts into files, read them back, merge, compare with the whole
 * bake's bytes; the largest part's share of the values against the mean. */
static int merged_equals(const vxt_source *src, const vxt_bake_options *o, uint32_t N, const void *whole,
                         size_t whole_n, double *imbalance) {
    vxt_part **parts = calloc(N, sizeof *parts);
    uint64_t most = 0, total = 0;
    int ok = parts != NULL;
    for (uint32_t i = 0; i < N && ok; i++) {
        vxt_part *p = NULL;
        char path[128];
        part_path(path, sizeof path, i);
        ok = vxt_bake_part(src, o, i, N, &p, NULL) == VXT_OK &&
             vxt_part_set_meta(p, "vxt:source", "t") == VXT_OK &&
             vxt_part_write_file(p, path, NULL) == VXT_OK;
        vxt_part_free(p);
        vxt_diag d;
        if (ok &&
            vxt_part_read_file(path, NULL, &parts[N - 1 - i], &d) != VXT_OK) { /* merged in reverse order */
            fprintf(stderr, "%s\n", d.message);
            ok = 0;
        }
        unlink(path);
        if (ok) {
            vxt_part_info pi = {.struct_size = sizeof pi};
            vxt_part_get_info(parts[N - 1 - i], &pi);
            most = pi.value_count > most ? pi.value_count : most;
            total += pi.value_count;
        }
    }
    vxt_texture *t = NULL;
    void *bytes = NULL;
    size_t n = 0;
    vxt_diag d;
    ok = ok && vxt_merge_parts((const vxt_part *const *)parts, N, &t, &d) == VXT_OK &&
         vxt_write_memory(t, &bytes, &n, NULL) == VXT_OK;
    int same = ok && n == whole_n && memcmp(bytes, whole, n) == 0;
    *imbalance = total ? (double)most * N / (double)total : 0;
    free(bytes);
    vxt_texture_free(t);
    for (uint32_t i = 0; parts && i < N; i++)
        vxt_part_free(parts[i]);
    free(parts);
    return same;
}

/* The bytes the whole bake writes, with the metadata merged_equals sets on its parts. */
static void *whole_bytes(const vxt_source *src, const vxt_bake_options *o, size_t *n) {
    vxt_texture *t = NULL;
    void *bytes = NULL;
    *n = 0;
    CHECK_RC(vxt_bake(src, o, &t, NULL), VXT_OK);
    CHECK_RC(vxt_texture_set_meta(t, "vxt:source", "t"), VXT_OK);
    CHECK_RC(vxt_write_memory(t, &bytes, n, NULL), VXT_OK);
    vxt_texture_free(t);
    return bytes;
}

static void check_source(const source_case *c, int cells_pairs, int cells_face) {
#ifdef VXT_SANITIZED /* the plain build runs them all; the sanitizers see every path with fewer */
    static const uint32_t counts[] = {1, 7};
#else
    static const uint32_t counts[] = {1, 2, 7, 64};
#endif
    for (int kind = 0; kind < 2; kind++)
        for (int coded = 0; coded < 2; coded++) {
            vxt_bake_options o;
            vxt_bake_options_init(&o);
            o.param = kind ? VXT_PARAM_HEMIOCT : VXT_PARAM_PAIRS;
            o.cells = kind ? cells_face : cells_pairs;
            o.angles = 9;
            o.tile_cells = 4;
            o.threads = 2;
            o.max_error = coded ? 0.01 : 0;
            size_t whole_n = 0;
            void *whole = whole_bytes(&c->src, &o, &whole_n);
            for (size_t k = 0; k < sizeof counts / sizeof *counts; k++) {
                double imb = 0;
                int same = merged_equals(&c->src, &o, counts[k], whole, whole_n, &imb);
                printf("%s, %s, %s, N = %u: %s (%zu bytes); largest part %.2fx the mean\n", c->name,
                       kind ? "hemioct" : "pairs", coded ? "coded" : "flat", counts[k],
                       same ? "identical" : "DIFFERENT", whole_n, imb);
                CHECK(same);
                CHECK(counts[k] > 7 || imb < 1.3); /* balanced by values, up to one cell */
            }
            free(whole);
        }
}

static void merge_identical(void) {
    source_case c;
    source_demo(&c);
    check_source(&c, 6, 6);
    source_free(&c);
#ifndef VXT_SANITIZED
    source_noise(&c);
    check_source(&c, 6, 6);
    source_free(&c);
#endif
    if (access(WDAS, R_OK) != 0) {
        printf("merge_identical: %s not found (../shared beside the clone): Disney cloud skipped\n", WDAS);
        CHECK(getenv("CI") == NULL);
        return;
    }
    if (source_wdas(&c)) check_source(&c, 8, 8);
    source_free(&c);
}

/* ---- hostile parts ---- */
typedef struct set3 {
    vxt_part *p[3];
    void *bytes[3];
    size_t n[3];
} set3;

static void make_set(const vxt_source *src, int cells, set3 *S) {
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.cells = cells;
    for (uint32_t i = 0; i < 3; i++) {
        char path[128];
        part_path(path, sizeof path, i);
        CHECK_RC(vxt_bake_part(src, &o, i, 3, &S->p[i], NULL), VXT_OK);
        CHECK_RC(vxt_part_write_file(S->p[i], path, NULL), VXT_OK);
        S->bytes[i] = file_bytes(path, &S->n[i]);
        unlink(path);
    }
}

static void free_set(set3 *S) {
    for (int i = 0; i < 3; i++) {
        vxt_part_free(S->p[i]);
        free(S->bytes[i]);
    }
}

static vxt_result read_mem(const void *b, size_t n, vxt_diag *d) {
    vxt_part *p = NULL;
    vxt_result r = vxt_part_read_memory(b, n, NULL, &p, d);
    CHECK((r == VXT_OK) == (p != NULL));
    vxt_part_free(p);
    return r;
}

static void hostile_bytes(const set3 *S) {
    vxt_diag d;
    CHECK_RC(read_mem(S->bytes[1], S->n[1], &d), VXT_OK);
    long accepted = 0, tried = 0;
    for (size_t cut = 0; cut < S->n[1];
         cut += cut < 600 ? 1 : 97, tried++) /* every header length, then sampled */
        accepted += read_mem(S->bytes[1], cut, &d) == VXT_OK;
    CHECK(accepted == 0);
    uint8_t *copy = malloc(S->n[1]);
    long flips = 0, flip_ok = 0;
    for (size_t at = 0; at < S->n[1]; at += at < 600 ? 1 : 53) {
        memcpy(copy, S->bytes[1], S->n[1]);
        copy[at] ^= 0x20;
        flips++;
        flip_ok += read_mem(copy, S->n[1], &d) == VXT_OK;
    }
    printf("hostile: %ld truncations and %ld flipped copies, %ld and %ld accepted\n", tried, flips, accepted,
           flip_ok);
    CHECK(flip_ok == 0);
    /* a forged range with a valid CRC: the split check refuses it */
    memcpy(copy, S->bytes[1], S->n[1]);
    uint32_t hb =
        (uint32_t)copy[12] | (uint32_t)copy[13] << 8 | (uint32_t)copy[14] << 16 | (uint32_t)copy[15] << 24;
    copy[32] ^= 1; /* cell_begin */
    uint32_t crc = (uint32_t)crc32(0, copy, hb - 4);
    for (int i = 0; i < 4; i++)
        copy[hb - 4 + i] = (uint8_t)(crc >> (8 * i));
    CHECK_RC(read_mem(copy, S->n[1], &d), VXT_ERR_CORRUPT);
    CHECK(strstr(d.message, "the split gives") != NULL);
    free(copy);
}

static void hostile_sets(const set3 *S, const set3 *other) {
    vxt_texture *t = NULL;
    vxt_diag d;
    const vxt_part *dup[3] = {S->p[0], S->p[1], S->p[1]};
    CHECK_RC(vxt_merge_parts(dup, 3, &t, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "arguments 2 and 3 are both part 1 of 3") != NULL);
    const vxt_part *missing[2] = {S->p[0], S->p[2]};
    CHECK_RC(vxt_merge_parts(missing, 2, &t, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "part 1 of 3 is missing") != NULL);
    const vxt_part *foreign[3] = {S->p[0], other->p[1], S->p[2]};
    CHECK_RC(vxt_merge_parts(foreign, 3, &t, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "argument 2") != NULL &&
          strstr(d.message, "the source fingerprint differs") != NULL);
    CHECK(t == NULL);
    const vxt_part *good[3] = {S->p[2], S->p[0], S->p[1]};
    CHECK_RC(vxt_merge_parts(good, 3, &t, &d), VXT_OK);
    vxt_texture_free(t);
    vxt_part *p = NULL;
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.max_error = 0.01;
    o.auto_resolution = 1;
    vxt_source src;
    vxt_scene *s = test_cloud_scene();
    vxt_source_from_scene(s, &src);
    CHECK_RC(vxt_bake_part(&src, &o, 0, 2, &p, &d), VXT_ERR_INVALID_ARG); /* the resolution comes first */
    o.auto_resolution = 0;
    CHECK_RC(vxt_bake_part(&src, &o, 2, 2, &p, &d), VXT_ERR_INVALID_ARG);
    CHECK(p == NULL);
    vxt_scene_free(s);
}

static void hostile(void) {
    source_case a, b;
    source_demo(&a);
    source_noise(&b);
    CHECK_RC(vxt_scene_set_box(b.scene, a.src.box_min, a.src.box_max), VXT_OK); /* the same box and options */
    vxt_source_from_scene(b.scene, &b.src);
    set3 S, other;
    make_set(&a.src, 5, &S);
    make_set(&b.src, 5, &other); /* same options, another source: another fingerprint */
    vxt_part_info x = {.struct_size = sizeof x}, y = {.struct_size = sizeof y};
    vxt_part_get_info(S.p[1], &x);
    vxt_part_get_info(other.p[1], &y);
    CHECK(x.fingerprint != y.fingerprint && x.cell_begin == y.cell_begin);
    hostile_bytes(&S);
    hostile_sets(&S, &other);
    free_set(&S);
    free_set(&other);
    source_free(&a);
    source_free(&b);
}

/* ---- depth profiles (part file version 2) ---- */
static uint64_t rd64le(const uint8_t *p) {
    uint64_t v = 0;
    for (int i = 7; i >= 0; i--)
        v = v << 8 | p[i];
    return v;
}
static void wr_le(uint8_t *p, uint64_t v, int n) {
    for (int i = 0; i < n; i++)
        p[i] = (uint8_t)(v >> (8 * i));
}

/* Part 1 of 3 with its first line's knots out of order: the block
 * recompressed and its length and CRC rewritten, so only the knot check can
 * refuse it.  Returns the new size. */
static size_t forge_knot(const uint8_t *in, size_t n, uint8_t *out) {
    uint32_t hb = (uint32_t)rd64le(in + 12) & 0xffffffffu;
    size_t vend = hb + 12 + (size_t)rd64le(in + hb), at = vend + 16;
    uLongf zn = (uLongf)rd64le(in + vend + 8), raw_n = 1 << 20;
    uint8_t *raw = malloc(raw_n);
    CHECK(uncompress(raw, &raw_n, in + at, zn) == Z_OK);
    raw[0] = 40; /* line 0: knots at positions 40 then 20 */
    raw[1] = 20;
    memcpy(out, in, vend + 8);
    uLongf z2 = compressBound(raw_n);
    CHECK(compress2(out + at, &z2, raw, raw_n, 6) == Z_OK);
    wr_le(out + vend + 8, z2, 8);
    wr_le(out + at + z2, (uint32_t)crc32(0, out + vend, (uInt)(16 + z2)), 4);
    free(raw);
    (void)n;
    return at + z2 + 4;
}

static void profiles(void) {
#ifdef VXT_SANITIZED
    static const uint32_t counts[] = {1, 7};
#else
    static const uint32_t counts[] = {1, 3, 7, 64};
#endif
    source_case c;
    source_demo(&c);
    for (int coded = 0; coded < 2; coded++) {
        vxt_bake_options o;
        vxt_bake_options_init(&o);
        o.param = VXT_PARAM_PAIRS;
        o.cells = 6;
        o.tile_cells = 4; /* most parts start inside a tile row: their fit needs the cells before */
        o.threads = 2;
        o.profiles = 1;
        o.max_error = coded ? 0.01 : 0;
        size_t whole_n = 0;
        void *whole = whole_bytes(&c.src, &o, &whole_n);
        for (size_t k = 0; k < sizeof counts / sizeof *counts; k++) {
            double imb = 0;
            int same = merged_equals(&c.src, &o, counts[k], whole, whole_n, &imb);
            printf("demo cloud, pairs with profiles, %s, N = %u: %s (%zu bytes)\n", coded ? "coded" : "flat",
                   counts[k], same ? "identical" : "DIFFERENT", whole_n);
            CHECK(same);
        }
        free(whole);
    }
    /* hostile: every cut and flip of a part's profile block, a forged knot, a mixed set */
    set3 S;
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.cells = 5;
    o.profiles = 1;
    for (uint32_t i = 0; i < 3; i++) {
        char path[128];
        part_path(path, sizeof path, i);
        CHECK_RC(vxt_bake_part(&c.src, &o, i, 3, &S.p[i], NULL), VXT_OK);
        CHECK_RC(vxt_part_write_file(S.p[i], path, NULL), VXT_OK);
        S.bytes[i] = file_bytes(path, &S.n[i]);
        unlink(path);
    }
    const uint8_t *b = S.bytes[1];
    CHECK(b[8] == 2); /* version 2 */
    uint32_t hb = (uint32_t)rd64le(b + 12) & 0xffffffffu;
    size_t vend = hb + 12 + (size_t)rd64le(b + hb);
    vxt_diag d;
    long accepted = 0, cuts = 0;
    for (size_t cut = vend; cut < S.n[1]; cut += 7, cuts++)
        accepted += read_mem(b, cut, &d) == VXT_OK;
    uint8_t *copy = malloc(S.n[1] + 4096);
    for (size_t at = vend; at < S.n[1]; at += 5, cuts++) {
        memcpy(copy, b, S.n[1]);
        copy[at] ^= 0x11;
        accepted += read_mem(copy, S.n[1], &d) == VXT_OK;
    }
    printf("profile block: %ld cut or flipped copies, %ld accepted\n", cuts, accepted);
    CHECK(accepted == 0 && cuts > 20);
    size_t fn = forge_knot(b, S.n[1], copy);
    CHECK_RC(read_mem(copy, fn, &d), VXT_ERR_CORRUPT);
    printf("forged knot: %s\n", d.message);
    CHECK(strstr(d.message, "profiles: line 0, knot 1: position 20 (expected 41 .. 63)") != NULL);
    set3 flat;
    make_set(&c.src, 5, &flat);
    const vxt_part *mixed[3] = {S.p[0], flat.p[1], S.p[2]};
    vxt_texture *t = NULL;
    CHECK_RC(vxt_merge_parts(mixed, 3, &t, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "the depth profiles differs") != NULL);
    free(copy);
    free_set(&S);
    free_set(&flat);
    source_free(&c);
}

/* A lit bake (light volume and radiance tables, flat and coded, with and
 * without emission, white and coloured) in 1, 3 and 5 parts through files: the whole bake's bytes.  A part's
 * light section forged (a light option, the light volume, a radiance value) is refused by name, and parts of
 * two bakes under different lights do not merge. */
static void lit(void) {
    source_case c;
    source_demo(&c);
    static const uint32_t counts[] = {1, 3, 5};
    for (int mode = 0; mode < 6; mode++) {
        int coded = mode & 1, glow = mode >> 1; /* glow 2: coloured emission (its own part section) */
        vxt_bake_options o;
        vxt_bake_options_init(&o);
        o.cells = 6;
        o.tile_cells = 4;
        o.threads = 2;
        o.max_error = coded ? 0.02 : 0;
        o.light_cells = 16;
        o.radiance = 1;
        const double l[3] = {0.3, 0.9, 0.3}, col[3] = {1, 0.9, 0.8};
        memcpy(o.light_dir, l, sizeof l);
        memcpy(o.light_color, col, sizeof col);
        o.phase_g = 0.3;
        o.emission = glow ? &c.src : NULL; /* the cloud's own density, glowing */
        o.emission_scale = 0.4;
        o.emission_name = "self";
        const double fire[3] = {1, 0.6, 0.2};
        if (glow == 2) memcpy(o.emission_color, fire, sizeof fire);
        size_t whole_n = 0;
        void *whole = whole_bytes(&c.src, &o, &whole_n);
        for (size_t k = 0; k < sizeof counts / sizeof *counts; k++) {
            double imb = 0;
            int same = merged_equals(&c.src, &o, counts[k], whole, whole_n, &imb);
            printf("lit demo cloud, %s%s, N = %u: %s (%zu bytes)\n", coded ? "coded" : "flat",
                   glow == 2 ? ", coloured emission"
                   : glow    ? ", emission"
                             : "",
                   counts[k], same ? "identical" : "DIFFERENT", whole_n);
            CHECK(same);
        }
        free(whole);
    }
    /* forged: a part file's light section, byte by byte where it names a field */
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.cells = 4;
    o.light_cells = 8;
    o.radiance = 1;
    o.light_dir[1] = 1;
    vxt_part *p = NULL, *q = NULL;
    CHECK_RC(vxt_bake_part(&c.src, &o, 0, 2, &p, NULL), VXT_OK);
    o.light_dir[0] = 0.5; /* another light: its parts are not this bake's */
    CHECK_RC(vxt_bake_part(&c.src, &o, 1, 2, &q, NULL), VXT_OK);
    const vxt_part *pq[2] = {p, q};
    vxt_texture *t = NULL;
    vxt_diag d;
    CHECK_RC(vxt_merge_parts(pq, 2, &t, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "the light and radiance options differs"));
    char path[128];
    part_path(path, sizeof path, 0);
    CHECK_RC(vxt_part_write_file(p, path, NULL), VXT_OK);
    size_t n = 0;
    uint8_t *b = file_bytes(path, &n);
    unlink(path);
    /* the light section starts after the values: find it from the end of the values' stream */
    uint32_t hb = (uint32_t)b[12] | (uint32_t)b[13] << 8 | (uint32_t)b[14] << 16 | (uint32_t)b[15] << 24;
    size_t lit_at = hb + 12 + (size_t)rd64le(b + hb);
    CHECK(b[8] == 3 && lit_at + 96 < n);
    struct {
        size_t at;
        uint8_t v;
        vxt_result want;
        const char *needle;
    } forge[] = {{lit_at + 0, 0, VXT_ERR_CORRUPT, "light_cells 0"},       /* light_cells 8 -> 0 */
                 {lit_at + 4, 2, VXT_ERR_CORRUPT, "radiance 2"},          /* radiance flag */
                 {lit_at + 100, 0xff, VXT_ERR_TRUNCATED, "light volume"}, /* its declared length */
                 {lit_at + 110, 0xff, VXT_ERR_CRC, "light section CRC"},  /* its bytes */
                 {n - 1, 0, VXT_ERR_CRC, "radiance CRC"},                 /* the radiance stream's CRC */
                 {n - 20, 0x55, VXT_ERR_CRC, "radiance CRC"}};
    for (size_t i = 0; i < sizeof forge / sizeof *forge; i++) {
        uint8_t keep = b[forge[i].at];
        b[forge[i].at] = forge[i].v == keep ? (uint8_t)(keep ^ 1) : forge[i].v;
        vxt_part *x = NULL;
        vxt_result r = vxt_part_read_memory(b, n, NULL, &x, &d);
        printf("lit part forged at +%zu: %s\n", forge[i].at - lit_at, r == VXT_OK ? "accepted" : d.message);
        CHECK(r == forge[i].want && strstr(d.message, forge[i].needle) && !x);
        b[forge[i].at] = keep;
    }
    vxt_part *x = NULL;
    CHECK_RC(vxt_part_read_memory(b, n - 3, NULL, &x, &d), VXT_ERR_TRUNCATED); /* cut short */
    CHECK_RC(vxt_part_read_memory(b, n, NULL, &x, NULL), VXT_OK);
    vxt_part_free(x);
    free(b);
    vxt_part_free(p);
    vxt_part_free(q);
    /* with emission: its flag without radiance, its scale and name under their CRC; parts
     * whose emission differs do not merge */
    o.emission = &c.src;
    o.emission_name = "self";
    CHECK_RC(vxt_bake_part(&c.src, &o, 0, 2, &p, NULL), VXT_OK);
    o.emission_scale = 2;
    CHECK_RC(vxt_bake_part(&c.src, &o, 1, 2, &q, NULL), VXT_OK); /* p's light: the emission differs */
    const vxt_part *pe[2] = {p, q};
    CHECK_RC(vxt_merge_parts(pe, 2, &t, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "the emission's scale, name and colour differs"));
    CHECK_RC(vxt_part_write_file(p, path, NULL), VXT_OK);
    b = file_bytes(path, &n);
    unlink(path);
    hb = (uint32_t)b[12] | (uint32_t)b[13] << 8 | (uint32_t)b[14] << 16 | (uint32_t)b[15] << 24;
    lit_at = hb + 12 + (size_t)rd64le(b + hb);
    size_t emis_at = lit_at + 108 + (size_t)rd64le(b + lit_at + 96);
    CHECK(b[lit_at + 12] == 1 && emis_at + 76 < n && !strcmp((const char *)b + emis_at + 8, "self"));
    struct {
        size_t at;
        uint8_t v;
        vxt_result want;
        const char *needle;
    } eforge[] = {{lit_at + 12, 3, VXT_ERR_CORRUPT, "emission 3"},
                  {emis_at + 9, 'x', VXT_ERR_CRC, "emission CRC"}};
    for (size_t i = 0; i < 2; i++) {
        uint8_t keep = b[eforge[i].at];
        b[eforge[i].at] = eforge[i].v;
        vxt_result r = vxt_part_read_memory(b, n, NULL, &x, &d);
        CHECK(r == eforge[i].want && strstr(d.message, eforge[i].needle) && !x);
        b[eforge[i].at] = keep;
    }
    CHECK_RC(vxt_part_read_memory(b, n, NULL, &x, NULL), VXT_OK);
    vxt_part_free(x);
    free(b);
    vxt_part_free(p);
    vxt_part_free(q);
    o.emission = NULL;
    o.profiles = 1;
    CHECK_RC(vxt_bake_part(&c.src, &o, 0, 2, &p, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "not both"));
    source_free(&c);
}

int main(int argc, char **argv) {
    snprintf(tmpdir, sizeof tmpdir, "/tmp/vxt_parts_XXXXXX");
    if (!mkdtemp(tmpdir)) return 1;
    TEST_CASE("merge_identical", merge_identical());
    TEST_CASE("hostile", hostile());
    TEST_CASE("profiles", profiles());
    TEST_CASE("lit", lit());
    rmdir(tmpdir);
    return test_report("test_parts");
}
