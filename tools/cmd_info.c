/* vxt info and vxt verify: what a file holds, and whether every chunk decodes. */
#include "tool.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static const char *face_name[6] = {"-X", "+X", "-Y", "+Y", "-Z", "+Z"};

/* vxt info --json: one object (and the chunk list with --chunks). */
static void info_json(const vxt_texture *t, const vxt_info *ip, const char *path, long long fsize,
                      int chunks) {
    const vxt_info in = *ip;
    const char *ty = in.type == VXT_SAMPLE_F16 ? "float16" : "float32";
    printf("{\"file\": ");
    tool_json_str(stdout, path);
    printf(", \"file_bytes\": %lld, \"format\": \"%d.%d\", \"param\": \"%s\", \"angles\": [%u, %u], "
           "\"layout\": \"%s\", \"interp\": \"%s\", \"lines_once\": %s, \"oblique_exits\": %s, "
           "\"sample_type\": \"%s\", "
           "\"channel\": \"tau\", "
           "\"box_min\": [%.17g, "
           "%.17g, %.17g], "
           "\"box_max\": [%.17g, %.17g, %.17g], \"has_transform\": %s, \"tile_cells\": %u, "
           "\"max_error\": %g, \"error_metric\": \"%s\", \"profiles\": %s, \"profile_error\": %g, "
           "\"profile_bytes\": %llu, \"sketch_nodes\": [%u, %u, %u], \"light_nodes\": [%u, %u, %u], "
           "\"value_count\": %llu, \"decoded_bytes\": %llu, \"level_count\": %d, \"faces\": [",
           fsize, in.format_major, in.format_minor, param_name(in.param), in.angles[0], in.angles[1],
           in.layout == VXT_LAYOUT_NODES ? "nodes" : "centres", interp_name(in.interp),
           in.lines_once ? "true" : "false", in.oblique_exits ? "true" : "false", ty, in.box_min[0],
           in.box_min[1], in.box_min[2], in.box_max[0], in.box_max[1], in.box_max[2],
           in.has_transform ? "true" : "false", in.tile_cells, in.max_error,
           vxt_error_metric_name(in.error_metric), in.profiles ? "true" : "false", in.profile_error,
           (unsigned long long)in.profile_bytes, in.sketch_nodes[0], in.sketch_nodes[1], in.sketch_nodes[2],
           in.light_nodes[0], in.light_nodes[1], in.light_nodes[2], (unsigned long long)in.value_count,
           (unsigned long long)in.decoded_bytes, in.level_count);
    for (int f = 0; f < 6; f++) {
        const vxt_face_info *F = &in.faces[f];
        printf("%s{\"face\": %d, \"name\": \"%s\", \"grid\": [%u, %u], \"S\": [%g, %g, %g], "
               "\"Up\": [%g, %g, %g], \"N\": [%g, %g, %g], \"origin\": [%.17g, %.17g, %.17g], "
               "\"extent\": [%.17g, %.17g]}",
               f ? ", " : "", f, face_name[f], F->grid[0], F->grid[1], F->S[0], F->S[1], F->S[2], F->Up[0],
               F->Up[1], F->Up[2], F->N[0], F->N[1], F->N[2], F->origin[0], F->origin[1], F->origin[2],
               F->extent[0], F->extent[1]);
    }
    printf("], \"radiance\": %s", in.radiance ? "true" : "false");
    if (in.radiance)
        printf(", \"light_color\": [%g, %g, %g], \"albedo\": [%g, %g, %g], \"phase_g\": %g",
               in.light_color[0], in.light_color[1], in.light_color[2], in.albedo[0], in.albedo[1],
               in.albedo[2], in.phase_g);
    if (in.emission) {
        printf(", \"emission\": {\"scale\": %.17g, \"color\": [%.17g, %.17g, %.17g], \"name\": ",
               in.emission_scale, in.emission_color[0], in.emission_color[1], in.emission_color[2]);
        tool_json_str(stdout, in.emission_name);
        printf("}");
    }
    printf(", \"levels\": [");
    for (int l = 0; l < in.level_count; l++) {
        vxt_level_info li = {.struct_size = sizeof li};
        vxt_texture_level(t, l, &li);
        printf("%s{\"level\": %d, \"angles\": [%u, %u], \"grid\": [%u, %u], \"value_count\": %llu, "
               "\"stored_bytes\": %llu, \"chunks\": %zu}",
               l ? ", " : "", l, li.angles[0], li.angles[1], li.grid[0][0], li.grid[0][1],
               (unsigned long long)li.value_count, (unsigned long long)li.stored_bytes, li.chunks);
    }
    printf("], \"meta\": {");
    for (size_t i = 0; i < vxt_texture_meta_count(t); i++) {
        const char *k, *v;
        vxt_texture_meta_at(t, i, &k, &v);
        printf("%s", i ? ", " : "");
        tool_json_str(stdout, k);
        printf(": ");
        tool_json_str(stdout, v);
    }
    printf("}");
    if (chunks) {
        printf(", \"chunks\": [");
        for (size_t i = 0; i < vxt_texture_chunk_count(t); i++) {
            vxt_chunk_info c = {.struct_size = sizeof c};
            vxt_texture_chunk(t, i, &c);
            printf("%s{\"level\": %u, \"face\": %u, \"j0\": %u, \"k0\": %u, \"nj\": %u, \"nk\": %u, "
                   "\"codec\": %u, \"offset\": %llu, \"stored_size\": %llu, \"raw_size\": %llu}",
                   i ? ", " : "", c.level, c.face, c.j0, c.k0, c.nj, c.nk, c.codec,
                   (unsigned long long)c.offset, (unsigned long long)c.stored_size,
                   (unsigned long long)c.raw_size);
        }
        printf("]");
    }
    if (in.resident != VXT_RESIDENT_F32)
        printf(", \"resident\": \"%s\", \"resident_max_dtau\": %.6g, \"resident_max_dt\": %.6g",
               vxt_resident_name(in.resident), in.resident_max_dtau, in.resident_max_dt);
    printf("}\n");
}

