/* Levels, streaming and random access, measured (issue 6):
 *   1. bytes read, and time, to answer a view that sees one face, against the
 *      file size (lazy open from a read callback that counts);
 *   2. the error of a stream after 5 .. 100 % of the file's bytes;
 *   3. distant views covering about 64, 256 and 1024 pixels: image error against a
 *      supersampled exact render and bytes touched, with and without footprint
 *      lookups.
 * usage: vxt_bench_levels OUT.md [--data DIR] [--scene FILE] [--quick] */
#include "vxt.h"

#include "../tools/stats.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct subject {
    const char *label;
    vxt_source src; /* exact integral: the reference */
    void *file;
    size_t size;
    double lo[3], hi[3];
} subject;

typedef struct counting {
    const unsigned char *p;
    size_t n;
    uint64_t bytes;
    size_t reads;
} counting;

static size_t count_read(void *user, uint64_t off, void *dst, size_t size) {
    counting *c = user;
    if (off > c->n || size > c->n - off) return 0;
    memcpy(dst, c->p + off, size);
    c->reads++;
    c->bytes += size;
    return size;
}

static vxt_texture *open_lazy(const subject *s, counting *c) {
    memset(c, 0, sizeof *c);
    c->p = s->file;
    c->n = s->size;
    vxt_open_options o;
    vxt_open_options_init(&o);
    o.lazy = 1;
    vxt_texture *t = NULL;
    vxt_diag d;
    if (vxt_open_callbacks(count_read, c, s->size, &o, &t, &d) != VXT_OK) {
        fprintf(stderr, "vxt_bench_levels: %s\n", d.message);
        exit(1);
    }
    return t;
}

typedef struct cam {
    double eye[3], fwd[3], right[3], up[3], tanh;
    int w;
} cam;

static void cam_ray(const cam *c, double px, double py, double d[3]) {
    double sx = (2 * px / c->w - 1) * c->tanh, sy = (1 - 2 * py / c->w) * c->tanh;
    double l = 0;
    for (int i = 0; i < 3; i++) {
        d[i] = c->fwd[i] + sx * c->right[i] + sy * c->up[i];
        l += d[i] * d[i];
    }
    for (int i = 0; i < 3; i++)
        d[i] /= sqrt(l);
}

/* A camera on the -z side looking at the box centre along +z. */
static cam look(const subject *s, double dist, double fov_deg, int w) {
    cam c;
    memset(&c, 0, sizeof c);
    double ctr[3];
    for (int i = 0; i < 3; i++)
        ctr[i] = 0.5 * (s->lo[i] + s->hi[i]);
    c.eye[0] = ctr[0];
    c.eye[1] = ctr[1];
    c.eye[2] = s->lo[2] - dist;
    c.fwd[2] = 1;
    c.right[0] = 1;
    c.up[1] = 1;
    c.tanh = tan(0.5 * fov_deg * M_PI / 180);
    c.w = w;
    return c;
}

/* Bytes and time to render a view that sees only face 4 (z = min), lazily. */
static void one_face(FILE *md, const subject *s, int footprint) {
    double ext = s->hi[0] - s->lo[0] > s->hi[1] - s->lo[1] ? s->hi[0] - s->lo[0] : s->hi[1] - s->lo[1];
    /* far enough that every ray meeting the box enters through z = min */
    double dist = 4 * ext;
    cam c = look(s, dist, 2 * atan(0.5 * ext / dist) * 180 / M_PI, 256);
    counting cnt;
    double t0 = tool_now_s();
    vxt_texture *t = open_lazy(s, &cnt);
    double t_open = tool_now_s() - t0;
    uint64_t open_bytes = cnt.bytes;
    int other = 0, hits = 0;
    double spread = 2 * c.tanh / c.w;
    t0 = tool_now_s();
    for (int y = 0; y < c.w; y++)
        for (int x = 0; x < c.w; x++) {
            double d[3];
            cam_ray(&c, x + 0.5, y + 0.5, d);
            vxt_hit h = {.struct_size = sizeof h};
            if (footprint)
                vxt_trace_footprint(t, c.eye, d, 0, spread, &h);
            else
                vxt_trace(t, c.eye, d, &h);
            if (h.face >= 0) hits++;
            if (h.face >= 0 && h.face != 4) other++;
        }
    double t_view = tool_now_s() - t0;
    vxt_io_stats io = {.struct_size = sizeof io};
    vxt_texture_io_stats(t, &io);
    /* the same view from a whole-file open, for the time */
    t0 = tool_now_s();
    vxt_texture *whole = NULL;
    vxt_open_memory(s->file, s->size, NULL, &whole, NULL);
    double t_whole = tool_now_s() - t0;
    vxt_texture_free(whole);
    fprintf(md, "| %s | %s | %zu | %llu | %llu (%.1f %%) | %llu of %zu | %.1f + %.1f | %.1f | %d |\n",
            s->label, footprint ? "footprint" : "level 0", s->size, (unsigned long long)open_bytes,
            (unsigned long long)cnt.bytes, 100.0 * (double)cnt.bytes / (double)s->size,
            (unsigned long long)io.chunks_fetched, vxt_texture_chunk_count(t), 1e3 * t_open, 1e3 * t_view,
            1e3 * t_whole, other);
    (void)hits;
    vxt_texture_free(t);
}

