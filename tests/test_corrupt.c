/* Hostile and damaged input: every truncation and every single-bit flip of a
 * small file is refused (all bytes are checksummed or cross-checked), and
 * hand-made files for each rule get the right code and a message naming the
 * field.  Nothing may crash, leak or allocate what the file merely claims. */
#include "testutil.h"

#include <zlib.h>

/* The shared forging helpers (testutil.h) under this file's short names. */
#define rd32           test_rd32
#define rd64           test_rd64
#define wr32           test_wr32
#define wr64           test_wr64
#define fix_header_crc test_fix_header_crc
#define find_block     test_find_block
#define fix_block_crc  test_fix_block_crc

static vxt_texture *small_texture(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o;
    test_options(&o, VXT_PARAM_HEMIOCT, 2, 3, 1); /* per-face tables, several chunks per face */
    o.threads = 1;
    vxt_texture *t = NULL;
    vxt_bake(&src, &o, &t, NULL);
    vxt_texture_set_meta(t, "k", "v");
    vxt_scene_free(s);
    return t;
}

static vxt_result try_open(const unsigned char *b, size_t n, const vxt_open_options *o, vxt_diag *d) {
    vxt_texture *t = NULL;
    vxt_result r = vxt_open_memory(b, n, o, &t, d);
    if (r == VXT_OK) {
        CHECK(t != NULL);
        vxt_texture_free(t);
    } else {
        CHECK(t == NULL);
        CHECK(d->code == r && d->message[0] != 0);
    }
    return r;
}

static void expect(const unsigned char *b, size_t n, const vxt_open_options *o, vxt_result want,
                   const char *needle, int line) {
    vxt_diag d;
    vxt_result r = try_open(b, n, o, &d);
    if (r != want || (needle && !strstr(d.message, needle))) {
        fprintf(stderr, "line %d: got %d '%s', expected %d with '%s'\n", line, (int)r, r ? d.message : "",
                (int)want, needle ? needle : "");
        test_failures++;
    }
}
#define EXPECT(b, n, o, want, needle) expect(b, n, o, want, needle, __LINE__)

/* Sanitizer builds (VXT_SANITIZED) sweep a seeded sample: every truncation and
 * flip of the first SAMPLE_HEAD bytes (magic, header, blocks, index start) and
 * SAMPLE_RANDOM random ones of the rest; the plain build sweeps every one. */
#define SAMPLE_HEAD   384
#define SAMPLE_RANDOM 2500

static void test_truncations_and_flips(const unsigned char *good, size_t n) {
    unsigned char *b = malloc(n + 1);
    long refused = 0, tried = 0;
    vxt_diag d;
#ifdef VXT_SANITIZED
    const int sampled = n > SAMPLE_HEAD + SAMPLE_RANDOM;
#else
    const int sampled = 0;
#endif
    uint64_t rng = 0x5eed ^ n;
    size_t head = sampled ? SAMPLE_HEAD : n, extra = sampled ? SAMPLE_RANDOM : 0;
    for (size_t k = 0; k < head + extra; k++) {
        size_t len = k < head ? k : head + (size_t)(test_uniform(&rng) * (double)(n - head));
        tried++;
        refused += try_open(good, len, NULL, &d) != VXT_OK;
    }
    CHECK(refused == tried);
    long flips = 0, flip_refused = 0;
    for (size_t k = 0; k < 8 * (head + extra); k++) {
        size_t i = k / 8;
        int bit = (int)(k % 8);
        if (k >= 8 * head) {
            i = head + (size_t)(test_uniform(&rng) * (double)(n - head));
            bit = (int)(test_uniform(&rng) * 8);
        }
        memcpy(b, good, n);
        b[i] ^= (unsigned char)(1u << bit);
        flips++;
        vxt_result fr = try_open(b, n, NULL, &d);
        flip_refused += fr != VXT_OK;
        if (fr == VXT_OK && flips - flip_refused < 5)
            fprintf(stderr, "flip at byte %zu bit %d accepted\n", i, bit);
    }
    printf("%zu-byte file: %ld truncations and %ld single-bit flips (%s), all refused: %s\n", n, tried, flips,
           sampled ? "a seeded sample: the sanitizer build" : "every one",
           flip_refused == flips ? "yes" : "NO");
    CHECK(flip_refused == flips);
    free(b);
}

