/* The baker: faces x cells x direction samples, on all cores.
 *
 * Work is handed out one cell row (face, k) at a time through an atomic
 * counter; every value is written to its own slot, so the result does not
 * depend on the thread count or schedule.  The calling thread works too and is
 * the only one that calls the progress callback. */
#include "kind.h"
#include "light.h"
#include "profile.h"
#include "radiance.h"
#include "sketch.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <time.h>
#include <unistd.h>

typedef struct bake_job {
    const vxt_source *src;
    vxt_texture *tex;
    const vxt__kind *kind;
    void *ctx;   /* the kind's bake context */
    size_t rows; /* total (face, k) rows */
    size_t row_start[VXT_FACES + 1];
    /* the cells baked, [begin, end) in vxt__cell_index order, and where their
     * values go: the texture's tables (dst NULL) or dst, from cell `begin` on */
    uint64_t begin, end, dst_origin; /* dst_origin: the values before cell `begin` */
    float *dst;
    double profile_eps;         /* > 0: bake depth profiles within it (profile.h) instead of tables */
    vxt__profile *pdst;         /* with profile_eps: where cell `begin`'s profiles go (NULL: the texture's) */
    int radiance;               /* bake the radiance tables (t->rad) instead of tables */
    const vxt_source *emission; /* with radiance: the emission's source (NULL: none) */
    atomic_size_t next, done;
    atomic_int cancel, nomem;
} bake_job;

uint64_t vxt__cell_index(const vxt_texture *t, int f, uint32_t j, uint32_t k) {
    uint64_t c = 0;
    for (int g = 0; g < f; g++)
        c += (uint64_t)t->faces[g].grid[0] * t->faces[g].grid[1];
    return c + (uint64_t)k * t->faces[f].grid[0] + j;
}

uint64_t vxt__cell_count(const vxt_texture *t) {
    uint64_t c = 0;
    for (int f = 0; f < VXT_FACES; f++)
        c += (uint64_t)t->faces[f].grid[0] * t->faces[f].grid[1];
    return c;
}

uint64_t vxt__cell_values_before(const vxt_texture *t, uint64_t cell) {
    uint64_t v = 0;
    for (int f = 0; f < VXT_FACES; f++) {
        uint64_t n = (uint64_t)t->faces[f].grid[0] * t->faces[f].grid[1];
        uint64_t take = cell < n ? cell : n;
        v += take * t->lv[0].per_cell[f];
        cell -= take;
    }
    return v;
}

/* Where cell c = (f, j, k) of level 0 puts its values. */
static float *cell_out(const bake_job *job, int f, uint32_t j, uint32_t k, uint64_t c) {
    const vxt_texture *t = job->tex;
    if (!job->dst) return t->lv[0].tab[f] + ((size_t)k * t->faces[f].grid[0] + j) * t->lv[0].per_cell[f];
    return job->dst + (vxt__cell_values_before(t, c) - job->dst_origin);
}

/* Where cell c = (f, j, k) of level 0 puts its profiles. */
static vxt__profile *profile_out(const bake_job *job, int f, uint32_t j, uint32_t k, uint64_t c) {
    const vxt_texture *t = job->tex;
    if (!job->pdst) return t->prof[f] + ((size_t)k * t->faces[f].grid[0] + j) * t->lv[0].per_cell[f];
    return job->pdst + (vxt__cell_values_before(t, c) - job->dst_origin);
}

/* The profiles of the cell before (f, j, k) in its tile row when a part
 * starts at (f, j, k): the fit of each cell takes the knots of the one before,
 * so the tile row is baked from its start, as the whole bake does (into
 * scratch: its cells are another part's).  NULL if out of memory. */