/* The stream's answers after a prefix of the file. */
static void prefixes(FILE *md, const subject *s, size_t nrays) {
    vxt_texture *whole = NULL;
    vxt_open_memory(s->file, s->size, NULL, &whole, NULL);
    double *o = malloc(nrays * 3 * sizeof(double)), *d = malloc(nrays * 3 * sizeof(double));
    double *ref = malloc(nrays * sizeof(double)), *fin = malloc(nrays * sizeof(double));
    double *e1 = malloc(nrays * sizeof(double)), *e2 = malloc(nrays * sizeof(double));
    uint64_t rng = 42;
    for (size_t i = 0; i < nrays; i++) {
        vxt_random_line(&rng, s->lo, s->hi, o + 3 * i, d + 3 * i);
        ref[i] = exp(-vxt_source_integrate(&s->src, o + 3 * i, d + 3 * i, 0, INFINITY));
        fin[i] = exp(-vxt_trace(whole, o + 3 * i, d + 3 * i, NULL));
    }
    static const double frac[] = {0.02, 0.05, 0.10, 0.25, 0.50, 0.75, 1.0};
    for (int k = 0; k < 7; k++) {
        size_t cut = (size_t)(frac[k] * (double)s->size);
        vxt_stream *st;
        vxt_stream_create(NULL, &st, NULL);
        double t0 = tool_now_s();
        vxt_stream_feed(st, s->file, cut, NULL);
        double tf = tool_now_s() - t0;
        vxt_stream_status ss = {.struct_size = sizeof ss};
        vxt_stream_get_status(st, &ss);
        const vxt_texture *t = vxt_stream_texture(st);
        size_t nodata = 0, lvl0 = 0;
        for (size_t i = 0; i < nrays && t; i++) {
            vxt_hit h = {.struct_size = sizeof h};
            double T = exp(-vxt_trace(t, o + 3 * i, d + 3 * i, &h));
            nodata += (h.flags & VXT_HIT_NODATA) != 0;
            lvl0 += h.face >= 0 && h.level == 0;
            e1[i] = T - ref[i];
            e2[i] = T - fin[i];
        }
        tool_errstats a, b;
        tool_errstats_compute(e1, nrays, &a);
        tool_errstats_compute(e2, nrays, &b);
        fprintf(md,
                "| %s | %.0f %% (%zu B) | %.1f | %zu of %zu | %d | %.1f %% | %.1f %% | %.4f / %.4f | %.4f / "
                "%.4f |\n",
                s->label, 100 * frac[k], cut, 1e3 * tf, ss.chunks_done, ss.chunk_count, ss.finest_complete,
                100.0 * (double)lvl0 / (double)nrays, 100.0 * (double)nodata / (double)nrays, a.rms, a.p99,
                b.rms, b.p99);
        vxt_stream_free(st);
    }
    free(o);
    free(d);
    free(ref);
    free(fin);
    free(e1);
    free(e2);
    vxt_texture_free(whole);
}

/* A distant view from below: w x w pixels, the box's z = min face about `area`
 * pixels of the image. */
