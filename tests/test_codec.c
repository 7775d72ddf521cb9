/* Codec 5's predictors (format-spec 6.4, 6.5): every one decodes to the same
 * values (quantization does not depend on the prediction), the encoder keeps
 * the smallest per chunk, and 1.4's predictors 10-16 code the smooth cloud
 * and the Disney cloud in fewer bytes than 1.3's three. */
#include "../src/base/model.h" /* quant_only: force one predictor */
#include "testutil.h"

#include <math.h>

#define PREDICTORS 17

typedef struct coded {
    void *mem;
    size_t n, chunks;
    size_t *size; /* stored bytes per chunk */
} coded;

static coded write_with(vxt_texture *t, int only) {
    coded c = {NULL, 0, 0, NULL};
    t->quant_only = only;
    CHECK_RC(vxt_write_memory(t, &c.mem, &c.n, NULL), VXT_OK);
    vxt_texture *r = NULL;
    CHECK_RC(vxt_open_memory(c.mem, c.n, NULL, &r, NULL), VXT_OK);
    if (!r) return c;
    c.chunks = vxt_texture_chunk_count(r);
    c.size = calloc(c.chunks, sizeof *c.size);
    for (size_t i = 0; i < c.chunks; i++) {
        vxt_chunk_info ci = {.struct_size = sizeof ci};
        CHECK(vxt_texture_chunk(r, i, &ci) == VXT_OK);
        c.size[i] = (size_t)ci.stored_size;
    }
    vxt_texture_free(r);
    return c;
}

/* Every sample of the decoded files alike, bit for bit, and within the
 * budget of the flat bake. */
static int same_values(const vxt_texture *flat, const coded *a, const coded *b, double E, double *worst) {
    vxt_texture *ra = NULL, *rb = NULL;
    CHECK_RC(vxt_open_memory(a->mem, a->n, NULL, &ra, NULL), VXT_OK);
    CHECK_RC(vxt_open_memory(b->mem, b->n, NULL, &rb, NULL), VXT_OK);
    if (!ra || !rb) return 0;
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(flat, &in);
    int same = 1;
    for (int f = 0; f < 6; f++)
        for (uint32_t k = 0; k < in.faces[f].grid[1]; k++)
            for (uint32_t j = 0; j < in.faces[f].grid[0]; j++)
                for (uint32_t s = 0; s < in.values_per_sample[f]; s++) {
                    float va = vxt_sample(ra, f, j, k, s, 0), vb = vxt_sample(rb, f, j, k, s, 0);
                    same &= memcmp(&va, &vb, sizeof va) == 0;
                    double dt = fabs(exp(-(double)vxt_sample(flat, f, j, k, s, 0)) - exp(-(double)va));
                    if (dt > *worst) *worst = dt;
                }
    vxt_texture_free(ra);
    vxt_texture_free(rb);
    return same && *worst <= E * (1 + 1e-6);
}

static void free_coded(coded *c) {
    free(c->mem);
    free(c->size);
}

/* Bytes of the chosen file against the per-chunk best of 1.3's predictors
 * (9, 3, 7); every forced predictor decoding to the same values. */
