/* libFuzzer target: open arbitrary bytes as a .vxt file with limits taken from
 * the input's last bytes (libspng style), then exercise what a user would:
 * info, samples, lookups, traces, segments, rays from inside, footprint and
 * level lookups, sorted batches, the GPU export, a lazy read, a write/re-open
 * round trip that must reproduce every sample, face-pair tables held as
 * binary16 and in 8 bits, rays aimed at the box from every side, the interface around the
 * tables (metadata, chunks, names), the settings a user may change and a
 * stored rewrite with bytes changed.  The input's second-last byte picks the
 * costlier families. */
#define _GNU_SOURCE /* memfd_create */
#include "model.h" /* t->half, t->stored_only: the widening path and the writer's codec 0, as the tests set them */
#include "vxt.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static double unit(const uint8_t *p) {
    return (double)(p[0] | (p[1] << 8)) / 65535.0;
}

/* A world ray from 12 input bytes, starting anywhere within two box sizes. */
static void ray_from(const uint8_t *p, const vxt_info *in, double o[3], double d[3]) {
    for (int k = 0; k < 3; k++) {
        double c = 0.5 * (in->box_min[k] + in->box_max[k]), e = in->box_max[k] - in->box_min[k];
        o[k] = c + (unit(p + 1 + 2 * k) - 0.5) * 4 * e;
        d[k] = unit(p + 7 + 2 * k % 5) - 0.5;
    }
}

/* Lookups, traces, segments and shadow rays from 12-byte records of the
 * input: every answer finite and >= 0, a segment within its chord. */
static void queries(const vxt_texture *t, const vxt_info *in, const uint8_t *p, size_t left) {
    for (int i = 0; i < 64 && left >= 12; i++, p += 12, left -= 12) {
        int face = p[0] % 6;
        double u = unit(p + 1) * 1.2 - 0.1, v = unit(p + 3) * 1.2 - 0.1;
        double dl[3] = {unit(p + 5) * 2 - 1, unit(p + 7) * 2 - 1, unit(p + 9)};
        float x = vxt_lookup_dir(t, face, u * in->faces[face].extent[0], v * in->faces[face].extent[1], dl);
        if (!(x >= 0) || !isfinite(x)) abort(); /* stored values are finite and >= 0 */
        double o3[3], d3[3];
        ray_from(p, in, o3, d3);
        vxt_hit h = {.struct_size = sizeof h};
        double tau = vxt_trace(t, o3, d3, &h);
        if (!(tau >= 0) || !isfinite(tau) || tau != h.tau) abort();
        /* a segment's part of its chord (profiles, sketch or length share) lies in [0, chord] */
        double b3[3] = {o3[0] + 0.37 * d3[0], o3[1] + 0.37 * d3[1], o3[2] + 0.37 * d3[2]};
        double seg = vxt_trace_segment(t, o3, b3, &h);
        if (!(seg >= 0) || !isfinite(seg) || seg > h.tau_chord * (1 + 1e-6) + 1e-9) abort();
        if (in->light_nodes[0]) { /* toward the light of a light volume: finite, >= 0 */
            double lt = vxt_trace(t, o3, in->light_dir, NULL);
            if (!(lt >= 0) || !isfinite(lt)) abort();
        }
        x = vxt_lookup(t, face, 0, 0, (unit(p + 5) - 0.5) * 3.14159, (unit(p + 7) - 0.5) * 3.14159);
        if (!(x >= 0)) abort();
    }
}

/* Rays aimed at the box from every side (faces, edges, corners: the 26
 * directions of the unit cube), through its corners and edges exactly, and
 * lying in its face planes, shifted by a few input bytes: with a hit (lit
 * files: radiance), at a footprint, at a level, and toward the light from
 * inside.  The input's own rays mostly start in the box's header bytes and
 * miss; these reach every lookup path on any file that opens. */