/* Insert a block before END, shifting the data region and fixing every offset. */
static unsigned char *insert_block(const unsigned char *g, size_t n, const char *type, size_t plen,
                                   size_t *out_n) {
    size_t end = find_block(g, "END "), k = 16 + plen + 4;
    unsigned char *b = calloc(1, n + k);
    memcpy(b, g, end);
    memcpy(b + end + k, g + end, n - end);
    memcpy(b + end, type, 4);
    wr64(b + end + 8, plen);
    for (size_t i = 0; i < plen; i++)
        b[end + 16 + i] = (unsigned char)i;
    fix_block_crc(b, end);
    wr64(b + 12 + 32, rd64(b + 12 + 32) + k);
    wr64(b + 12 + 40, rd64(b + 12 + 40) + k);
    fix_header_crc(b);
    size_t ix = find_block(b, "INDX");
    uint32_t count = rd32(b + ix + 16);
    for (uint32_t i = 0; i < count; i++) {
        unsigned char *e = b + ix + 24 + 64 * i;
        wr64(e + 32, rd64(e + 32) + k);
    }
    fix_block_crc(b, ix);
    *out_n = n + k;
    return b;
}

typedef struct guard {
    size_t biggest;
} guard;
static void *g_malloc(void *u, size_t n) {
    guard *g = u;
    if (n > g->biggest) g->biggest = n;
    return malloc(n);
}
static void *g_realloc(void *u, void *p, size_t n) {
    guard *g = u;
    if (n > g->biggest) g->biggest = n;
    return realloc(p, n);
}
static void g_free(void *u, void *p) {
    (void)u;
    free(p);
}

/* Magic, versions, features and the file size. */
static void hostile_header(const unsigned char *good, size_t n, unsigned char *b) {
    /* magic and versions */
    memcpy(b, good, n);
    b[1] = 'W';
    EXPECT(b, n, NULL, VXT_ERR_MAGIC, "magic");
    memcpy(b, good, n);
    b[5] = '2';
    EXPECT(b, n, NULL, VXT_ERR_VERSION, "major version");
    memcpy(b, good, n);
    b[7] = '\n'; /* CR LF -> LF LF damage */
    EXPECT(b, n, NULL, VXT_ERR_MAGIC, "line-ending");
    memcpy(b, good, n);
    b[12] = 2;
    fix_header_crc(b);
    EXPECT(b, n, NULL, VXT_ERR_VERSION, "version_major");
    memcpy(b, good, n);
    b[12 + 8] = 2; /* bit 1: unknown (bit 0, lines stored once, is known) */
    fix_header_crc(b);
    EXPECT(b, n, NULL, VXT_ERR_UNSUPPORTED, "required_features");
    memcpy(b, good, n);
    b[12 + 15] = 0x80; /* bit 63 */
    fix_header_crc(b);
    EXPECT(b, n, NULL, VXT_ERR_UNSUPPORTED, "required_features");
    memcpy(b, good, n);
    b[12 + 16] = 1; /* optional features: ignorable */
    fix_header_crc(b);
    EXPECT(b, n, NULL, VXT_OK, NULL);
    memcpy(b, good, n);
    wr64(b + 12 + 48, rd64(b + 12 + 48) + 1000);
    fix_header_crc(b);
    EXPECT(b, n, NULL, VXT_ERR_TRUNCATED, "file should have");
    memcpy(b, good, n);
    b[n] = 0;
    EXPECT(b, n + 1, NULL, VXT_ERR_CORRUPT, "after the end");
}