static vxt__profile *part_left(const bake_job *job, int f, uint32_t j, uint32_t k, vxt__profile **scratch) {
    vxt_texture *t = job->tex;
    uint32_t j0 = j - j % t->tile_cells;
    size_t per = t->lv[0].per_cell[f];
    *scratch = vxt__malloc(t->ap, 2 * per * sizeof **scratch);
    if (!*scratch) return NULL;
    for (uint32_t i = j0; i < j; i++)
        job->kind->bake_profiles(t, job->ctx, job->src, f, i, k, job->profile_eps,
                                 i > j0 ? *scratch + (size_t)((i - 1) & 1) * per : NULL,
                                 *scratch + (size_t)(i & 1) * per);
    return *scratch + (size_t)((j - 1) & 1) * per;
}

/* One row's profiles; the tile row's previous sample is this thread's, baked
 * just before.  0 if a part's warm-up could not get its scratch. */
static int profile_row(bake_job *job, int f, uint32_t k, uint64_t c0) {
    vxt_texture *t = job->tex;
    uint32_t J = t->faces[f].grid[0];
    vxt__profile *prev = NULL, *scratch = NULL;
    for (uint32_t j = 0; j < J; j++) {
        uint64_t c = c0 + j;
        if (c < job->begin || c >= job->end) continue; /* another part's */
        vxt__profile *out = profile_out(job, f, j, k, c), *left = j % t->tile_cells ? prev : NULL;
        if (left == NULL && j % t->tile_cells && c == job->begin) {
            left = part_left(job, f, j, k, &scratch);
            if (!left) return 0;
        }
        job->kind->bake_profiles(t, job->ctx, job->src, f, j, k, job->profile_eps, left, out);
        prev = out;
    }
    vxt__free(t->ap, scratch);
    return 1;
}

static double light_T(const void *light, const double p[3]) {
    return exp(-vxt__light_tau(light, p));
}

/* One row's radiance tables, toward both ends of every line of the job's
 * cells (and the emission's, with one). */
static void radiance_row(bake_job *job, int f, uint32_t k, uint64_t c0) {
    vxt_texture *t = job->tex;
    const vxt__radiance *R = t->rad;
    size_t per = t->lv[0].per_cell[f];
    vxt__lit_in in = {(int)R->steps, light_T, t->light, job->emission, R->e_scale};
    for (uint32_t j = 0; j < t->faces[f].grid[0]; j++) {
        if (c0 + j < job->begin || c0 + j >= job->end) continue; /* another part's */
        size_t at = ((size_t)k * t->faces[f].grid[0] + j) * per;
        float *nv = R->v[0][f] + at, *fv = R->v[1][f] + at;
        float *const out[4] = {nv, fv, R->e[0][f] ? R->e[0][f] + at : NULL,
                               R->e[1][f] ? R->e[1][f] + at : NULL};
        job->kind->bake_radiance(t, job->ctx, job->src, f, j, k, &in, out);
        for (size_t s = 0; s < per && R->levels; s++) { /* keep in memory exactly what a reader will decode */
            nv[s] = vxt__radiance_value(vxt__radiance_code(nv[s], R->levels), R->levels);
            fv[s] = vxt__radiance_value(vxt__radiance_code(fv[s], R->levels), R->levels);
        }
        if (out[2] && R->e_budget == 0 && !R->e_float32) /* flat emission: its codes' values */
            for (int w = 2; w < 4; w++)
                vxt__emission_quantize(out[w], per);
    }
}

static void bake_row(bake_job *job, size_t row) {
    vxt_texture *t = job->tex;
    int f = 0;
    while (row >= job->row_start[f + 1])
        f++;
    uint32_t k = (uint32_t)(row - job->row_start[f]);
    uint32_t J = t->faces[f].grid[0];
    size_t per_cell = t->lv[0].per_cell[f];
    uint64_t c0 = vxt__cell_index(t, f, 0, k);
    if (job->profile_eps > 0) {
        if (!profile_row(job, f, k, c0)) atomic_store(&job->nomem, 1);
        return;
    }
    if (job->radiance) {
        radiance_row(job, f, k, c0);
        return;
    }
    for (uint32_t j = 0; j < J; j++) {
        if (c0 + j < job->begin || c0 + j >= job->end) continue; /* another part's */
        float *cell = cell_out(job, f, j, k, c0 + j);
        job->kind->bake_cell(t, job->ctx, job->src, f, j, k, cell);
        if (t->type == VXT_SAMPLE_F16) /* keep in memory exactly what a reader will decode */
            for (size_t s = 0; s < per_cell; s++)
                cell[s] = vxt__f16_to_f32(vxt__f32_to_f16(cell[s]));
    }
}

