/* NRRD import (teem's format, as unu, 3D Slicer and ITK write it): attached or
 * detached headers, single or LIST data files, raw or gzip data, line and byte
 * skips, axis-aligned or rotated space directions. */
#include "volume.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct nrrd {
    vxt_voxel_type type;
    int dimension, big, gz, have_type, have_sizes, have_enc;
    uint32_t sizes[3];
    double spacing[3], origin[3];
    double rot[9]; /* space directions / their lengths, row-major, when not axis-aligned */
    int rotated;
    long byte_skip, line_skip;
    char *files[1024];
    int nfiles;
} nrrd;

static char *trim(char *s) {
    while (isspace((unsigned char)*s))
        s++;
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1]))
        s[--n] = 0;
    return s;
}

static int parse_type(const char *v, vxt_voxel_type *t) {
    static const struct {
        const char *name;
        vxt_voxel_type t;
    } names[] = {{"uchar", VXT_VOXEL_U8},
                 {"unsigned char", VXT_VOXEL_U8},
                 {"uint8", VXT_VOXEL_U8},
                 {"uint8_t", VXT_VOXEL_U8},
                 {"short", VXT_VOXEL_I16},
                 {"short int", VXT_VOXEL_I16},
                 {"signed short", VXT_VOXEL_I16},
                 {"signed short int", VXT_VOXEL_I16},
                 {"int16", VXT_VOXEL_I16},
                 {"int16_t", VXT_VOXEL_I16},
                 {"ushort", VXT_VOXEL_U16},
                 {"unsigned short", VXT_VOXEL_U16},
                 {"unsigned short int", VXT_VOXEL_U16},
                 {"uint16", VXT_VOXEL_U16},
                 {"uint16_t", VXT_VOXEL_U16},
                 {"float", VXT_VOXEL_F32}};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (!strcmp(v, names[i].name)) {
            *t = names[i].t;
            return 1;
        }
    return 0;
}

static int parse_doubles(const char *v, double *out, int n) {
    for (int i = 0; i < n; i++) {
        char *e;
        while (*v == ' ' || *v == '\t' || *v == '(' || *v == ',')
            v++;
        errno = 0;
        out[i] = strtod(v, &e);
        if (e == v || errno || !isfinite(out[i])) return 0;
        v = e;
        while (*v == ' ' || *v == '\t' || *v == ')' || *v == ',')
            v++;
    }
    return *v == 0;
}

static void nrrd_free(const vxt_allocator *a, nrrd *n) {
    for (int i = 0; i < n->nfiles; i++)
        vxt__free(a, n->files[i]);
}

/* Join a data file name to the header's directory. */
static char *data_path(const vxt_allocator *a, const char *header, const char *name) {
    if (name[0] == '/') return vxt__strdup(a, name);
    const char *slash = strrchr(header, '/');
    size_t dl = slash ? (size_t)(slash - header + 1) : 0, nl = strlen(name);
    char *p = vxt__malloc(a, dl + nl + 1);
    if (!p) return NULL;
    memcpy(p, header, dl);
    memcpy(p + dl, name, nl + 1);
    return p;
}

/* Fields that describe the samples without changing them: accepted, ignored. */
static int descriptive_field(const char *key) {
    static const char *const names[] = {
        "space",       "centers",   "centerings", "content",      "units",          "space units",
        "labels",      "min",       "max",        "old min",      "old max",        "measurement frame",
        "thicknesses", "axis mins", "axis maxs",  "sample units", "space dimension"};
    for (size_t i = 0; i < sizeof names / sizeof *names; i++)
        if (!strcmp(key, names[i])) return 1;
    return 0;
}

/* Space directions: the world step of each index axis.  Axis-aligned ones are
 * spacings; rotated ones (an oblique scan) become spacings (their lengths) and
 * a rotation the volume hands to the texture's object-to-world transform.  A
 * sheared grid (directions not orthogonal) has no such rotation: refused. */