static void aimed_queries(const vxt_texture *t, const vxt_info *in, const uint8_t *data, size_t size) {
    double c[3], e[3], ext = 0;
    for (int k = 0; k < 3; k++) {
        c[k] = 0.5 * (in->box_min[k] + in->box_max[k]);
        e[k] = in->box_max[k] - in->box_min[k];
        ext = e[k] > ext ? e[k] : ext;
    }
    int n = 0;
    for (int dz = -1; dz <= 1; dz++)
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++, n++) {
                if (!dx && !dy && !dz) continue;
                const uint8_t *p = data + (size_t)n * 5 % (size > 6 ? size - 6 : 1);
                double s[3] = {dx, dy, dz}, o[3], d[3], corner[3], o2[3], d2[3];
                for (int k = 0; k < 3; k++) {
                    o[k] = c[k] + 1.5 * s[k] * e[k] + (size > 6 ? (p[k] / 255.0 - 0.5) * 0.3 * e[k] : 0);
                    d[k] = c[k] - o[k];
                    corner[k] =
                        c[k] + 0.5 * s[k] * e[k]; /* a corner, an edge's midpoint or a face's centre */
                    o2[k] = corner[k] + 0.8 * s[k] * e[k] + (k == n % 3 ? 0.3 * e[k] : 0);
                    d2[k] = corner[k] - o2[k];
                }
                vxt_hit h = {.struct_size = sizeof h};
                for (int r = 0; r < 2; r++) {
                    double x = vxt_trace(t, r ? o2 : o, r ? d2 : d, &h);
                    if (!(x >= 0) || !isfinite(x) || x != h.tau) abort();
                    for (int ch = 0; ch < 3; ch++)
                        if (!(h.radiance[ch] >= 0) || !isfinite(h.radiance[ch])) abort();
                    x = vxt_trace_footprint(t, r ? o2 : o, r ? d2 : d, 0.02 * ext * (n % 4), 0.01 * (n % 3),
                                            &h);
                    if (!(x >= 0) || !isfinite(x)) abort();
                    x = vxt_trace_level(t, r ? o2 : o, r ? d2 : d, 0.25 * (n % 7), &h);
                    if (!(x >= 0) || !isfinite(x)) abort();
                }
                /* in the face plane of axis n % 3, along another axis */
                int a = n % 3, b = (a + 1 + (n / 3) % 2) % 3;
                double q[3] = {c[0], c[1], c[2]}, u[3] = {0, 0, 0};
                q[a] = dx > 0 ? in->box_max[a] : in->box_min[a];
                q[b] -= 2 * e[b];
                u[b] = 1;
                double x = vxt_trace(t, q, u, &h);
                if (!(x >= 0) || !isfinite(x)) abort();
                if (in->light_nodes[0]) { /* toward the light from inside, with a hit */
                    double m[3] = {c[0] + 0.2 * s[0] * e[0], c[1] + 0.2 * s[1] * e[1],
                                   c[2] + 0.2 * s[2] * e[2]};
                    x = vxt_trace(t, m, in->light_dir, &h);
                    if (!(x >= 0) || !isfinite(x)) abort();
                }
            }
}

/* The interface around the tables a user calls on any file: metadata, chunks
 * (each checked), I/O counters, names, sample positions and directions. */
static void api_calls(const vxt_texture *t, const vxt_info *in) {
    size_t nm = vxt_texture_meta_count(t);
    for (size_t i = 0; i < nm; i++) {
        const char *k = NULL, *v = NULL;
        vxt_texture_meta_at(t, i, &k, &v);
        if (!k || !v || !vxt_texture_meta(t, k)) abort();
    }
    if (vxt_texture_meta(t, "vxt:no-such-key") && !nm) abort();
    size_t nc = vxt_texture_chunk_count(t);
    for (size_t i = 0; i < nc && i < 64; i++) {
        vxt_chunk_info ci = {.struct_size = sizeof ci};
        if (vxt_texture_chunk(t, i, &ci) != VXT_OK) abort();
        vxt_diag d;
        vxt_result r = vxt_texture_check_chunk(t, i, &d);
        if (r != VXT_OK && (d.code != r || !d.message[0])) abort();
    }
    vxt_chunk_info past = {.struct_size = sizeof past};
    if (vxt_texture_chunk(t, nc, &past) == VXT_OK) abort();
    vxt_io_stats io = {.struct_size = sizeof io};
    if (vxt_texture_io_stats(t, &io) != VXT_OK) abort();
    int vmaj = 0, vmin = 0, vpat = 0, fmaj = 0, fmin = 0;
    if (!vxt_version(&vmaj, &vmin, &vpat, &fmaj, &fmin) || in->format_major > fmaj) abort();
    for (int r = VXT_OK; r <= VXT_ERR_PARSE + 1; r++) /* every code and one past: a name, never NULL */
        if (!vxt_strerror((vxt_result)r)[0]) abort();
    vxt_param pp;
    vxt_interp ip;
    vxt_error_metric em;
    if (vxt_param_from_name(vxt_param_name(in->param), &pp) != 0 || pp != in->param) abort(); /* 0: known */
    if (vxt_interp_from_name(vxt_interp_name(in->interp), &ip) != 0 || ip != in->interp) abort();
    if (vxt_error_metric_from_name(vxt_error_metric_name(in->error_metric), &em) != 0 ||
        em != in->error_metric)
        abort();
    for (uint32_t b = 0; b < in->angles[1] && b < 3; b++)
        for (uint32_t a = 0; a < in->angles[0] && a < 3; a++) {
            double dir[3], fa, fb;
            vxt_sample_direction(t, a, b, dir);
            if (!isfinite(dir[0] + dir[1] + dir[2])) abort();
            vxt_param_from_dir(in->param, in->angles[0], dir, &fa, &fb);
            vxt_param_to_dir(in->param, in->angles[0], fa, fb, dir);
        }
    for (int f = 0; f < 6; f++) {
        double uv[2];
        vxt_sample_position(t, f, in->faces[f].grid[0] - 1, in->faces[f].grid[1] - 1, uv);
        vxt_sample_position_at(t, in->level_count - 1, f, 0, 0, uv);
    }
}