/* TEXR fields. */
static void hostile_texr(const unsigned char *good, size_t n, unsigned char *b) {
    /* TEXR fields */
    size_t tx = find_block(good, "TEXR") + 16;
    struct {
        size_t off;
        uint32_t val;
        vxt_result want;
        const char *needle;
    } f32s[] = {{0, 9, VXT_ERR_UNSUPPORTED, "TEXR.param"},
                {4, 5000, VXT_ERR_LIMIT, "max_angles"},
                {4, 1, VXT_ERR_CORRUPT, "TEXR.angles"},
                {12, 5, VXT_ERR_CORRUPT, "TEXR.face_count"},
                {16, 17, VXT_ERR_UNSUPPORTED, "TEXR.level_count"},
                {16, 0, VXT_ERR_UNSUPPORTED, "TEXR.level_count"},
                /* a level count the index was not written for */
                {16, 5, VXT_ERR_CORRUPT, "INDX.count"},
                {20, 0, VXT_ERR_CORRUPT, "TEXR.tile_cells"},
                {24, 2, VXT_ERR_UNSUPPORTED, "TEXR.interpolation"},
                {80, 2, VXT_ERR_CORRUPT, "TEXR.has_transform"}};
    for (size_t i = 0; i < sizeof f32s / sizeof f32s[0]; i++) {
        memcpy(b, good, n);
        wr32(b + tx + f32s[i].off, f32s[i].val);
        fix_block_crc(b, tx - 16);
        EXPECT(b, n, NULL, f32s[i].want, f32s[i].needle);
    }
    memcpy(b, good, n);
    wr64(b + tx + 32, 0x7ff8000000000000ull); /* NaN box */
    fix_block_crc(b, tx - 16);
    EXPECT(b, n, NULL, VXT_ERR_CORRUPT, "TEXR.box");
    memcpy(b, good, n);
    wr64(b + tx + 88 + 24, 0x3ff0000000000000ull); /* object_to_world[3] = 1, inverse stale */
    fix_block_crc(b, tx - 16);
    EXPECT(b, n, NULL, VXT_ERR_CORRUPT, "TEXR");
}

/* FACE: a frame that disagrees with the box, huge cell counts; limits set by the caller. */
static void hostile_face(const unsigned char *good, size_t n, unsigned char *b) {
    /* FACE: a frame that disagrees with the box, huge cell counts */
    size_t fx = find_block(good, "FACE") + 16;
    memcpy(b, good, n);
    wr64(b + fx + 16, 0x3ff0000000000000ull); /* S[0] = 1 on face 0 (should be 0) */
    fix_block_crc(b, fx - 16);
    EXPECT(b, n, NULL, VXT_ERR_CORRUPT, "FACE[0].S[0]");
    memcpy(b, good, n);
    wr32(b + fx + 320 + 4, 100000);
    fix_block_crc(b, fx - 16);
    EXPECT(b, n, NULL, VXT_ERR_LIMIT, "FACE[1].grid[0]");
    /* a tiny file claiming 65536 x 65536 cells x 9 directions: refused before allocating */
    memcpy(b, good, n);
    for (int f = 0; f < 6; f++) {
        wr32(b + fx + 320 * f + 4, 65536);
        wr32(b + fx + 320 * f + 8, 65536);
    }
    fix_block_crc(b, fx - 16);
    guard g = {0};
    vxt_allocator ga = {g_malloc, g_realloc, g_free, &g};
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.alloc = &ga;
    EXPECT(b, n, &oo, VXT_ERR_LIMIT, "max_decoded_bytes");
    CHECK(g.biggest < 65536);
    /* a grid that needs more tiles than the index holds: refused before any entry is read past */
    memcpy(b, good, n);
    wr32(b + fx + 320 * 5 + 8, rd32(b + fx + 320 * 5 + 8) + 1);
    fix_block_crc(b, fx - 16);
    EXPECT(b, n, NULL, VXT_ERR_CORRUPT, "INDX.count");
    /* limits set by the caller */
    vxt_open_options_init(&oo);
    oo.max_angles = 2;
    EXPECT(good, n, &oo, VXT_ERR_LIMIT, "max_angles");
    vxt_open_options_init(&oo);
    oo.max_decoded_bytes = 100;
    EXPECT(good, n, &oo, VXT_ERR_LIMIT, "max_decoded_bytes");
    vxt_open_options_init(&oo);
    oo.max_chunks = 3;
    EXPECT(good, n, &oo, VXT_ERR_LIMIT, "max_chunks");
    vxt_open_options_init(&oo);
    oo.max_chunk_bytes = 16;
    EXPECT(good, n, &oo, VXT_ERR_LIMIT, "max_chunk_bytes");
    oo.struct_size = 0;
    EXPECT(good, n, &oo, VXT_ERR_INVALID_ARG, "struct_size");
}

