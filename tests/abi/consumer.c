/* A program built against the frozen 1.0 header (tests/abi/include/vxt.h, a
 * copy never edited) and run with the library as it is now: every struct the
 * library writes into is given with its struct_size, with a smaller one (an
 * older program's struct) and with 0, inside a buffer whose bytes past the
 * struct are a canary; the library must leave them alone, and the fields it
 * writes must be where this header says (checked against values the program
 * knows).  tests/abi_check.sh guards the layouts themselves with abidiff. */
#include "vxt.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CANARY 0xA5
#define SLACK  64

static int failures;
#define CHECK(c)                                                                                             \
    do {                                                                                                     \
        if (!(c)) {                                                                                          \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #c);                            \
            failures++;                                                                                      \
        }                                                                                                    \
    } while (0)

typedef struct fixture {
    vxt_texture *t;
    vxt_part *part;
    vxt_stream *stream;
} fixture;

typedef vxt_result (*getter)(const fixture *F, void *out);

/* Call `get` into a struct of `full` bytes whose struct_size says `size`;
 * nothing at or past max(size, 8) may change.  Returns what get returned. */
static vxt_result probe(const char *name, const fixture *F, getter get, size_t full, size_t size) {
    unsigned char *buf = malloc(full + SLACK);
    memset(buf, CANARY, full + SLACK);
    memcpy(buf, &size, sizeof size);
    vxt_result r = get(F, buf);
    size_t from = size == 0 ? full : size < sizeof size ? sizeof size : size;
    for (size_t i = from; i < full + SLACK; i++)
        if (buf[i] != CANARY) {
            fprintf(stderr, "%s: struct_size %zu: byte %zu written (the struct is %zu)\n", name, size, i,
                    full);
            failures++;
            break;
        }
    size_t kept;
    memcpy(&kept, buf, sizeof kept);
    CHECK(kept == size); /* struct_size is the caller's */
    free(buf);
    return r;
}

/* Every size a caller might pass: its own, an older program's (cut), 0 (the
 * 1.0 size, here the whole struct), and one too small to hold struct_size. */
static void probe_all(const char *name, const fixture *F, getter get, size_t full, size_t cut) {
    CHECK(probe(name, F, get, full, full) == VXT_OK);
    CHECK(probe(name, F, get, full, cut) == VXT_OK);
    CHECK(probe(name, F, get, full, 0) == VXT_OK);
    CHECK(probe(name, F, get, full, 4) == VXT_ERR_INVALID_ARG);
}

static vxt_result get_info(const fixture *F, void *out) {
    return vxt_texture_info(F->t, out);
}
static vxt_result get_level(const fixture *F, void *out) {
    return vxt_texture_level(F->t, 0, out);
}
static vxt_result get_chunk(const fixture *F, void *out) {
    return vxt_texture_chunk(F->t, 0, out);
}
static vxt_result get_part(const fixture *F, void *out) {
    return vxt_part_get_info(F->part, out);
}
static vxt_result get_layout(const fixture *F, void *out) {
    return vxt_export_layout_of(F->t, 0, out, NULL);
}
static vxt_result get_io(const fixture *F, void *out) {
    return vxt_texture_io_stats(F->t, out);
}
static vxt_result get_status(const fixture *F, void *out) {
    return vxt_stream_get_status(F->stream, out);
}
static const double ray_o[3] = {0.5, 0.45, -2}, ray_d[3] = {0.05, 0, 1};
static vxt_result get_hit(const fixture *F, void *out) {
    size_t s;
    memcpy(&s, out, sizeof s);
    vxt_trace(F->t, ray_o, ray_d, out);
    return s != 0 && s < sizeof s ? VXT_ERR_INVALID_ARG : VXT_OK;
}
static vxt_result get_segment_hit(const fixture *F, void *out) {
    double a[3] = {0.5, 0.5, 0.2}, b[3] = {0.5, 0.5, 3};
    size_t s;
    memcpy(&s, out, sizeof s);
    vxt_trace_segment(F->t, a, b, out);
    return s != 0 && s < sizeof s ? VXT_ERR_INVALID_ARG : VXT_OK;
}