/* Settings a user may change on an opened file (interpolation, oblique
 * exits, a transform, a budget for the next write): every answer still
 * finite and >= 0, and a rewrite under the budget opens again. */
static void settings(vxt_texture *t, const vxt_info *in, const vxt_open_options *o, const uint8_t *data,
                     size_t size) {
    vxt_texture_set_interp(t, in->interp == VXT_INTERP_CUBIC ? VXT_INTERP_BILINEAR : VXT_INTERP_CUBIC);
    vxt_texture_set_oblique_exits(t, !in->oblique_exits);
    const double m[12] = {0, -1.5, 0, 0.25, 1.5, 0, 0, -0.5, 0, 0, 1.5, 2};
    vxt_texture_set_transform(t, m);
    vxt_info w = {.struct_size = sizeof w};
    vxt_texture_info(t, &w);
    for (int i = 0; i < 16 && 12 * (size_t)(i + 1) <= size; i++) {
        double o3[3], d3[3];
        ray_from(data + 12 * i, &w, o3, d3);
        double x = vxt_trace(t, o3, d3, NULL);
        if (!(x >= 0) || !isfinite(x)) abort();
    }
    if (in->value_count > 200000) return; /* a budgeted rewrite codes every value */
    /* levels rebuilt from level 0 (a file with holes refuses: lines stored once) */
    vxt_diag dl;
    vxt_result rl = vxt_texture_build_levels(t, data[size / 4] & 3, &dl); /* 0: the default */
    if (rl != VXT_OK && (dl.code != rl || !dl.message[0])) abort();
    if (rl == VXT_OK && (data[size / 4] & 4) && size >= 12) { /* a bad count leaves one level that answers */
        if (vxt_texture_build_levels(t, 99, &dl) == VXT_OK || dl.code != VXT_ERR_INVALID_ARG) abort();
        vxt_info one = {.struct_size = sizeof one};
        vxt_texture_info(t, &one);
        double o3[3], d3[3];
        ray_from(data, &w, o3, d3);
        double x = vxt_trace(t, o3, d3, NULL);
        if (one.level_count != 1 || !(x >= 0) || !isfinite(x)) abort();
    }
    vxt_error_metric em = data[size / 2] & 1 ? VXT_ERROR_TAU : VXT_ERROR_TRANSMITTANCE;
    if (vxt_texture_set_error_budget(t, em, 0.01 + (data[size / 3] & 7) * 0.01) != VXT_OK) return;
    void *mem = NULL;
    size_t n = 0;
    if (vxt_write_memory(t, &mem, &n, NULL) != VXT_OK) return;
    vxt_texture *t2 = NULL;
    if (vxt_open_memory(mem, n, o, &t2, NULL) != VXT_OK) abort();
    vxt_texture_free(t2);
    free(mem);
}

/* A point inside the box from 6 input bytes. */
static void inside_from(const uint8_t *p, const vxt_info *in, double o[3]) {
    for (int k = 0; k < 3; k++)
        o[k] = in->box_min[k] + unit(p + 2 * k) * (in->box_max[k] - in->box_min[k]);
}

/* Rays from inside (profiles, sketch or the length's share), footprint and
 * level lookups, the light volume and the sketch at inside points, samples
 * at every level: every answer finite and >= 0 (NaN only where documented). */
static void inside_queries(const vxt_texture *t, const vxt_info *in, const uint8_t *p, size_t left) {
    for (int i = 0; i < 32 && left >= 12; i++, p += 12, left -= 12) {
        double o3[3], d3[3], far3[3];
        inside_from(p, in, o3);
        ray_from(p, in, far3, d3);
        vxt_hit h = {.struct_size = sizeof h};
        double x = vxt_trace(t, o3, d3, &h);
        if (!(x >= 0) || !isfinite(x) || x != h.tau) abort();
        x = vxt_trace_footprint(t, far3, d3, unit(p + 6) * 0.2, unit(p + 8) * 0.1, &h);
        if (!(x >= 0) || !isfinite(x) || !(h.level >= 0)) abort();
        x = vxt_trace_level(t, far3, d3, (p[10] % 9) * 0.5 - 0.5, NULL);
        if (!(x >= 0) || !isfinite(x)) abort();
        double lt = vxt_light_transmittance(t, o3), sk = vxt_sketch_density(t, o3);
        if (!(lt >= 0 && lt <= 1) || !(sk >= 0) || !isfinite(sk)) abort();
        vxt_level_info li = {.struct_size = sizeof li};
        int l = p[11] % (in->level_count + 1), face = p[0] % 6, g = p[4] % 6;
        if (vxt_texture_level(t, l, &li) != VXT_OK) continue; /* l == level_count: out of range */
        if (!li.grid[face][0] || !li.grid[face][1] || !li.grid[g][0] || !li.grid[g][1]) abort();
        uint32_t j = p[1] % li.grid[face][0], k = p[2] % li.grid[face][1];
        float v = vxt_sample_at(t, l, face, j, k, p[3], 0);
        if (v < 0) abort(); /* NaN where the index is past the run */
        v = vxt_sample_line(t, l, face, j, k, g, p[5] % li.grid[g][0], p[6] % li.grid[g][1]);
        if (v < 0) abort();
    }
}