/* vxt info: one line a property, as ktx info and exrheader print them. */
/* The optional features: the density sketch, the light volume, radiance tables. */
static void features_text(const vxt_info *in) {
    if (in->sketch_nodes[0])
        printf("sketch:        density sketch of %u x %u x %u nodes (bytes, density up to %g): segments "
               "take the chord's tau times its share\n",
               in->sketch_nodes[0], in->sketch_nodes[1], in->sketch_nodes[2], in->sketch_scale);
    if (in->light_nodes[0])
        printf(
            "light:         light volume of %u x %u x %u nodes toward (%g %g %g): shadow rays that way from "
            "inside read it\n",
            in->light_nodes[0], in->light_nodes[1], in->light_nodes[2], in->light_dir[0], in->light_dir[1],
            in->light_dir[2]);
    if (in->radiance)
        printf("radiance:      single scattering of that light toward both ends of every line; light colour "
               "(%g %g %g), albedo (%g %g %g), Henyey-Greenstein g %g\n",
               in->light_color[0], in->light_color[1], in->light_color[2], in->albedo[0], in->albedo[1],
               in->albedo[2], in->phase_g);
    if (in->emission)
        printf(
            "emission:      the light emitted along every line toward both ends (grid '%s' x %g), added to "
            "the radiance in colour (%g %g %g)\n",
            in->emission_name, in->emission_scale, in->emission_color[0], in->emission_color[1],
            in->emission_color[2]);
}

/* What the tables hold: kind, channel, interpolation, lines, box and positions. */
static void info_geometry(const vxt_info *ip) {
    const vxt_info in = *ip;
    const char *ty = in.type == VXT_SAMPLE_F16 ? "float16" : "float32";
    int pairs = in.param == VXT_PARAM_PAIRS;
    if (pairs)
        printf("kind:          pairs: tau between every node of one face and every node of another "
               "(15 face pairs)\n");
    else
        printf("directions:    %s, %u x %u samples (tangent directions included)\n", param_name(in.param),
               in.angles[0], in.angles[1]);
    printf("channel:       tau (optical depth), %s\n", ty);
    if (pairs)
        printf("interpolation: %s over entry and exit nodes\n",
               in.interp == VXT_INTERP_CUBIC ? "Catmull-Rom (borders extrapolated)" : "quadrilinear");
    else
        printf("interpolation: %s over directions, bilinear over positions\n", interp_name(in.interp));
    printf("lines:         %s\n",
           pairs              ? "each stored once (lower face of the pair first)"
           : in.lines_once    ? "each stored once (rays with d.x < 0 read where they leave)"
           : in.oblique_exits ? "stored at both ends (a ray leaving within 10 deg of its exit "
                                "face, more obliquely than it entered, read there)"
                              : "stored at both ends");
    printf("box:           [%g, %g, %g] - [%g, %g, %g]\n", in.box_min[0], in.box_min[1], in.box_min[2],
           in.box_max[0], in.box_max[1], in.box_max[2]);
    printf("transform:     %s\n", in.has_transform ? "object-to-world affine" : "identity");
    printf("positions:     %s\n", in.layout == VXT_LAYOUT_NODES
                                      ? "nodes (grid corners, face borders included)"
                                      : "centres (the paper's cell centres)");
    printf("tiles:         %u x %u spatial samples per chunk\n", in.tile_cells, in.tile_cells);
}