/* CHAN, meta and INDX entries; blocks the reader does not know. */
static void hostile_index(const unsigned char *good, size_t n, unsigned char *b) {
    /* CHAN and meta */
    size_t cx = find_block(good, "CHAN") + 16;
    memcpy(b, good, n);
    wr32(b + cx + 24, 3);
    fix_block_crc(b, cx - 16);
    EXPECT(b, n, NULL, VXT_ERR_UNSUPPORTED, "CHAN[0].sample_type");
    size_t mx = find_block(good, "meta") + 16;
    memcpy(b, good, n);
    wr32(b + mx + 4, 200);
    fix_block_crc(b, mx - 16);
    EXPECT(b, n, NULL, VXT_ERR_CORRUPT, "meta[0].key");

    /* INDX entries */
    size_t ix = find_block(good, "INDX") + 16;
    struct {
        size_t off;
        uint32_t val;
        vxt_result want;
        const char *needle;
    } ie[] = {{8 + 24, 7, VXT_ERR_UNSUPPORTED, "INDX[0].codec"},
              {8 + 28, 9, VXT_ERR_UNSUPPORTED, "INDX[0].filter"},
              {8 + 4, 3, VXT_ERR_CORRUPT, "INDX[0].face"},
              {8 + 64 + 8, 0, VXT_ERR_CORRUPT, "INDX[1].cell_j"},
              {8 + 48, 12345, VXT_ERR_CORRUPT, "INDX[0].raw_size"},
              {8 + 32, 5, VXT_ERR_CORRUPT, "INDX[0].offset"},
              {8 + 56, 0xdeadbeef, VXT_ERR_CRC, "CRC-32"}};
    for (size_t i = 0; i < sizeof ie / sizeof ie[0]; i++) {
        memcpy(b, good, n);
        wr32(b + ix + ie[i].off, ie[i].val);
        fix_block_crc(b, ix - 16);
        EXPECT(b, n, NULL, ie[i].want, ie[i].needle);
    }
    memcpy(b, good, n);
    wr64(b + ix + 8 + 40, 1ull << 40); /* stored_size far past the file */
    fix_block_crc(b, ix - 16);
    EXPECT(b, n, NULL, VXT_ERR_LIMIT, "max_chunk_bytes");

    /* blocks the reader does not know */
    size_t n2;
    unsigned char *anc = insert_block(good, n, "xtra", 10, &n2);
    EXPECT(anc, n2, NULL, VXT_OK, NULL);
    free(anc);
    unsigned char *crit = insert_block(good, n, "XTRA", 10, &n2);
    EXPECT(crit, n2, NULL, VXT_ERR_UNSUPPORTED, "unknown critical block");
    free(crit);
}

static void test_hostile_fields(const unsigned char *good, size_t n) {
    unsigned char *b = malloc(n + 64);
    EXPECT(good, n, NULL, VXT_OK, NULL);
    hostile_header(good, n, b);
    hostile_texr(good, n, b);
    hostile_face(good, n, b);
    hostile_index(good, n, b);
    free(b);
}

/* Every good test vector: every truncation and every single-bit flip refused. */
static void test_vectors_damaged(void) {
    static const char *names[] = {"hemioct-f32",  "paper-f16",     "transform-box", "quadtree-t",
                                  "quadtree-tau", "lines-once",    "pairs-box",     "pairs-quant",
                                  "pairs-rc",     "pairs-p10",     "pairs-p12",     "pairs-sketch",
                                  "pairs-light",  "pairs-radiance"};
    for (size_t i = 0; i < sizeof names / sizeof *names; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/format-spec/vectors/%s.vxt", VXT_SOURCE_DIR, names[i]);
        FILE *f = fopen(path, "rb");
        CHECK(f != NULL);
        if (!f) continue;
        static unsigned char buf[1 << 16];
        size_t n = fread(buf, 1, sizeof buf, f);
        fclose(f);
        CHECK(n > 1000 && n < sizeof buf);
        printf("%s: ", names[i]);
        test_truncations_and_flips(buf, n);
    }
}

/* A small multi-chunk file: every truncation and flip, then hand-made hostile fields. */
static void test_small_file(int hostile) {
    vxt_texture *t = small_texture();
    void *mem;
    size_t n;
    CHECK_RC(vxt_write_memory(t, &mem, &n, NULL), VXT_OK);
    if (hostile)
        test_hostile_fields(mem, n);
    else
        test_truncations_and_flips(mem, n);
    free(mem);
    vxt_texture_free(t);
}

int main(int argc, char **argv) {
    TEST_CASE("vectors_damaged", test_vectors_damaged());
    TEST_CASE("small_file_damaged", test_small_file(0));
    TEST_CASE("hostile_fields", test_small_file(1));
    return test_report("test_corrupt");
}