/* Batches big enough to sort (1024 rays or more) answer as single calls, bit
 * for bit: rays and segments, from the input's records cycled and shifted;
 * a lit file's lit batch as lit hits (tau and radiance). */
static void batches(const vxt_texture *t, const vxt_info *in, const uint8_t *data, size_t size) {
    enum { N = 1100 };
    size_t recs = size / 12;
    if (recs == 0) return;
    double *o = malloc(3 * N * sizeof *o), *d = malloc(3 * N * sizeof *d), *b = malloc(3 * N * sizeof *b);
    double *tau = malloc(N * sizeof *tau), *tr = malloc(N * sizeof *tr);
    if (!o || !d || !b || !tau || !tr) abort();
    for (size_t i = 0; i < N; i++) {
        ray_from(data + 12 * (i % recs), in, o + 3 * i, d + 3 * i);
        for (int k = 0; k < 3; k++) { /* different rays from one record */
            d[3 * i + k] += 0.001 * (double)(i / recs) * (k + 1);
            b[3 * i + k] = o[3 * i + k] + (0.2 + 0.6 * unit(data + 12 * (i % recs) + 4)) * d[3 * i + k];
        }
    }
    vxt_trace_batch(t, N, o, d, tau, tr);
    for (size_t i = 0; i < N; i += 7)
        if (tau[i] != vxt_trace(t, o + 3 * i, d + 3 * i, NULL) || tr[i] != exp(-tau[i])) abort();
    vxt_trace_segment_batch(t, N, o, b, tau, NULL);
    for (size_t i = 0; i < N; i += 7)
        if (tau[i] != vxt_trace_segment(t, o + 3 * i, b + 3 * i, NULL)) abort();
    if (in->radiance) { /* a lit batch: each ray's tau and radiance a lit hit's (b holds 3N) */
        vxt_trace_batch_lit(t, N, o, d, tau, b);
        for (size_t i = 0; i < N; i += 7) {
            vxt_hit h = {.struct_size = sizeof h};
            double one = vxt_trace(t, o + 3 * i, d + 3 * i, &h);
            if (memcmp(&one, &tau[i], sizeof one) || memcmp(h.radiance, b + 3 * i, sizeof h.radiance))
                abort();
        }
    }
    free(o), free(d), free(b), free(tau), free(tr);
}

/* The GPU export of every level, both sample types, within a size bound. */
static void exports(const vxt_texture *t, const vxt_info *in) {
    for (int l = 0; l < in->level_count; l++) {
        vxt_export_layout lay = {.struct_size = sizeof lay};
        if (vxt_export_layout_of(t, l, &lay, NULL) != VXT_OK) continue;
        for (int ty = VXT_SAMPLE_F32; ty <= VXT_SAMPLE_F16; ty++) {
            size_t n = vxt_export_size(&lay, (vxt_sample_type)ty);
            if (n == 0 || n > ((size_t)64 << 20)) continue;
            void *buf = malloc(n);
            if (!buf) continue;
            vxt_result r = vxt_export_tables(t, l, (vxt_sample_type)ty, buf, n, NULL);
            if (r != VXT_OK && r != VXT_ERR_UNSUPPORTED && r != VXT_ERR_NOMEM) abort();
            free(buf);
            if (l > 0 || n > ((size_t)32 << 20)) continue;
            /* the radiance tables in level 0's layout: refused exactly when there are none */
            buf = malloc(2 * n);
            if (!buf) continue;
            r = vxt_export_radiance(t, (vxt_sample_type)ty, buf, 2 * n, NULL);
            if ((r == VXT_OK) != (in->radiance != 0)) abort();
            r = vxt_export_emission(t, (vxt_sample_type)ty, buf, 2 * n, NULL); /* the same for emission */
            if ((r == VXT_OK) != (in->emission != 0)) abort();
            free(buf);
        }
    }
}

/* A read callback over the input that fails past `cut` bytes (an input cut
 * off, a disk error): a lazy texture meets it when it fetches a chunk. */
typedef struct cut_input {
    const uint8_t *data;
    size_t size, cut;
} cut_input;