/* How the values were chosen and coded, and how they are held. */
static void info_coding(const vxt_texture *t, const vxt_info *in) {
    int pairs = in->param == VXT_PARAM_PAIRS;
    if (vxt_texture_meta(t, "vxt:auto.choice"))
        printf("resolution:    chosen by the baker for %s: %s; measured %s\n",
               vxt_texture_meta(t, "vxt:auto.target"), vxt_texture_meta(t, "vxt:auto.choice"),
               vxt_texture_meta(t, "vxt:auto.measured") ? vxt_texture_meta(t, "vxt:auto.measured") : "?");
    if (in->max_error > 0)
        printf("tables:        %s, within %g in %s at every table sample\n",
               pairs ? "quantized and predicted (codecs 4, 5)" : "quadtree", in->max_error,
               in->error_metric == VXT_ERROR_TAU      ? "optical depth"
               : in->error_metric == VXT_ERROR_SCALES ? "exp(-k tau) for every density scale k in [1/4, 4] "
                                                        "(tau kept where T is small)"
                                                      : "transmittance (tau capped near -ln(E/2))");
    else
        printf("tables:        flat (every sample stored)\n");
    if (in->resident != VXT_RESIDENT_F32)
        printf("resident:      %s: every value within |dtau| %.3g, |dT| %.3g of the file's once held so\n",
               vxt_resident_name(in->resident), in->resident_max_dtau, in->resident_max_dt);
    if (in->profiles) /* info reads lazily: the profiles' index, not their knots */
        printf(
            "profiles:      depth profiles along every line (up to 8 knots, within %g in tau), %llu bytes\n",
            in->profile_error, (unsigned long long)in->profile_bytes);
}

/* The faces, values and levels of detail. */
static void info_layout(const vxt_texture *t, const vxt_info *in, long long fsize) {
    for (int f = 0; f < 6; f++) {
        const vxt_face_info *F = &in->faces[f];
        printf("face %d (%s):   %u x %u samples, S (%g %g %g) Up (%g %g %g) N (%g %g %g)\n", f, face_name[f],
               F->grid[0], F->grid[1], F->S[0], F->S[1], F->S[2], F->Up[0], F->Up[1], F->Up[2], F->N[0],
               F->N[1], F->N[2]);
    }
    printf("values:        %llu (%llu bytes decoded, %.2fx compression)\n",
           (unsigned long long)in->value_count, (unsigned long long)in->decoded_bytes,
           fsize > 0 ? (double)in->decoded_bytes / (double)fsize : 0.0);
    printf("levels:        %d (0 finest; stored coarsest first)\n", in->level_count);
    for (int l = 0; l < in->level_count; l++) {
        vxt_level_info li = {.struct_size = sizeof li};
        vxt_texture_level(t, l, &li);
        char dirs[48] = "";
        if (in->param != VXT_PARAM_PAIRS)
            snprintf(dirs, sizeof dirs, "%u x %u directions, ", li.angles[0], li.angles[1]);
        printf("  level %-2d     %sface 0 %u x %u samples, %llu values, %llu bytes in %zu chunks\n", l, dirs,
               li.grid[0][0], li.grid[0][1], (unsigned long long)li.value_count,
               (unsigned long long)li.stored_bytes, li.chunks);
    }
}

/* Every chunk, read and decoded (--chunks). */
static void info_chunks(const vxt_texture *t) {
    static const char *codec[] = {"stored", "zlib", "quadtree", "qt-opac", "quant", "quant-rc"};
    printf("  #     level face  j0    k0    tile    codec     offset        stored      raw         "
           "check\n");
    for (size_t i = 0; i < vxt_texture_chunk_count(t); i++) {
        vxt_chunk_info c = {.struct_size = sizeof c};
        vxt_texture_chunk(t, i, &c);
        vxt_diag d;
        int ok = vxt_texture_check_chunk(t, i, &d) == VXT_OK;
        printf("  %-5zu %-5u %-5u %-5u %-5u %3ux%-4u %-9s %-13llu %-11llu %-11llu %s%s\n", i, c.level, c.face,
               c.j0, c.k0, c.nj, c.nk, c.codec < 6 ? codec[c.codec] : "?", (unsigned long long)c.offset,
               (unsigned long long)c.stored_size, (unsigned long long)c.raw_size,
               ok ? "ok" : "DAMAGED: ", ok ? "" : d.message);
    }
}