/* The fields land where this header puts them. */
static void check_values(const fixture *F) {
    vxt_info in = {.struct_size = sizeof in};
    CHECK(vxt_texture_info(F->t, &in) == VXT_OK);
    CHECK(in.format_major == 1 && in.param == VXT_PARAM_PAIRS && in.interp == VXT_INTERP_CUBIC);
    CHECK(in.box_min[0] == 0 && in.box_max[2] == 1 && in.faces[4].N[2] == 1);
    CHECK(in.level_count >= 1 && in.value_count > 0 && in.decoded_bytes == in.value_count * 4);
    vxt_level_info li = {.struct_size = sizeof li};
    CHECK(vxt_texture_level(F->t, in.level_count - 1, &li) == VXT_OK);
    CHECK(vxt_texture_level(F->t, in.level_count, &li) == VXT_ERR_INVALID_ARG);
    vxt_level_info l0 = {.struct_size = sizeof l0};
    CHECK(vxt_texture_level(F->t, 0, &l0) == VXT_OK && l0.value_count * 4 == in.decoded_bytes);
    CHECK(l0.grid[4][0] == in.faces[4].grid[0] && l0.chunks == l0.chunks_ready && l0.chunks > 0);
    vxt_chunk_info c = {.struct_size = sizeof c};
    CHECK(vxt_texture_chunk(F->t, 0, &c) == VXT_OK && c.raw_size > 0 && c.face < 6);
    vxt_hit h = {.struct_size = sizeof h};
    double tau = vxt_trace(F->t, ray_o, ray_d, &h);
    CHECK(tau > 0.05 && h.tau == tau && fabs(h.transmittance - exp(-tau)) < 1e-12);
    CHECK(h.face == 4 && h.flags == 0 && h.tau_chord == tau && h.t_in > 1.9 && h.t_in < 2.1);
    vxt_part_info pi = {.struct_size = sizeof pi};
    CHECK(vxt_part_get_info(F->part, &pi) == VXT_OK && pi.index == 1 && pi.count == 2);
    CHECK(pi.cell_begin < pi.cell_end && pi.cell_end == pi.cell_count);
    vxt_stream_status st = {.struct_size = sizeof st};
    CHECK(vxt_stream_get_status(F->stream, &st) == VXT_OK && st.done == 1 && st.have_texture == 1);
    CHECK(st.chunks_done == st.chunk_count && st.finest_complete == 0);
    vxt_export_layout lay = {.struct_size = sizeof lay};
    CHECK(vxt_export_layout_of(F->t, 0, &lay, NULL) == VXT_OK && lay.layers == 15);
    CHECK(vxt_export_size(&lay, VXT_SAMPLE_F32) == (size_t)lay.width * lay.height * 15 * 4);
    vxt_io_stats io = {.struct_size = sizeof io};
    CHECK(vxt_texture_io_stats(F->t, &io) == VXT_OK && io.chunks_fetched == vxt_texture_chunk_count(F->t));
}

/* The initializers write the caller's size and no more: an older program's
 * shorter struct (cut bytes), inside a canary buffer, keeps its tail, and
 * struct_size says what was written. */
static void probe_init(const char *name, size_t full, size_t cut, void (*init)(void *, size_t)) {
    size_t sizes[2] = {full, cut};
    for (int i = 0; i < 2; i++) {
        unsigned char *buf = malloc(full + SLACK);
        memset(buf, CANARY, full + SLACK);
        init(buf, sizes[i]);
        size_t got;
        memcpy(&got, buf, sizeof got);
        CHECK(got == sizes[i]);
        for (size_t b = sizes[i]; b < full + SLACK; b++)
            if (buf[b] != CANARY) {
                fprintf(stderr, "%s: size %zu: byte %zu written\n", name, sizes[i], b);
                failures++;
                break;
            }
        free(buf);
    }
}
static void init_bake(void *p, size_t n) {
    vxt_bake_options_init_sized(p, n);
}
static void init_open(void *p, size_t n) {
    vxt_open_options_init_sized(p, n);
}
static void init_volume(void *p, size_t n) {
    vxt_volume_options_init_sized(p, n);
}
static void init_lighting(void *p, size_t n) {
    vxt_lighting_init_sized(p, n);
}
static vxt_scene *init_scene;
static void init_source(void *p, size_t n) {
    vxt_source_from_scene_sized(init_scene, p, n);
}
static void check_inits(void) {
    probe_init("vxt_bake_options", sizeof(vxt_bake_options), offsetof(vxt_bake_options, levels), init_bake);
    probe_init("vxt_open_options", sizeof(vxt_open_options), offsetof(vxt_open_options, max_angles),
               init_open);
    probe_init("vxt_volume_options", sizeof(vxt_volume_options), offsetof(vxt_volume_options, max_voxels),
               init_volume);
    probe_init("vxt_lighting", sizeof(vxt_lighting), offsetof(vxt_lighting, albedo), init_lighting);
    vxt_scene_create(NULL, &init_scene);
    probe_init("vxt_source", sizeof(vxt_source), offsetof(vxt_source, user), init_source);
    vxt_scene_free(init_scene);
    vxt_bake_options o;
    vxt_bake_options_init(&o); /* the macro: the whole struct, defaults where this header says */
    CHECK(o.struct_size == sizeof o && o.cells == 16 && o.param == VXT_PARAM_PAIRS &&
          o.interp == VXT_INTERP_CUBIC);
}