static vxt_result directions(nrrd *n, const double m[9], const char *path, int ln, vxt_diag *diag) {
    double len[3];
    for (int a = 0; a < 3; a++) {
        len[a] = sqrt(m[3 * a] * m[3 * a] + m[3 * a + 1] * m[3 * a + 1] + m[3 * a + 2] * m[3 * a + 2]);
        VXT__FAIL_IF(!(len[a] > 0) || !isfinite(len[a]), diag, VXT_ERR_PARSE,
                     "%s:%d: space directions: axis %d has no length", path, ln, a);
    }
    for (int a = 0; a < 3; a++)
        for (int b = a + 1; b < 3; b++) {
            double dot = m[3 * a] * m[3 * b] + m[3 * a + 1] * m[3 * b + 1] + m[3 * a + 2] * m[3 * b + 2];
            VXT__FAIL_IF(fabs(dot) > 1e-6 * len[a] * len[b], diag, VXT_ERR_PARSE,
                         "%s:%d: space directions: axes %d and %d are not orthogonal (a sheared grid; "
                         "expected axis-aligned or rotated axes)",
                         path, ln, a, b);
        }
    int aligned = 1;
    for (int a = 0; a < 3; a++) {
        n->spacing[a] = len[a];
        /* column a of the rotation is index axis a's unit world direction */
        for (int r = 0; r < 3; r++) {
            n->rot[3 * r + a] = m[3 * a + r] / len[a];
            if (r != a && m[3 * a + r] != 0) aligned = 0;
        }
        if (m[4 * a] < 0) aligned = 0;
    }
    n->rotated = !aligned;
    return VXT_OK;
}

/* kinds: every axis must be a spatial one (a vector or colour axis is not a
 * density). */
static vxt_result kinds_field(const char *val, const char *path, int ln, vxt_diag *diag) {
    char buf[256];
    snprintf(buf, sizeof buf, "%s", val);
    int count = 0;
    for (char *tok = strtok(buf, " \t"); tok; tok = strtok(NULL, " \t"), count++)
        VXT__FAIL_IF(
            strcmp(tok, "domain") && strcmp(tok, "space") && strcmp(tok, "none") && strcmp(tok, "???"), diag,
            VXT_ERR_PARSE, "%s:%d: kinds: axis %d is '%s', expected domain or space (a scalar volume)", path,
            ln, count, tok);
    VXT__FAIL_IF(count != 3, diag, VXT_ERR_PARSE, "%s:%d: kinds '%s': expected 3 axes", path, ln, val);
    return VXT_OK;
}

/* type, dimension, sizes, spacings, space directions, space origin; *known
 * cleared if key is none of them. */