static void work(bake_job *job) {
    for (;;) {
        if (atomic_load(&job->cancel)) return;
        size_t row = atomic_fetch_add(&job->next, 1);
        if (row >= job->rows) return;
        bake_row(job, row);
        atomic_fetch_add(&job->done, 1);
    }
}

static void *worker(void *arg) {
    work(arg);
    return NULL;
}

static int default_threads(void) {
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > 256 ? 256 : (int)n;
}

vxt_result vxt__bake_geometry(vxt_texture *t, const vxt_source *src, const vxt_bake_options *opt,
                              vxt_diag *diag) {
    t->param = opt->param;
    t->layout = opt->layout;
    t->type = opt->type;
    t->interp = opt->interp;
    t->lines_once = opt->lines_once != 0;
    vxt__kind_for(opt->param)->rules->bake_setup(t, opt);
    t->tile_cells = (uint32_t)opt->tile_cells;
    t->max_error = opt->max_error;
    t->error_metric = opt->error_metric;
    t->format_minor = vxt__format_minor(t);
    memcpy(t->lo, src->box_min, sizeof t->lo);
    memcpy(t->hi, src->box_max, sizeof t->hi);
    vxt__face_frames(t->lo, t->hi, t->faces);
    double longest = 0;
    for (int i = 0; i < 3; i++)
        if (t->hi[i] - t->lo[i] > longest) longest = t->hi[i] - t->lo[i];
    double m = longest / opt->cells; /* the paper's cell size */
    for (int f = 0; f < VXT_FACES; f++)
        for (int e = 0; e < 2; e++) {
            double c = floor(t->faces[f].extent[e] / m + 0.5);
            VXT__FAIL_IF(!(c < 65537), diag, VXT_ERR_INVALID_ARG, "box: face %d axis %d gets %g cells", f, e,
                         c);
            uint32_t n = c < 1 ? 1 : (uint32_t)c;
            t->faces[f].grid[e] = opt->layout == VXT_LAYOUT_NODES ? n + 1 : n;
        }
    if (!opt->tile_cells) t->tile_cells = vxt__kind_for(opt->param)->default_tile(t);
    VXT__FAIL_IF(!vxt__texture_prepare(t), diag, VXT_ERR_INVALID_ARG, "texture geometry");
    return VXT_OK;
}

/* The calling thread's share of a run: rows until none is left, the progress
 * callback between them; then it waits for the workers, still reporting. */
static void run_caller(bake_job *job, const vxt_bake_options *opt) {
    for (;;) {
        if (opt->progress &&
            opt->progress(opt->progress_user, (double)atomic_load(&job->done) / (double)job->rows)) {
            atomic_store(&job->cancel, 1);
            break;
        }
        if (atomic_load(&job->cancel)) break;
        size_t row = atomic_fetch_add(&job->next, 1);
        if (row >= job->rows) break;
        bake_row(job, row);
        atomic_fetch_add(&job->done, 1);
    }
    while (opt->progress && !atomic_load(&job->cancel) && atomic_load(&job->done) < job->rows) {
        if (opt->progress(opt->progress_user, (double)atomic_load(&job->done) / (double)job->rows))
            atomic_store(&job->cancel, 1);
        else {
            struct timespec ts = {0, 20000000};
            nanosleep(&ts, NULL);
        }
    }
}