static int setup(fixture *F) {
    vxt_scene *sc;
    vxt_diag d;
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, c[3] = {0.5, 0.5, 0.5};
    if (vxt_scene_create(NULL, &sc) || vxt_scene_set_box(sc, lo, hi) || vxt_scene_add_gaussian(sc, c, 0.2, 4))
        return 1;
    vxt_source src;
    vxt_source_from_scene(sc, &src);
    vxt_bake_options o;
    vxt_bake_options_init(&o);
    o.cells = 6;
    o.angles = 5;
    vxt_texture *baked;
    void *bytes;
    size_t n;
    if (vxt_bake(&src, &o, &baked, &d) || vxt_bake_part(&src, &o, 1, 2, &F->part, &d) ||
        vxt_write_memory(baked, &bytes, &n, &d)) {
        fprintf(stderr, "abi consumer: %s\n", d.message);
        return 1;
    }
    vxt_texture_free(baked);
    vxt_scene_free(sc);
    vxt_result r = vxt_open_memory(bytes, n, NULL, &F->t, &d);
    if (!r) r = vxt_stream_create(NULL, &F->stream, &d);
    if (!r) r = vxt_stream_feed(F->stream, bytes, n, &d);
    if (!r) r = vxt_stream_finish(F->stream, &d);
    free(bytes);
    if (r) fprintf(stderr, "abi consumer: %s\n", d.message);
    return r != VXT_OK;
}

int main(void) {
    int maj, min, fmaj, fmin;
    vxt_version(&maj, &min, NULL, &fmaj, &fmin);
    /* the library may be newer than this header, never older, never another major */
    CHECK(maj == VXT_VERSION_MAJOR && min >= VXT_VERSION_MINOR && fmaj == VXT_FORMAT_MAJOR);
    check_inits();
    fixture F = {0};
    if (setup(&F)) return 1;
    check_values(&F);
    probe_all("vxt_info", &F, get_info, sizeof(vxt_info), offsetof(vxt_info, faces));
    probe_all("vxt_level_info", &F, get_level, sizeof(vxt_level_info), offsetof(vxt_level_info, chunks));
    probe_all("vxt_chunk_info", &F, get_chunk, sizeof(vxt_chunk_info), offsetof(vxt_chunk_info, offset));
    probe_all("vxt_part_info", &F, get_part, sizeof(vxt_part_info), offsetof(vxt_part_info, cell_count));
    probe_all("vxt_export_layout", &F, get_layout, sizeof(vxt_export_layout),
              offsetof(vxt_export_layout, pos_bias));
    probe_all("vxt_io_stats", &F, get_io, sizeof(vxt_io_stats), offsetof(vxt_io_stats, evictions));
    probe_all("vxt_stream_status", &F, get_status, sizeof(vxt_stream_status),
              offsetof(vxt_stream_status, finest_complete));
    probe_all("vxt_hit (trace)", &F, get_hit, sizeof(vxt_hit), offsetof(vxt_hit, face));
    probe_all("vxt_hit (segment)", &F, get_segment_hit, sizeof(vxt_hit), offsetof(vxt_hit, radiance));
    vxt_texture_free(F.t);
    vxt_part_free(F.part);
    vxt_stream_free(F.stream);
    if (failures) fprintf(stderr, "abi consumer: %d failure(s)\n", failures);
    return failures != 0;
}