static vxt_result geometry_field(nrrd *n, const char *key, const char *val, const char *path, int ln,
                                 int *known, vxt_diag *diag) {
    *known = 1;
    if (!strcmp(key, "type")) {
        VXT__FAIL_IF(!parse_type(val, &n->type), diag, VXT_ERR_PARSE,
                     "%s:%d: type '%s' unsupported (uchar, short, ushort or float)", path, ln, val);
        n->have_type = 1;
    } else if (!strcmp(key, "dimension")) {
        n->dimension = atoi(val);
        VXT__FAIL_IF(n->dimension != 3, diag, VXT_ERR_PARSE,
                     "%s:%d: dimension %s: only 3-dimensional volumes are supported", path, ln, val);
    } else if (!strcmp(key, "sizes")) {
        double sz[3];
        VXT__FAIL_IF(!parse_doubles(val, sz, 3), diag, VXT_ERR_PARSE,
                     "%s:%d: sizes '%s': expected 3 integers", path, ln, val);
        for (int a = 0; a < 3; a++) {
            VXT__FAIL_IF(!(sz[a] >= 1) || sz[a] > 4294967295.0 || sz[a] != floor(sz[a]), diag, VXT_ERR_PARSE,
                         "%s:%d: sizes '%s': expected 3 positive integers", path, ln, val);
            n->sizes[a] = (uint32_t)sz[a];
        }
        n->have_sizes = 1;
    } else if (!strcmp(key, "spacings")) {
        VXT__FAIL_IF(!parse_doubles(val, n->spacing, 3), diag, VXT_ERR_PARSE,
                     "%s:%d: spacings '%s': expected 3 numbers", path, ln, val);
        for (int a = 0; a < 3; a++)
            VXT__FAIL_IF(!(n->spacing[a] > 0), diag, VXT_ERR_PARSE,
                         "%s:%d: spacings '%s': expected positive numbers", path, ln, val);
    } else if (!strcmp(key, "space directions")) {
        double m[9];
        VXT__FAIL_IF(!parse_doubles(val, m, 9), diag, VXT_ERR_PARSE,
                     "%s:%d: space directions '%s': expected three (x,y,z)", path, ln, val);
        VXT__FORWARD(directions(n, m, path, ln, diag));
    } else if (!strcmp(key, "kinds")) {
        VXT__FORWARD(kinds_field(val, path, ln, diag));
    } else if (!strcmp(key, "space origin")) {
        VXT__FAIL_IF(!parse_doubles(val, n->origin, 3), diag, VXT_ERR_PARSE,
                     "%s:%d: space origin '%s': expected (x,y,z)", path, ln, val);
    } else {
        *known = 0;
    }
    return VXT_OK;
}

/* encoding, endian, byte skip, line skip, data file; *known cleared if key is
 * none of them. */
static vxt_result storage_field(nrrd *n, const char *key, const char *val, const char *path, int ln,
                                const vxt_allocator *alloc, int *in_list, int *known, vxt_diag *diag) {
    *known = 1;
    if (!strcmp(key, "encoding")) {
        if (!strcmp(val, "raw"))
            n->gz = 0;
        else if (!strcmp(val, "gzip") || !strcmp(val, "gz"))
            n->gz = 1;
        else
            return vxt__fail(diag, VXT_ERR_PARSE, "%s:%d: encoding '%s' unsupported (raw or gzip)", path, ln,
                             val);
        n->have_enc = 1;
    } else if (!strcmp(key, "endian")) {
        if (!strcmp(val, "big"))
            n->big = 1;
        else if (!strcmp(val, "little"))
            n->big = 0;
        else
            return vxt__fail(diag, VXT_ERR_PARSE, "%s:%d: endian '%s': expected little or big", path, ln,
                             val);
    } else if (!strcmp(key, "byte skip")) {
        char *e;
        errno = 0;
        n->byte_skip = strtol(val, &e, 10);
        VXT__FAIL_IF(*e || !*val || errno || n->byte_skip < -1, diag, VXT_ERR_PARSE,
                     "%s:%d: byte skip '%s': expected an integer >= -1", path, ln, val);
    } else if (!strcmp(key, "line skip") || !strcmp(key, "lineskip")) {
        char *e;
        errno = 0;
        n->line_skip = strtol(val, &e, 10);
        VXT__FAIL_IF(*e || !*val || errno || n->line_skip < 0, diag, VXT_ERR_PARSE,
                     "%s:%d: line skip '%s': expected an integer >= 0", path, ln, val);
    } else if (!strcmp(key, "data file") || !strcmp(key, "datafile")) {
        if (!strncmp(val, "LIST", 4) && (val[4] == 0 || val[4] == ' '))
            *in_list = 1; /* the rest of the header names the files */
        else if (strchr(val, '%'))
            return vxt__fail(diag, VXT_ERR_PARSE,
                             "%s:%d: data file formats with %% are unsupported; use LIST", path, ln);
        else if (n->nfiles == (int)(sizeof n->files / sizeof n->files[0]))
            return vxt__fail(diag, VXT_ERR_PARSE, "%s:%d: more than 1024 data files", path, ln);
        else if (!(n->files[n->nfiles++] = data_path(alloc, path, val)))
            return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory");
    } else {
        *known = 0;
    }
    return VXT_OK;
}