static double predictors_on(const vxt_source *src, const char *what, int cells, int tile, double E) {
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.param = VXT_PARAM_PAIRS;
    o.cells = cells;
    o.tile_cells = tile;
    o.levels = 1;
    o.interp = VXT_INTERP_CUBIC;
    vxt_texture *flat = NULL, *t = NULL;
    CHECK_RC(vxt_bake(src, &o, &flat, NULL), VXT_OK);
    o.max_error = E;
    CHECK_RC(vxt_bake(src, &o, &t, NULL), VXT_OK);
    if (!flat || !t) return 0;
    coded by[PREDICTORS], chosen = write_with(t, 0);
    int all_same = 1;
    double worst = 0;
    for (int p = 0; p < PREDICTORS; p++) {
        by[p] = write_with(t, p + 1);
        all_same &= by[p].chunks == chosen.chunks && same_values(flat, &by[p], &chosen, E, &worst);
    }
    size_t old_best = 0, chosen_bytes = 0;
    int smallest = 1;
    for (size_t i = 0; i < chosen.chunks && all_same; i++) {
        size_t best_old = by[9].size[i], best_all = SIZE_MAX;
        if (by[3].size[i] < best_old) best_old = by[3].size[i];
        if (by[7].size[i] < best_old) best_old = by[7].size[i];
        static const int tried[] = {9, 3, 7, 10, 11, 12, 13, 14, 15, 16};
        for (int q = 0; q < 10; q++)
            if (by[tried[q]].size[i] < best_all) best_all = by[tried[q]].size[i];
        smallest &= chosen.size[i] == best_all;
        old_best += best_old;
        chosen_bytes += chosen.size[i];
    }
    double gain = old_best ? 1 - (double)chosen_bytes / (double)old_best : 0;
    printf("%s, %d cells, tiles %d, E %g: %zu chunks; all %d predictors decode alike (worst |dT| %.3g): %s; "
           "chosen = per-chunk smallest: %s; chunk bytes %zu against %zu with 1.3's predictors (%.1f %% "
           "smaller); alone: 16 %zu, 14 %zu, 12 %zu, 11 %zu, 10 %zu, 9 %zu\n",
           what, cells, tile, E, chosen.chunks, PREDICTORS, worst, all_same ? "yes" : "NO",
           smallest ? "yes" : "NO", chosen_bytes, old_best, 100 * gain, by[16].n, by[14].n, by[12].n,
           by[11].n, by[10].n, by[9].n);
    CHECK(all_same && smallest && chosen.chunks > 0);
    for (int p = 0; p < PREDICTORS; p++)
        free_coded(&by[p]);
    free_coded(&chosen);
    vxt_texture_free(flat);
    vxt_texture_free(t);
    return gain;
}

static void test_predictors_smooth(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    /* tiles of 16 hold the face (11 nodes: cubic steps on the entry axes too); of 3, ragged ones */
    double g = predictors_on(&src, "demo cloud", 10, 16, 0.0085);
    CHECK(g > 0.15);
    predictors_on(&src, "demo cloud", 7, 3, 0.002);
    vxt_scene_free(s);
    /* a non-cubic box: faces of 7 x 3, 7 x 2 and 3 x 2 nodes */
    s = test_box_scene();
    vxt_source_from_scene(s, &src);
    predictors_on(&src, "gaussian and sphere, 3 x 1 x 0.5 box", 6, 8, 0.005);
    predictors_on(&src, "gaussian and sphere, 3 x 1 x 0.5 box", 12, 5, 0.01);
    vxt_scene_free(s);
}

static void test_predictors_disney(void) {
    vxt_source src;
    vxt_volume *v = test_load_wdas(&src);
    if (!v) return;
    double g = predictors_on(&src, "Disney cloud at 0.05", 12, 16, 0.05);
    CHECK(g > 0.10);
    vxt_volume_free(v);
}

/* A budget too fine for the values fails the write on whichever thread codes
 * the chunk, with the chunk's diagnostic, and writes nothing. */
static void test_budget_too_fine(void) {
    vxt_scene *s = test_cloud_scene();
    vxt_source src;
    vxt_source_from_scene(s, &src);
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.param = VXT_PARAM_PAIRS;
    o.cells = 6;
    o.tile_cells = 2;
    o.max_error = 1e-3;
    vxt_texture *t = NULL;
    CHECK_RC(vxt_bake(&src, &o, &t, NULL), VXT_OK);
    if (!t) return;
    t->max_error = 1e-12; /* K = tau / 2e-12 passes 2^32 */
    t->error_metric = VXT_ERROR_TAU;
    void *mem = NULL;
    size_t n = 0;
    vxt_diag d;
    CHECK_RC(vxt_write_memory(t, &mem, &n, &d), VXT_ERR_LIMIT);
    printf("budget 1e-12 in tau: %s\n", d.message);
    CHECK(strstr(d.message, "max_error 1e-12 is too small") != NULL && mem == NULL);
    vxt_texture_free(t);
    vxt_scene_free(s);
}

int main(int argc, char **argv) {
    TEST_CASE("predictors_smooth", test_predictors_smooth());
    TEST_CASE("predictors_disney", test_predictors_disney());
    TEST_CASE("budget_too_fine", test_budget_too_fine());
    return test_report("test_codec");
}
