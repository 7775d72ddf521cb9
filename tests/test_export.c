/* The GPU export (vxt_export_layout_of, vxt_export_tables) against the
 * decoder's own samples: every texel of every layer is the stored value it
 * names (vxt_sample_line, vxt_sample_at), padding is zero, half is float
 * rounded to nearest, and a lazy texture exports what a resident one does. */
#include "testutil.h"

/* A non-cubic box, so that faces have different grids and layers padding. */
static vxt_scene *oblong_scene(void) {
    vxt_scene *s = NULL;
    double lo[3] = {0, 0, 0}, hi[3] = {2, 1, 1.5}, c1[3] = {0.8, 0.4, 0.7}, c2[3] = {1.3, 0.6, 0.9};
    if (vxt_scene_create(NULL, &s) != VXT_OK) abort();
    vxt_scene_set_box(s, lo, hi);
    vxt_scene_add_gaussian(s, c1, 0.2, 6);
    vxt_scene_add_gaussian(s, c2, 0.15, 9);
    return s;
}

static vxt_texture *bake(vxt_param p, int cells, int angles, int levels) {
    vxt_scene *s = oblong_scene();
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.param = p;
    o.cells = cells;
    if (angles) o.angles = angles;
    o.levels = levels;
    vxt_texture *t = test_bake_with(s, &o);
    vxt_scene_free(s);
    return t;
}

static float *export_f32(const vxt_texture *t, int level, vxt_export_layout *L) {
    CHECK_RC(vxt_export_layout_of(t, level, L, NULL), VXT_OK);
    size_t n = vxt_export_size(L, VXT_SAMPLE_F32);
    CHECK(n == (size_t)L->width * L->height * L->layers * 4);
    float *px = malloc(n);
    if (!px) abort();
    CHECK_RC(vxt_export_tables(t, level, VXT_SAMPLE_F32, px, n, NULL), VXT_OK);
    return px;
}

static float texel(const float *px, const vxt_export_layout *L, uint32_t p, uint32_t x, uint32_t y) {
    return px[((size_t)p * L->height + y) * L->width + x];
}

static void check_pairs_level(const vxt_texture *t, int level) {
    vxt_export_layout L = {.struct_size = sizeof L};
    float *px = export_f32(t, level, &L);
    CHECK(L.layers == 15 && L.param == VXT_PARAM_PAIRS && L.level == level);
    uint32_t wmax = 0, hmax = 0;
    long wrong = 0, pad_wrong = 0;
    for (uint32_t p = 0; p < L.layers; p++) {
        int f = L.layer_faces[p][0], g = L.layer_faces[p][1];
        CHECK(f >= 0 && f < g && g < 6);
        CHECK(p == 0 || f > L.layer_faces[p - 1][0] || g > L.layer_faces[p - 1][1]); /* canonical order */
        uint32_t h = L.grid[f][0] * L.grid[f][1], w = L.grid[g][0] * L.grid[g][1];
        wmax = w > wmax ? w : wmax;
        hmax = h > hmax ? h : hmax;
        for (uint32_t y = 0; y < L.height; y++)
            for (uint32_t x = 0; x < L.width; x++) {
                float v = texel(px, &L, p, x, y);
                if (y >= h || x >= w) {
                    pad_wrong += v != 0;
                    continue;
                }
                uint32_t j = y % L.grid[f][0], k = y / L.grid[f][0], jj = x % L.grid[g][0],
                         kk = x / L.grid[g][0];
                wrong += v != vxt_sample_line(t, level, f, j, k, g, jj, kk);
            }
    }
    CHECK(L.width == wmax && L.height == hmax);
    CHECK(wrong == 0);
    CHECK(pad_wrong == 0);
    free(px);
}

static void export_pairs(void) {
    vxt_texture *t = bake(VXT_PARAM_PAIRS, 8, 0, 0);
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    CHECK(in.level_count >= 2);
    vxt_export_layout L = {.struct_size = sizeof L};
    CHECK_RC(vxt_export_layout_of(t, 0, &L, NULL), VXT_OK);
    CHECK(L.grid[0][0] != L.grid[2][0]); /* the oblong box: faces of different grids */
    for (int l = 0; l < in.level_count; l++)
        check_pairs_level(t, l);
    vxt_texture_free(t);
}

static void export_face(void) {
    vxt_texture *t = bake(VXT_PARAM_HEMIOCT, 4, 5, 2);
    for (int l = 0; l < 2; l++) {
        vxt_export_layout L = {.struct_size = sizeof L};
        float *px = export_f32(t, l, &L);
        CHECK(L.layers == 6 && L.width == L.angles[0] * L.angles[1]);
        long wrong = 0;
        for (uint32_t f = 0; f < 6; f++) {
            CHECK(L.layer_faces[f][0] == (int)f && L.layer_faces[f][1] == -1);
            for (uint32_t k = 0; k < L.grid[f][1]; k++)
                for (uint32_t j = 0; j < L.grid[f][0]; j++)
                    for (uint32_t b = 0; b < L.angles[1]; b++)
                        for (uint32_t a = 0; a < L.angles[0]; a++)
                            wrong += texel(px, &L, f, b * L.angles[0] + a, k * L.grid[f][0] + j) !=
                                     vxt_sample_at(t, l, (int)f, j, k, a, b);
        }
        CHECK(wrong == 0);
        CHECK(l == 0 ? L.dir_scale == 1 : L.dir_scale < 1);
        free(px);
    }
    vxt_texture_free(t);
}