static size_t cut_read(void *user, uint64_t off, void *dst, size_t n) {
    const cut_input *c = user;
    if (off >= c->cut) return 0;
    size_t m = c->cut - off < n ? (size_t)(c->cut - off) : n;
    memcpy(dst, c->data + off, m);
    return m;
}

/* A lazy file's chunks checked one by one (fetched, maybe evicted), its
 * segments through lazily fetched profiles, and what it has read. */
static void lazy_chunks(const vxt_texture *z, const vxt_info *in, const uint8_t *data, size_t size) {
    size_t nc = vxt_texture_chunk_count(z);
    for (size_t i = 0; i < nc && i < 16; i++) {
        vxt_diag dc;
        vxt_result rc = vxt_texture_check_chunk(z, i, &dc);
        if (rc != VXT_OK && (dc.code != rc || !dc.message[0])) abort();
    }
    for (int i = 0; i < 8 && 12 * (size_t)(i + 1) <= size; i++) {
        double a3[3], b3[3];
        inside_from(data + 12 * i, in, a3);
        inside_from(data + 12 * i + 6, in, b3);
        vxt_hit h = {.struct_size = sizeof h};
        double y = vxt_trace_segment(z, a3, b3, &h);
        if (!(y >= 0) || !isfinite(y)) abort();
    }
    vxt_io_stats io = {.struct_size = sizeof io};
    if (vxt_texture_io_stats(z, &io) != VXT_OK) abort(); /* re-fetches count again: no bound by size */
}

/* Opened lazily (with mode bit 8 a one-chunk cache, so chunks are evicted and fetched again), the
 * file answers as when read whole, bit for bit; from a callback whose reads
 * fail part-way, every answer is finite and >= 0, or NaN where no level's
 * chunk could be fetched, and then the texture's status names the failed read
 * (vxt_texture_status, as the header documents). */
static void lazy_answers(const vxt_texture *t, const vxt_info *in, const vxt_open_options *o,
                         const uint8_t *data, size_t size, uint8_t mode) {
    vxt_open_options lo = *o;
    lo.lazy = 1;
    lo.cache_bytes = (mode & 8) ? 1 : (uint64_t)1 << 22; /* 1: a chunk at a time, evicted and fetched again */
    cut_input cut = {data, size, size / 2 + (size_t)data[size / 3] * size / 512};
    vxt_texture *c = NULL;
    if (vxt_open_callbacks(cut_read, &cut, size, &lo, &c, NULL) == VXT_OK) {
        for (int i = 0; i < 32 && 12 * (size_t)(i + 1) <= size; i++) {
            double o3[3], d3[3];
            ray_from(data + 12 * i, in, o3, d3);
            vxt_hit h = {.struct_size = sizeof h};
            double y = vxt_trace(c, o3, d3, &h);
            if (isnan(y)) {
                vxt_diag ds;
                if (!(h.flags & VXT_HIT_NODATA) || vxt_texture_status(c, &ds) != VXT_ERR_IO || !ds.message[0])
                    abort();
                continue;
            }
            if (!(y >= 0) || !isfinite(y)) abort();
        }
        vxt_texture_free(c);
    }
#if defined(__linux__)
    /* by path, mapped (lazy) and read whole: the file reader's own paths */
    int fd = memfd_create("vxt-fuzz", 0);
    if (fd >= 0 && write(fd, data, size) == (ssize_t)size) {
        char path[64];
        snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
        for (int lazy = 0; lazy < 2; lazy++) {
            vxt_open_options fo = *o;
            fo.lazy = lazy;
            vxt_texture *f = NULL;
            if (vxt_open_file(path, &fo, &f, NULL) != VXT_OK) continue;
            double o3[3], d3[3];
            ray_from(data, in, o3, d3);
            double y = vxt_trace(f, o3, d3, NULL);
            if (!(y >= 0) || !isfinite(y)) abort();
            vxt_texture_free(f);
        }
    }
    if (fd >= 0) close(fd);
#endif
    vxt_texture *z = NULL;
    if (vxt_open_memory(data, size, &lo, &z, NULL) != VXT_OK) return; /* lazy reads refuse some files */
    lazy_chunks(z, in, data, size);
    for (int i = 0; i < 32 && 12 * (size_t)(i + 1) <= size; i++) {
        double o3[3], d3[3];
        ray_from(data + 12 * i, in, o3, d3);
        vxt_hit ha = {.struct_size = sizeof ha}, hb = {.struct_size = sizeof hb};
        double x = vxt_trace(t, o3, d3, &ha), y = vxt_trace(z, o3, d3, &hb);
        /* a chunk that fails to decode when fetched: that ray's answer from a coarser level, or none */
        if (x != y && !(hb.flags & (VXT_HIT_NODATA | VXT_HIT_COARSER))) abort();
        if (!(y >= 0) || !isfinite(y)) abort();
    }
    vxt_texture_free(z);
}