static void info_text(const vxt_texture *t, const vxt_info *in, const char *path, long long fsize,
                      int chunks) {
    printf("file:          %s (%lld bytes)\n", path, fsize);
    printf("format:        vxt %d.%d\n", in->format_major, in->format_minor);
    info_geometry(in);
    info_coding(t, in);
    features_text(in);
    info_layout(t, in, fsize);
    for (size_t i = 0; i < vxt_texture_meta_count(t); i++) {
        const char *k, *v;
        vxt_texture_meta_at(t, i, &k, &v);
        printf("meta:          %s = %s\n", k, v);
    }
    printf("chunks:        %zu (--chunks lists them)\n", vxt_texture_chunk_count(t));
    if (chunks) info_chunks(t);
}

int cmd_info(int argc, char **argv) {
    const char *path = NULL;
    int json = 0, chunks = 0, resident = 0;
    const opt opts[] = {
        {"--json", NULL, OPT_SET, &json, 0, 0, 1, NULL, NULL, NULL},
        {"--chunks", NULL, OPT_SET, &chunks, 0, 0, 1, NULL, NULL, NULL},
        {"--resident", NULL, OPT_CHOICE, &resident, 0, 0, 0, NULL, parse_resident, "'f32', 'f16' or 'q8'"}};
    parse_args("info", argc, argv, opts, sizeof opts / sizeof *opts, NULL, &path, 1);
    if (!path) die_usage("%s", "usage: vxt info FILE [--json] [--chunks] [--resident f32|f16|q8]");
    /* lazily: the header, the blocks and the index; a damaged chunk does not
     * hide them (vxt verify names it) */
    vxt_texture *t = open_lazy_or_die(path);
    /* the error budget a coded file was written with is in its chunks' headers */
    for (size_t c = 0; c < vxt_texture_chunk_count(t) && vxt_texture_check_chunk(t, c, NULL) != VXT_OK; c++)
        ;
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(t, &in);
    if (resident) { /* read whole and held so: what holding changes, measured over every value */
        vxt_texture *h = open_or_die(path, resident);
        vxt_info hi = {.struct_size = sizeof hi};
        vxt_texture_info(h, &hi);
        in.resident = hi.resident;
        in.resident_max_dtau = hi.resident_max_dtau;
        in.resident_max_dt = hi.resident_max_dt;
        vxt_texture_free(h);
    }
    struct stat st;
    long long fsize = stat(path, &st) == 0 ? (long long)st.st_size : -1;
    if (json)
        info_json(t, &in, path, fsize, chunks);
    else
        info_text(t, &in, path, fsize, chunks);
    vxt_texture_free(t);
    return 0;
}

/* Every chunk of a lazily opened file, checked one by one: how many fail,
 * each named (the first few). */
static int verify_chunks(const char *path, vxt_texture *t) {
    size_t n = vxt_texture_chunk_count(t), bad = 0;
    for (size_t c = 0; c < n; c++) {
        vxt_diag d;
        vxt_result r = vxt_texture_check_chunk(t, c, &d);
        if (r == VXT_OK) continue;
        if (bad++ < 10) printf("%s: FAILED: %s (%s)\n", path, d.message, vxt_strerror(r));
    }
    if (bad > 10) printf("%s: ... and %zu more damaged chunks\n", path, bad - 10);
    if (bad) printf("%s: %zu of %zu chunks damaged; header, blocks and index OK\n", path, bad, n);
    return bad != 0;
}

int cmd_verify(int argc, char **argv) {
    if (argc < 1) die_usage("%s", "usage: vxt verify FILE...");
    int bad = 0;
    for (int i = 0; i < argc; i++) {
        vxt_texture *t = NULL;
        vxt_diag d;
        vxt_open_options oo;
        vxt_open_options_init(&oo);
        oo.lazy = 1;
        oo.cache_bytes = 1; /* one chunk at a time */
        vxt_result r = vxt_open_file(argv[i], &oo, &t, &d);
        if (r != VXT_OK) {
            printf("%s: FAILED: %s (%s)\n", argv[i], d.message, vxt_strerror(r));
            bad = 1;
            continue;
        }
        if (verify_chunks(argv[i], t)) {
            bad = 1;
        } else {
            vxt_info in = {.struct_size = sizeof in};
            vxt_texture_info(t, &in);
            printf("%s: OK (%llu values, every chunk CRC-checked and decoded)\n", argv[i],
                   (unsigned long long)in.value_count);
        }
        vxt_texture_free(t);
    }
    return bad;
}

/* ---------------------------------------------------------------- trace */