/* Half texels are the float ones rounded to nearest: within half a unit in
 * the last place (2^-11 relative) and no farther than the other neighbour. */
static void export_half(void) {
    vxt_texture *t = bake(VXT_PARAM_PAIRS, 6, 0, 1);
    vxt_export_layout L = {.struct_size = sizeof L};
    float *px = export_f32(t, 0, &L);
    size_t n = (size_t)L.width * L.height * L.layers;
    CHECK(vxt_export_size(&L, VXT_SAMPLE_F16) == 2 * n);
    uint16_t *h = malloc(2 * n);
    if (!h) abort();
    CHECK_RC(vxt_export_tables(t, 0, VXT_SAMPLE_F16, h, 2 * n, NULL), VXT_OK);
    long far = 0, nonzero = 0;
    for (size_t i = 0; i < n; i++) {
        far += !test_half_is_nearest(h[i], px[i]);
        nonzero += px[i] > 0.01f;
    }
    CHECK(far == 0);
    CHECK(nonzero > (long)n / 10);
    free(h);
    free(px);
    vxt_texture_free(t);
}

static void export_errors(void) {
    vxt_texture *t = bake(VXT_PARAM_PAIRS, 4, 0, 1);
    vxt_export_layout L = {.struct_size = sizeof L};
    vxt_diag d;
    float buf[16];
    CHECK_RC(vxt_export_layout_of(NULL, 0, &L, &d), VXT_ERR_INVALID_ARG);
    CHECK_RC(vxt_export_layout_of(t, 1, &L, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "level 1") != NULL);
    CHECK_RC(vxt_export_layout_of(t, -1, &L, &d), VXT_ERR_INVALID_ARG);
    CHECK(vxt_export_size(NULL, VXT_SAMPLE_F32) == 0);
    CHECK_RC(vxt_export_tables(t, 0, VXT_SAMPLE_F32, buf, sizeof buf, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "needs") != NULL);
    CHECK_RC(vxt_export_tables(t, 0, (vxt_sample_type)7, buf, sizeof buf, &d), VXT_ERR_INVALID_ARG);
    CHECK_RC(vxt_export_tables(t, 0, VXT_SAMPLE_F32, NULL, 0, &d), VXT_ERR_INVALID_ARG);
    vxt_texture_free(t);
}

/* A lazy texture exports what the resident one does; a stream cut short is
 * refused with VXT_ERR_TRUNCATED. */
static void export_lazy_and_stream(void) {
    vxt_texture *t = bake(VXT_PARAM_PAIRS, 6, 0, 2);
    void *data = NULL;
    size_t size = 0;
    CHECK_RC(vxt_write_memory(t, &data, &size, NULL), VXT_OK);
    vxt_export_layout L = {.struct_size = sizeof L};
    float *a = export_f32(t, 1, &L);
    vxt_open_options oo;
    vxt_open_options_init(&oo);
    oo.lazy = 1;
    vxt_texture *lz = NULL;
    CHECK_RC(vxt_open_memory(data, size, &oo, &lz, NULL), VXT_OK);
    if (lz) {
        vxt_export_layout L2 = {.struct_size = sizeof L2};
        float *b = export_f32(lz, 1, &L2);
        CHECK(memcmp(a, b, vxt_export_size(&L, VXT_SAMPLE_F32)) == 0);
        free(b);
        vxt_texture_free(lz);
    }
    vxt_stream *s = NULL;
    CHECK_RC(vxt_stream_create(NULL, &s, NULL), VXT_OK);
    CHECK_RC(vxt_stream_feed(s, data, size * 3 / 4, NULL), VXT_OK);
    const vxt_texture *st = vxt_stream_texture(s);
    CHECK(st != NULL);
    if (st) {
        vxt_export_layout L0 = {.struct_size = sizeof L0};
        CHECK_RC(vxt_export_layout_of(st, 0, &L0, NULL), VXT_OK);
        size_t n = vxt_export_size(&L0, VXT_SAMPLE_F32);
        float *c = malloc(n);
        vxt_diag d;
        /* level 0 is stored last: three quarters of the file lack some of it */
        CHECK_RC(vxt_export_tables(st, 0, VXT_SAMPLE_F32, c, n, &d), VXT_ERR_TRUNCATED);
        CHECK(strstr(d.message, "not in yet") != NULL);
        free(c);
    }
    vxt_stream_free(s);
    free(a);
    free(data);
    vxt_texture_free(t);
}

int main(int argc, char **argv) {
    TEST_CASE("export_pairs", export_pairs());
    TEST_CASE("export_face", export_face());
    TEST_CASE("export_half", export_half());
    TEST_CASE("export_errors", export_errors());
    TEST_CASE("export_lazy_and_stream", export_lazy_and_stream());
    return test_report("test_export");
}