/* A rewritten file answers as the original: every sample (flat tables
 * exactly, coded ones within their budget), or, for files storing each line
 * once (arbitrary values where no lookup reads; a rewrite zeroes them), what
 * lookups answer. */
static void same_answers(const vxt_texture *t, const vxt_texture *t2, const vxt_info *in, const uint8_t *data,
                         size_t size) {
    for (int i = 0; in->lines_once && i < 64 && 12 * (size_t)(i + 1) <= size; i++) {
        double o3[3], d3[3];
        ray_from(data + 12 * i, in, o3, d3);
        double x = vxt_trace(t, o3, d3, NULL), y = vxt_trace(t2, o3, d3, NULL);
        /* a lookup blends samples with weights of absolute sum <= 1.25^2 */
        double e = fabs(exp(-x) - exp(-y));
        if (in->max_error > 0 ? !(e <= 1.6 * in->max_error + 1e-6) : x != y) abort();
    }
    for (int f = 0; f < 6 && !in->lines_once; f++)
        for (uint32_t k = 0; k < in->faces[f].grid[1]; k++)
            for (uint32_t j = 0; j < in->faces[f].grid[0]; j++)
                for (uint32_t b = 0; b < in->angles[1]; b++)
                    for (uint32_t a = 0; a < in->angles[0]; a++) {
                        double x = vxt_sample(t, f, j, k, a, b), y = vxt_sample(t2, f, j, k, a, b);
                        double e = in->error_metric == VXT_ERROR_TAU ? fabs(x - y) : fabs(exp(-x) - exp(-y));
                        if (in->max_error > 0 ? !(e <= in->max_error * (1 + 1e-6)) : x != y) abort();
                    }
}

/* Every face's first and last samples of level 0, and a segment through the
 * box: the held texture's finite and >= 0, within `bound` of the float32
 * one's where t is given (the segment may read depth profiles over held values). */
static void held_samples(const vxt_texture *t, const vxt_texture *h, const vxt_info *in, double bound) {
    for (int f = 0; f < 6; f++) {
        uint32_t J = in->faces[f].grid[0], K = in->faces[f].grid[1];
        uint32_t n = (uint32_t)(in->values_per_sample[f] < 4096 ? in->values_per_sample[f] : 4096);
        for (uint32_t a = 0; a < n; a += 1 + n / 16) {
            double y = vxt_sample(h, f, J - 1, K - 1, a, 0), w = vxt_sample(h, f, 0, 0, a, 0);
            if (!(y >= 0) || !(w >= 0) || !isfinite(y) || !isfinite(w)) abort();
            if (!t) continue;
            double x = vxt_sample(t, f, J - 1, K - 1, a, 0), z = vxt_sample(t, f, 0, 0, a, 0);
            if (!(fabs(x - y) <= bound * (1 + 1e-5)) || !(fabs(z - w) <= bound * (1 + 1e-5))) abort();
        }
    }
    double a[3], b[3];
    for (int k = 0; k < 3; k++) {
        a[k] = in->box_min[k] + 0.3 * (in->box_max[k] - in->box_min[k]);
        b[k] = in->box_min[k] + (0.8 - 0.1 * k) * (in->box_max[k] - in->box_min[k]);
    }
    double s = vxt_trace_segment(h, a, b, NULL);
    if (!(s >= 0) || !isfinite(s)) abort();
}

/* Held as binary16: lookups still finite and >= 0, a batch as single calls,
 * and (where the CPU has F16C) the integer widening path answering the same
 * bits, on the input's rays and on rays through the box's centre. */
static void half_tables(vxt_texture *t, const vxt_info *in, const uint8_t *data, size_t size) {
    vxt_result r = vxt_texture_hold_half(t, NULL);
    if (r != VXT_OK && r != VXT_ERR_NOMEM) abort();
    double o3[3 * 96], d3[3 * 96], tb[96], ts[96];
    size_t m = 0;
    for (; r == VXT_OK && m < 64 && 12 * (m + 1) <= size; m++)
        ray_from(data + 12 * m, in, o3 + 3 * m, d3 + 3 * m);
    for (size_t i = 0; r == VXT_OK && i < 32; i++, m++) /* aimed: most input rays miss */
        for (int k = 0; k < 3; k++) {
            double c = 0.5 * (in->box_min[k] + in->box_max[k]), e = in->box_max[k] - in->box_min[k];
            double dk = ((i * 7 + (size_t)k * 3) % 11) / 5.0 - 1 + 0.01 * k;
            o3[3 * m + k] = c - 3 * e * dk;
            d3[3 * m + k] = dk + (i < size ? data[i] : 0) / 2048.0;
        }
    vxt_trace_batch(t, m, o3, d3, tb, NULL);
    for (size_t i = 0; i < m; i++) {
        ts[i] = vxt_trace(t, o3 + 3 * i, d3 + 3 * i, NULL);
        if (!(ts[i] >= 0) || !isfinite(ts[i]) || ts[i] != tb[i]) abort();
    }
    if (r == VXT_OK) {
        vxt_info hi = {.struct_size = sizeof hi};
        vxt_texture_info(t, &hi);
        if (hi.resident != VXT_RESIDENT_F16 || !(hi.resident_max_dt >= 0)) abort();
        held_samples(NULL, t, in, 0);
    }
    if (r == VXT_OK && t->half == VXT__HALF_F16C) {
        t->half = VXT__HALF_SOFT;
        for (size_t i = 0; i < m; i++)
            if (memcmp(&ts[i], &(double){vxt_trace(t, o3 + 3 * i, d3 + 3 * i, NULL)}, sizeof ts[i]) != 0)
                abort();
        t->half = VXT__HALF_F16C;
    }
}