static void distant(FILE *md, const subject *s, int area, int w, int spp) {
    double ex = s->hi[0] - s->lo[0], ey = s->hi[1] - s->lo[1];
    double fov = 30, tanh = tan(0.5 * fov * M_PI / 180);
    /* at distance D a pixel is 2 tanh D / w wide: the face covers ex ey / pixel^2 pixels */
    double dist = sqrt(ex * ey / area) * w / (2 * tanh);
    double ext = ex > ey ? ex : ey;
    cam c = look(s, dist, fov, w);
    size_t np = (size_t)w * w;
    double *ref = malloc(np * sizeof(double));
    int covered = 0;
    for (int y = 0; y < w; y++)
        for (int x = 0; x < w; x++) {
            double sum = 0, d[3];
            for (int q = 0; q < spp * spp; q++) {
                cam_ray(&c, x + (q % spp + 0.5) / spp, y + (q / spp + 0.5) / spp, d);
                sum += exp(-vxt_source_integrate(&s->src, c.eye, d, 0, INFINITY));
            }
            ref[(size_t)y * w + x] = sum / (spp * spp);
        }
    for (int fp = 0; fp < 2; fp++) {
        counting cnt;
        vxt_texture *t = open_lazy(s, &cnt);
        uint64_t open_bytes = cnt.bytes;
        double se = 0, mx = 0, lev = 0;
        int hit = 0;
        double t0 = tool_now_s();
        for (int y = 0; y < w; y++)
            for (int x = 0; x < w; x++) {
                double d[3];
                cam_ray(&c, x + 0.5, y + 0.5, d);
                vxt_hit h = {.struct_size = sizeof h};
                double tau =
                    fp ? vxt_trace_footprint(t, c.eye, d, 0, 2 * tanh / w, &h) : vxt_trace(t, c.eye, d, &h);
                double e = exp(-tau) - ref[(size_t)y * w + x];
                se += e * e;
                if (fabs(e) > mx) mx = fabs(e);
                if (h.face >= 0) {
                    hit++;
                    lev += h.level;
                }
            }
        double tv = tool_now_s() - t0;
        if (!fp) covered = hit;
        double rmse = sqrt(se / (double)np);
        vxt_io_stats io = {.struct_size = sizeof io};
        vxt_texture_io_stats(t, &io);
        fprintf(
            md,
            "| %s | %d px (%.0f box widths away) | %s | %.2f | %.5f | %.4f | %.1f | %llu | %llu | %.2f |\n",
            s->label, covered, dist / ext, fp ? "footprint" : "level 0", hit ? lev / hit : 0.0, rmse, mx,
            rmse > 0 ? 20 * log10(1 / rmse) : INFINITY, (unsigned long long)(cnt.bytes - open_bytes),
            (unsigned long long)io.chunks_fetched, 1e3 * tv);
        vxt_texture_free(t);
    }
    free(ref);
}

static int bake_subject(subject *s, int cells, int angles, double max_error) {
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.param = angles ? VXT_PARAM_HEMIOCT : VXT_PARAM_PAIRS; /* angles 0: face pairs */
    o.cells = cells;
    o.angles = angles ? angles : 16;
    o.max_error = max_error;
    vxt_texture *t = NULL;
    vxt_diag d;
    double t0 = tool_now_s();
    if (vxt_bake(&s->src, &o, &t, &d) != VXT_OK) {
        fprintf(stderr, "vxt_bench_levels: bake: %s\n", d.message);
        return -1;
    }
    if (vxt_write_memory(t, &s->file, &s->size, &d) != VXT_OK) return -1;
    fprintf(stderr, "vxt_bench_levels: baked %s in %.1f s, %zu bytes\n", s->label, tool_now_s() - t0,
            s->size);
    memcpy(s->lo, s->src.box_min, sizeof s->lo);
    memcpy(s->hi, s->src.box_max, sizeof s->hi);
    vxt_texture_free(t);
    return 0;
}

/* The subjects: the Gaussian cloud flat and coded, the Disney cloud if it is
 * there; returns how many baked. */