static vxt_result run_job(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt, uint64_t begin,
                          uint64_t end, float *dst, double profile_eps, vxt__profile *pdst, int radiance,
                          vxt_diag *diag) {
    int threads = opt->threads > 0 ? opt->threads : default_threads();
    if (threads > 256) threads = 256;
    bake_job *job = vxt__calloc(opt->alloc, 1, sizeof *job);
    VXT__FAIL_IF(!job, diag, VXT_ERR_NOMEM, "out of memory");
    job->kind = vxt__kind_of(t);
    if (job->kind->bake_begin(t, &job->ctx) != VXT_OK) {
        job->kind->bake_end(t, job->ctx);
        vxt__free(opt->alloc, job);
        return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory");
    }
    job->src = src;
    job->tex = t;
    job->begin = begin;
    job->end = end;
    job->dst = dst;
    job->profile_eps = profile_eps;
    job->pdst = pdst;
    job->radiance = radiance;
    job->emission = radiance ? opt->emission : NULL;
    job->dst_origin = vxt__cell_values_before(t, begin);
    for (int f = 0; f < VXT_FACES; f++)
        job->row_start[f + 1] = job->row_start[f] + t->faces[f].grid[1];
    job->rows = job->row_start[VXT_FACES];
    atomic_init(&job->next, 0);
    atomic_init(&job->done, 0);
    atomic_init(&job->cancel, 0);
    atomic_init(&job->nomem, 0);
    pthread_t tid[256];
    int started = 0;
    for (int i = 1; i < threads; i++) { /* if none starts, the caller bakes alone: slower, same bytes */
        if (pthread_create(&tid[started], NULL, worker, job) != 0) break;
        started++;
    }
    run_caller(job, opt);
    for (int i = 0; i < started; i++)
        pthread_join(tid[i], NULL);
    vxt_result r = VXT_OK;
    if (atomic_load(&job->cancel))
        r = vxt__fail(diag, VXT_ERR_CANCELLED, "bake cancelled by the progress callback");
    else if (atomic_load(&job->nomem))
        r = vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for a part's first tile row of profiles");
    else if (opt->progress)
        opt->progress(opt->progress_user, 1.0);
    job->kind->bake_end(t, job->ctx);
    vxt__free(opt->alloc, job);
    return r;
}

vxt_result vxt__bake_cells(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt, uint64_t begin,
                           uint64_t end, float *dst, vxt_diag *diag) {
    return run_job(src, t, opt, begin, end, dst, 0, NULL, 0, diag);
}

/* Profiles fit within profile_error, else the table budget (|dT| <= |dtau|
 * for a segment), else the measured default. */
double vxt__profile_budget(const vxt_bake_options *opt) {
    return opt->profile_error > 0 ? opt->profile_error
           : opt->max_error > 0   ? opt->max_error
                                  : VXT__PROFILE_DEFAULT_ERROR;
}

/* Only kinds that bake profiles (face pairs) take them. */
static vxt_result profiles_kind(const vxt_texture *t, vxt_diag *diag) {
    VXT__FAIL_IF(!vxt__kind_of(t)->bake_profiles, diag, VXT_ERR_INVALID_ARG,
                 "profiles: only face-pair tables (param pairs) store depth profiles, not %s",
                 vxt_param_name(t->param));
    return VXT_OK;
}

vxt_result vxt__bake_profile_cells(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt,
                                   uint64_t begin, uint64_t end, vxt__profile *dst, vxt_diag *diag) {
    VXT__FORWARD(profiles_kind(t, diag));
    return run_job(src, t, opt, begin, end, NULL, vxt__profile_budget(opt), dst, 0, diag);
}

vxt_result vxt__bake_profiles(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt,
                              vxt_diag *diag) {
    VXT__FORWARD(profiles_kind(t, diag));
    VXT__FORWARD(vxt__profiles_alloc(t, diag));
    t->profiles = 1;
    t->profile_error = vxt__profile_budget(opt);
    t->format_minor = vxt__format_minor(t);
    return vxt__bake_profile_cells(src, t, opt, 0, vxt__cell_count(t), NULL, diag);
}