/* Read again with its tables held in 8 bits: every answer finite and >= 0,
 * within the kernel's weight sum (1.25^4) times the largest change holding
 * reports of the float32 answer, and a batch as single calls. */
static void q8_tables(const vxt_texture *t, const vxt_info *in, const void *mem, size_t n,
                      const uint8_t *data, size_t size) {
    vxt_open_options o;
    vxt_open_options_init(&o);
    o.resident = VXT_RESIDENT_Q8;
    vxt_texture *q = NULL;
    vxt_result r = vxt_open_memory(mem, n, &o, &q, NULL);
    if (r == VXT_ERR_NOMEM) return;
    if (r != VXT_OK) abort();
    vxt_info qi = {.struct_size = sizeof qi};
    vxt_texture_info(q, &qi);
    if (qi.resident != VXT_RESIDENT_Q8 || !(qi.resident_max_dtau >= 0) ||
        strcmp(vxt_resident_name(qi.resident), "q8"))
        abort();
    held_samples(t, q, in, qi.resident_max_dtau);
    double o3[3 * 64], d3[3 * 64], tb[64], bound = 2.45 * qi.resident_max_dtau;
    size_t m = 0;
    for (; m < 64 && 12 * (m + 1) <= size; m++)
        ray_from(data + 12 * m, in, o3 + 3 * m, d3 + 3 * m);
    vxt_trace_batch(q, m, o3, d3, tb, NULL);
    for (size_t i = 0; i < m; i++) {
        double x = vxt_trace(q, o3 + 3 * i, d3 + 3 * i, NULL), y = vxt_trace(t, o3 + 3 * i, d3 + 3 * i, NULL);
        if (!(x >= 0) || !isfinite(x) || x != tb[i]) abort();
        if (!(fabs(x - y) <= bound * (1 + 1e-5) + 1e-6 * y)) abort();
    }
    vxt_texture_free(q);
}

/* Rewritten with its flat chunks stored as they are (codec 0, as the test
 * vectors' writer does), then up to 16 bytes of one chunk's payload changed
 * (the fuzz build accepts the stale CRC): a stored chunk of any file's shape,
 * binary16 or float32, decoded from arbitrary bytes -- refused with a message,
 * or answering finite values >= 0.  Which chunk: the input's third-last byte;
 * which bytes and how: the input's chunk CRCs, the bytes of a file a fuzzer
 * may change without its being refused. */
static void stored_flips(vxt_texture *t, const vxt_info *in, const uint8_t *data, size_t size) {
    void *mem = NULL;
    size_t n = 0;
    t->stored_only = 1;
    vxt_result r = vxt_write_memory(t, &mem, &n, NULL);
    t->stored_only = 0;
    if (r != VXT_OK) return;
    vxt_texture *s = NULL;
    vxt_open_options o;
    vxt_open_options_init(&o);
    if (vxt_open_memory(mem, n, &o, &s, NULL) != VXT_OK) abort();
    size_t count = vxt_texture_chunk_count(s);
    vxt_chunk_info c = {.struct_size = sizeof c}, k = c;
    if (count && size >= 3 && vxt_texture_chunk(s, data[size - 3] % count, &c) == VXT_OK && c.stored_size) {
        uint8_t *b = mem;
        for (size_t i = 0; i < count && i < 8 && vxt_texture_chunk(t, i, &k) == VXT_OK; i++) {
            b[c.offset + 32 + (k.crc & 0xffff) % c.stored_size] ^= (uint8_t)(k.crc >> 24 | 1);
            b[c.offset + 32 + (k.crc >> 8 & 0xffff) % c.stored_size] ^= (uint8_t)(k.crc | 0x80);
        }
        /* binary16 stored: the first table's values are as they are (filter 1 subtracts the
         * table before), its high bytes the second plane -- value 0 made subnormal, and with
         * the input's fourth-last byte odd value 1 infinite or NaN */
        size_t plane = c.stored_size / 2;
        if (c.codec == VXT_CODEC_STORED && in->type == VXT_SAMPLE_F16 && plane >= 2) {
            b[c.offset + 32 + plane] = 0x01;
            if (size >= 4 && (data[size - 4] & 1)) b[c.offset + 32 + plane + 1] = 0x7c;
        }
    }
    vxt_texture_free(s);
    s = NULL;
    vxt_diag d;
    r = vxt_open_memory(mem, n, &o, &s, &d);
    if (r == VXT_OK) {
        queries(s, in, data, size);
        vxt_texture_free(s);
    } else if (!d.message[0]) {
        abort();
    }
    free(mem);
}

