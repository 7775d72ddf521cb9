/* vxt merge: the parts of a bake (vxt bake --part I/N) into the file the whole
 * bake writes, bit for bit; parts that do not belong together are refused by
 * name before anything is written. */
#include "tool.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The set's problems by file name: another bake, a repeated or missing index. */
static int check_parts(char **paths, vxt_part **parts, int n) {
    vxt_part_info a = {.struct_size = sizeof a};
    vxt_part_get_info(parts[0], &a);
    int *owner = calloc(a.count, sizeof *owner);
    if (!owner) return 1;
    int bad = 0;
    for (int i = 0; i < n && !bad; i++) {
        vxt_part_info b = {.struct_size = sizeof b};
        vxt_part_get_info(parts[i], &b);
        if (b.fingerprint != a.fingerprint || b.count != a.count) {
            fprintf(stderr,
                    "%s: %s is part %u of %u of another bake than %s (part %u of %u; fingerprints %016llx, "
                    "%016llx)\n",
                    prog, paths[i], b.index, b.count, paths[0], a.index, a.count,
                    (unsigned long long)b.fingerprint, (unsigned long long)a.fingerprint);
            bad = 1;
        } else if (owner[b.index]) {
            fprintf(stderr, "%s: %s and %s are both part %u of %u\n", prog, paths[owner[b.index] - 1],
                    paths[i], b.index, b.count);
            bad = 1;
        } else {
            owner[b.index] = i + 1;
        }
    }
    for (uint32_t x = 0; x < a.count && !bad; x++)
        if (!owner[x]) {
            fprintf(stderr, "%s: part %u of %u is missing (%d given; vxt bake ... --part %u/%u makes it)\n",
                    prog, x, a.count, n, x, a.count);
            bad = 1;
        }
    free(owner);
    return bad;
}

/* The part files (into paths, *n of them), -o and --quiet; exits on --help or a usage error. */
static void merge_args(int argc, char **argv, char **paths, int *n, const char **out, int *quiet) {
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            if (i + 1 >= argc) die_usage("%s", "-o needs a file name");
            *out = argv[++i];
        } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
            *quiet = 1;
        } else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            tool_usage_of("merge", stdout);
            exit(0);
        } else if (a[0] == '-' && a[1]) {
            die_usage("merge: unknown option '%s'", a);
        } else {
            paths[(*n)++] = argv[i];
        }
    }
    if (!*out || *n == 0) die_usage("%s", "usage: vxt merge PART.vxtp... -o OUT.vxt");
}

int cmd_merge(int argc, char **argv) {
    const char *out = NULL;
    char **paths = calloc((size_t)argc + 1, sizeof *paths);
    int n = 0, quiet = 0;
    if (!paths) return 1;
    merge_args(argc, argv, paths, &n, &out, &quiet);
    char err[512];
    if (tool_check_output(out, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", prog, err);
        free(paths);
        return 1;
    }
    vxt_part **parts = calloc((size_t)n, sizeof *parts);
    int rc = parts ? 0 : 1;
    double t0 = tool_now_s();
    for (int i = 0; i < n && !rc; i++) {
        vxt_diag d;
        vxt_result r = vxt_part_read_file(paths[i], NULL, &parts[i], &d);
        if (r != VXT_OK) {
            fprintf(stderr, "%s: %s (%s)\n", prog, d.message, vxt_strerror(r));
            rc = 1;
        }
    }
    if (!rc) rc = check_parts(paths, parts, n);
    vxt_texture *t = NULL;
    vxt_diag d;
    if (!rc && vxt_merge_parts((const vxt_part *const *)parts, (size_t)n, &t, &d) != VXT_OK) {
        fprintf(stderr, "%s: merge: %s\n", prog, d.message);
        rc = 1;
    }
    if (!rc && vxt_write_file(t, out, &d) != VXT_OK) { /* atomic: no partial output */
        fprintf(stderr, "%s: %s\n", prog, d.message);
        rc = 1;
    }
    if (!rc && !quiet) printf("merged %d parts into %s in %.2f s\n", n, out, tool_now_s() - t0);
    vxt_texture_free(t);
    for (int i = 0; parts && i < n; i++)
        vxt_part_free(parts[i]);
    free(parts);
    free(paths);
    return rc;
}