static int make_subjects(const vxt_scene *sc, const char *data, int angles, subject subs[3],
                         vxt_volume **vol) {
    int ns = 0;
    vxt_diag d;
    memset(subs, 0, 3 * sizeof *subs);
    subs[ns].label = "Gaussian cloud, flat";
    vxt_source_from_scene(sc, &subs[ns].src);
    if (bake_subject(&subs[ns], 32, angles, 0) == 0) ns++;
    subs[ns].label = "Gaussian cloud, quadtree E=0.01";
    vxt_source_from_scene(sc, &subs[ns].src);
    if (bake_subject(&subs[ns], 32, angles, 0.01) == 0) ns++;
    char path[1024];
    snprintf(path, sizeof path, "%s/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr", data);
    vxt_volume_options vo;
    vxt_volume_options_init(&vo);
    vo.scale = 0.05;
    if (vxt_volume_load_nrrd(path, &vo, vol, &d) == VXT_OK) {
        subs[ns].label = "Disney cloud (scale 0.05), flat";
        vxt_source_from_volume(*vol, &subs[ns].src);
        if (bake_subject(&subs[ns], 32, angles, 0) == 0) ns++;
    } else {
        fprintf(stderr, "vxt_bench_levels: %s (Disney cloud skipped)\n", d.message);
    }
    return ns;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: vxt_bench_levels OUT.md [--data DIR] [--scene FILE] [--quick]\n");
        return 2;
    }
    const char *out = argv[1], *data = "../shared/data", *scene_path = "examples/cloud.scene";
    int quick = 0;
    for (int i = 2; i < argc; i++) {
        if (!strcmp(argv[i], "--data") && i + 1 < argc)
            data = argv[++i];
        else if (!strcmp(argv[i], "--scene") && i + 1 < argc)
            scene_path = argv[++i];
        else if (!strcmp(argv[i], "--quick"))
            quick = 1;
        else {
            fprintf(stderr, "vxt_bench_levels: unknown argument '%s'\n", argv[i]);
            return 2;
        }
    }
    vxt_scene *sc = NULL;
    vxt_diag d;
    vxt_scene_create(NULL, &sc);
    if (vxt_scene_load(sc, scene_path, &d) != VXT_OK) {
        fprintf(stderr, "vxt_bench_levels: %s\n", d.message);
        return 1;
    }
    subject subs[3];
    int angles = quick ? 17 : 33;
    vxt_volume *vol = NULL;
    int ns = make_subjects(sc, data, angles, subs, &vol);
    FILE *md = fopen(out, "w");
    if (!md) {
        perror(out);
        return 1;
    }
    fprintf(md,
            "# Levels, streaming and random access\n\n"
            "Reproduce: `scripts/bench.sh` (or `build/vxt_bench_levels bench/results/levels.md --data "
            "../shared/data`). Textures: 32 cells, %d x %d hemi-oct directions, default pyramid (5 levels), "
            "tiles of 16; one thread; times in ms on a shared VM (indicative).\n\n",
            angles, angles);
    fprintf(md,
            "## 1. A view that sees one face: bytes read\n\n"
            "256 x 256 camera rays from 4 box widths below face 4 (z = min), the box filling the view; lazy "
            "open from a read callback that counts. `open` = magic + header + blocks + index.\n\n"
            "| texture | lookups | file B | open B | read B (of file) | chunks | open + view ms | whole-file "
            "open ms | rays via other faces |\n|---|---|---|---|---|---|---|---|---|\n");
    for (int i = 0; i < ns; i++) {
        one_face(md, &subs[i], 0);
        one_face(md, &subs[i], 1);
    }
    size_t nrays = quick ? 20000 : 100000;
    fprintf(md,
            "\n## 2. A stream cut short: error after a prefix of the bytes\n\n"
            "%zu random lines (IUR) per row. `level 0` = rays answered by the finest level; `no data` = rays "
            "whose samples had not arrived at any level (tau = 0). |dT| rms / p99 against the exact integral "
            "and against the whole file's texture.\n\n"
            "| texture | prefix | feed ms | chunks | finest complete level | level 0 | no data | vs exact "
            "rms / p99 | vs whole file rms / p99 |\n|---|---|---|---|---|---|---|---|---|\n",
            nrays);
    for (int i = 0; i < ns; i++)
        prefixes(md, &subs[i], nrays);
    fprintf(
        md,
        "\n## 3. Distant views: footprint lookups against point lookups\n\n"
        "A 64 x 64 view (30 deg) from below, the box's near face about 16, 64, 256 and 1024 pixels of "
        "the image (4, 8, 16, 32 pixels across for a square face); reference: the exact integral, 8 x 8 rays "
        "a pixel, transmittance averaged. "
        "Lookups: one ray a pixel centre. `bytes` = chunk bytes the view read (lazy open; the open itself "
        "is in table 1).\n\n"
        "| texture | pixels covered | lookups | mean level | RMSE | max abs | PSNR dB | bytes | chunks | "
        "view ms |\n|---|---|---|---|---|---|---|---|---|---|\n");
    static const int covers[4] = {16, 64, 256, 1024};
    for (int i = 0; i < ns; i++)
        for (int k = 0; k < 4; k++)
            distant(md, &subs[i], covers[k], 64, quick ? 4 : 8);
    fclose(md);
    for (int i = 0; i < ns; i++)
        free(subs[i].file);
    vxt_volume_free(vol);
    vxt_scene_free(sc);
    printf("wrote %s\n", out);
    return 0;
}