/* One header line after the magic; *end set when the blank line before
 * attached data is reached. */
static vxt_result header_line(nrrd *n, char *line, const char *path, int ln, const vxt_allocator *alloc,
                              int *in_list, int *end, vxt_diag *diag) {
    char *t = trim(line);
    if (!*t) { /* blank line: the data follows (attached header) */
        *end = 1;
        return VXT_OK;
    }
    if (t[0] == '#') return VXT_OK;
    if (*in_list) {
        VXT__FAIL_IF(n->nfiles == (int)(sizeof n->files / sizeof n->files[0]), diag, VXT_ERR_PARSE,
                     "%s:%d: more than 1024 data files", path, ln);
        VXT__FAIL_IF(!(n->files[n->nfiles++] = data_path(alloc, path, t)), diag, VXT_ERR_NOMEM,
                     "out of memory");
        return VXT_OK;
    }
    if (strstr(t, ":=")) return VXT_OK; /* key/value pairs: not ours */
    char *colon = strstr(t, ": ");
    VXT__FAIL_IF(!colon, diag, VXT_ERR_PARSE, "%s:%d: expected 'field: value', got '%.60s'", path, ln, t);
    *colon = 0;
    char *key = trim(t), *val = trim(colon + 2);
    int known;
    VXT__FORWARD(geometry_field(n, key, val, path, ln, &known, diag));
    if (known) return VXT_OK;
    VXT__FORWARD(storage_field(n, key, val, path, ln, alloc, in_list, &known, diag));
    if (known || descriptive_field(key)) return VXT_OK;
    return vxt__fail(diag, VXT_ERR_PARSE, "%s:%d: unknown field '%.40s'", path, ln, key);
}

/* The header from the magic to its end; *header_end is where attached data
 * starts (-1 if the header ended with the file). */
static vxt_result read_header(FILE *f, const char *path, const vxt_allocator *alloc, nrrd *n,
                              long *header_end, vxt_diag *diag) {
    char line[4096];
    int ln = 0, in_list = 0, end = 0;
    vxt_result r = VXT_OK;
    *header_end = -1;
    while (r == VXT_OK && !end && fgets(line, sizeof line, f)) {
        ln++;
        size_t len = strlen(line);
        VXT__FAIL_IF(len == sizeof line - 1 && line[len - 1] != '\n', diag, VXT_ERR_PARSE,
                     "%s:%d: header line too long", path, ln);
        VXT__FAIL_IF(memchr(line, 0, len), diag, VXT_ERR_PARSE, "%s:%d: NUL byte in the header", path, ln);
        if (ln == 1) {
            VXT__FAIL_IF(strncmp(line, "NRRD000", 7) || !isdigit((unsigned char)line[7]), diag, VXT_ERR_PARSE,
                         "%s:1: not a NRRD file (expected the magic NRRD000N, got '%.12s')", path,
                         trim(line));
            continue;
        }
        r = header_line(n, line, path, ln, alloc, &in_list, &end, diag);
        if (end) *header_end = ftell(f);
    }
    if (r != VXT_OK) return r;
    VXT__FAIL_IF(ln == 0, diag, VXT_ERR_PARSE, "%s: empty file, not a NRRD header", path);
    VXT__FAIL_IF(!n->have_type, diag, VXT_ERR_PARSE, "%s: header has no 'type' field", path);
    VXT__FAIL_IF(!n->dimension, diag, VXT_ERR_PARSE, "%s: header has no 'dimension' field", path);
    VXT__FAIL_IF(!n->have_sizes, diag, VXT_ERR_PARSE, "%s: header has no 'sizes' field", path);
    VXT__FAIL_IF(!n->have_enc, diag, VXT_ERR_PARSE, "%s: header has no 'encoding' field", path);
    VXT__FAIL_IF(in_list && n->nfiles == 0, diag, VXT_ERR_PARSE, "%s: 'data file: LIST' names no files",
                 path);
    VXT__FAIL_IF(!n->nfiles && *header_end < 0, diag, VXT_ERR_PARSE,
                 "%s: no 'data file' and no blank line before attached data", path);
    return VXT_OK;
}