/* Radiance tables of the light volume's light (format-spec 16), after it. */
vxt_result vxt__bake_radiance(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt,
                              vxt_diag *diag) {
    return vxt__bake_radiance_cells(src, t, opt, 0, vxt__cell_count(t), diag);
}

vxt_result vxt__bake_radiance_cells(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt,
                                    uint64_t begin, uint64_t end, vxt_diag *diag) {
    VXT__FAIL_IF(!vxt__kind_of(t)->bake_radiance || !t->light, diag, VXT_ERR_INVALID_ARG,
                 "radiance: needs face-pair tables and a light volume");
    VXT__FORWARD(vxt__radiance_alloc(t, opt, diag));
    t->format_minor = vxt__format_minor(t);
    return run_job(src, t, opt, begin, end, NULL, 0, NULL, 1, diag);
}

vxt_result vxt__bake_sketch(const vxt_source *src, vxt_texture *t, const vxt_bake_options *opt,
                            vxt_diag *diag) {
    VXT__FORWARD(vxt__sketch_bake(src, t, opt->sketch_cells, opt->threads, diag));
    t->format_minor = vxt__format_minor(t);
    return VXT_OK;
}

vxt_result vxt__bake_meta(vxt_texture *t, const vxt_bake_options *opt, int exact, vxt_diag *diag) {
    char buf[64];
    snprintf(buf, sizeof buf, "%d", opt->cells);
    vxt_result r = vxt_texture_set_meta(t, "vxt:bake.cells", buf);
    snprintf(buf, sizeof buf, "%d", opt->angles);
    if (r == VXT_OK && t->lv[0].na) r = vxt_texture_set_meta(t, "vxt:bake.angles", buf); /* directions */
    if (r == VXT_OK) r = vxt_texture_set_meta(t, "vxt:bake.integrator", exact ? "exact" : "gauss-legendre-4");
    if (r == VXT_OK) r = vxt_texture_set_meta(t, "vxt:bake.param", vxt_param_name(opt->param));
    if (r == VXT_OK)
        r = vxt_texture_set_meta(t, "vxt:bake.layout", opt->layout == VXT_LAYOUT_NODES ? "nodes" : "centres");
    VXT__FAIL_IF(r != VXT_OK, diag, r, "out of memory for metadata");
    return VXT_OK;
}

vxt_result vxt__bake_fixed(const vxt_source *src, const vxt_bake_options *opt, vxt_texture **out,
                           vxt_diag *diag) {
    vxt_texture *t;
    VXT__FAIL_IF(vxt__texture_new(opt->alloc, &t) != VXT_OK, diag, VXT_ERR_NOMEM, "out of memory");
    vxt_result r = vxt__bake_geometry(t, src, opt, diag);
    if (r == VXT_OK) r = vxt__texture_alloc_tables(t, diag);
    if (r == VXT_OK) r = vxt__bake_cells(src, t, opt, 0, vxt__cell_count(t), NULL, diag);
    if (r == VXT_OK && opt->profiles) r = vxt__bake_profiles(src, t, opt, diag);
    if (r == VXT_OK && opt->sketch_cells > 0) r = vxt__bake_sketch(src, t, opt, diag);
    if (r == VXT_OK && opt->light_cells > 0) r = vxt__bake_light(src, t, opt, diag);
    if (r == VXT_OK && opt->radiance) r = vxt__bake_radiance(src, t, opt, diag);
    if (r == VXT_OK) r = vxt__build_levels(t, opt->levels, diag);
    if (r == VXT_OK) r = vxt__bake_meta(t, opt, src->integrate != NULL, diag);
    if (r != VXT_OK) {
        vxt_texture_free(t);
        return r;
    }
    *out = t;
    return VXT_OK;
}