/* A file the memory reader refuses, opened by path (whole and lazily): the
 * same refusal, its message naming the path (the first of the two, which may
 * check less: a lazy open reads no chunk). */
static void refused_by_path(const uint8_t *data, size_t size, const vxt_open_options *o, vxt_result want) {
#if defined(__linux__)
    int fd = memfd_create("vxt-fuzz-refused", 0);
    if (fd < 0) return;
    if (write(fd, data, size) == (ssize_t)size) {
        char path[64];
        snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
        vxt_texture *f = NULL;
        vxt_diag d;
        vxt_result r = vxt_open_file(path, o, &f, &d);
        if (r != want || f || strncmp(d.message, path, strlen(path)) != 0) abort();
        vxt_open_options lo = *o;
        lo.lazy = 1;
        if (vxt_open_file(path, &lo, &f, &d) == VXT_OK) vxt_texture_free(f);
    }
    close(fd);
#else
    (void)data, (void)size, (void)o, (void)want;
#endif
}

/* Written to a file (atomically, through a temporary) and read back. */
static void file_round_trip(const vxt_texture *t, const vxt_open_options *o) {
#if defined(__linux__)
    char path[64];
    snprintf(path, sizeof path, "/tmp/vxt-fuzz-%ld.vxt", (long)getpid());
    vxt_diag d;
    if (vxt_write_file(t, path, &d) != VXT_OK) return;
    vxt_texture *t2 = NULL;
    if (vxt_open_file(path, o, &t2, &d) != VXT_OK) abort();
    vxt_texture_free(t2);
    unlink(path);
    /* a write that cannot create its temporary fails, naming the path, and leaves no file */
    if (vxt_write_file(t, "/nonexistent-vxt-fuzz-dir/t.vxt", &d) != VXT_ERR_IO ||
        !strstr(d.message, "/nonexistent-vxt-fuzz-dir/t.vxt"))
        abort();
#else
    (void)t, (void)o;
#endif
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    vxt_open_options o;
    vxt_open_options_init(&o);
    /* small limits keep each run fast; the last byte varies them a little */
    uint8_t knob = size ? data[size - 1] : 0;
    o.max_decoded_bytes = (uint64_t)(1 + (knob & 15)) << 20;
    o.max_angles = 64 + (knob >> 4) * 16;
    o.max_cells_per_axis = 1024;
    o.max_chunks = 4096;
    vxt_texture *t = NULL;
    vxt_diag d;
    vxt_result r = vxt_open_memory(data, size, &o, &t, &d);
    if (r != VXT_OK) {
        if (t || d.code != r || !d.message[0] || !vxt_strerror(r)) abort();
        if (size && (data[size / 2] & 3) == 0) refused_by_path(data, size, &o, r);
        return 0;
    }
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    queries(t, &in, data, size);
    inside_queries(t, &in, data, size);
    aimed_queries(t, &in, data, size);
    api_calls(t, &in);
    uint8_t mode = size > 1 ? data[size - 2] : 0; /* the costlier families, on some inputs */
    if (mode & 1) batches(t, &in, data, size);
    if (mode & 2) exports(t, &in);
    if (mode & 4) lazy_answers(t, &in, &o, data, size, mode);
    void *mem = NULL;
    size_t n = 0;
    if (vxt_write_memory(t, &mem, &n, NULL) == VXT_OK) {
        vxt_texture *t2 = NULL;
        if (vxt_open_memory(mem, n, &o, &t2, NULL) != VXT_OK) abort();
        same_answers(t, t2, &in, data, size);
        /* against the rewrite: its values where no lookup reads are zeros, the input's arbitrary */
        if (in.param == VXT_PARAM_PAIRS) q8_tables(t2, &in, mem, n, data, size);
        vxt_texture_free(t2);
        free(mem);
    }
    if (mode & 32) file_round_trip(t, &o);
    if (mode & 16) settings(t, &in, &o, data, size);
    if (mode & 64) stored_flips(t, &in, data, size);
    if (in.param == VXT_PARAM_PAIRS) half_tables(t, &in, data, size);
    vxt_texture_free(t);
    return 0;
}