/* The samples: attached after the header, or in the data files (LIST: equal
 * consecutive slabs of the volume, each with the header's skips). */
static vxt_result read_samples(const nrrd *n, const char *path, long header_end, uint8_t *buf, uint64_t bytes,
                               vxt_diag *diag) {
    VXT__FAIL_IF(n->byte_skip < 0 && n->gz, diag, VXT_ERR_PARSE,
                 "%s: byte skip -1 (data at the end of the file) needs raw encoding", path);
    vxt__data_part p = {path, path, 0, n->gz, n->line_skip, n->byte_skip, 1};
    if (!n->nfiles) {
        p.offset = (uint64_t)header_end;
        return vxt__read_data(&p, buf, bytes, diag);
    }
    VXT__FAIL_IF(bytes % (uint64_t)n->nfiles, diag, VXT_ERR_PARSE,
                 "%s: %d data files cannot split %llu bytes evenly", path, n->nfiles,
                 (unsigned long long)bytes);
    uint64_t part = bytes / (uint64_t)n->nfiles;
    vxt_result r = VXT_OK;
    for (int i = 0; i < n->nfiles && r == VXT_OK; i++) {
        p.path = n->files[i];
        r = vxt__read_data(&p, buf + part * (uint64_t)i, part, diag);
    }
    return r;
}

vxt_result vxt_volume_load_nrrd(const char *path, const vxt_volume_options *opt, vxt_volume **out,
                                vxt_diag *diag) {
    if (out) *out = NULL;
    VXT__FAIL_IF(!path || !out, diag, VXT_ERR_INVALID_ARG, "path or out is NULL");
    vxt_volume_options o;
    VXT__FORWARD(vxt__volume_options(opt, &o, diag));
    FILE *f;
    uint64_t fsize;
    VXT__FORWARD(vxt__open_regular(path, &f, &fsize, diag));
    vxt_result r;
    nrrd n;
    memset(&n, 0, sizeof n);
    for (int a = 0; a < 3; a++)
        n.spacing[a] = 1;
    long header_end;
    r = read_header(f, path, o.alloc, &n, &header_end, diag);
    fclose(f);
    uint64_t bytes = 0;
    if (r == VXT_OK) r = vxt__volume_check_dims(n.sizes, n.type, &o, &bytes, diag);
    uint8_t *buf = r == VXT_OK ? vxt__malloc(o.alloc, (size_t)bytes) : NULL;
    if (r == VXT_OK && !buf)
        r = vxt__fail(diag, VXT_ERR_NOMEM, "%s: out of memory for %llu bytes", path,
                      (unsigned long long)bytes);
    if (r == VXT_OK) r = read_samples(&n, path, header_end, buf, bytes, diag);
    static const double zero[3] = {0, 0, 0};
    if (r == VXT_OK) /* a rotated grid sits at the object origin; the transform places it */
        r = vxt_volume_create(n.sizes, n.type, n.big, buf, (size_t)bytes, n.spacing,
                              n.rotated ? zero : n.origin, &o, out, diag);
    if (r == VXT_OK && n.rotated) {
        double m[12];
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++)
                m[4 * i + j] = n.rot[3 * i + j];
            m[4 * i + 3] = n.origin[i];
        }
        vxt__volume_set_transform(*out, m);
    }
    vxt__free(o.alloc, buf);
    nrrd_free(o.alloc, &n);
    return r;
}
