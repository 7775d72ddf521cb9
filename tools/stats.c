#include "stats.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

void tool_errstats_compute(double *err, size_t n, tool_errstats *out) {
    out->n = n;
    out->max = out->p99 = out->p50 = out->rms = out->mean = 0;
    if (!n) return;
    double s2 = 0, s1 = 0;
    for (size_t i = 0; i < n; i++) {
        err[i] = fabs(err[i]);
        s1 += err[i];
        s2 += err[i] * err[i];
    }
    qsort(err, n, sizeof *err, cmp);
    out->max = err[n - 1];
    out->p99 = err[(size_t)floor(0.99 * (double)(n - 1))];
    out->p50 = err[(n - 1) / 2];
    out->rms = sqrt(s2 / (double)n);
    out->mean = s1 / (double)n;
}

double tool_now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int tool_check_output(const char *path, char *err, size_t errsz) {
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
        snprintf(err, errsz, "%s: is a directory", path);
        return -1;
    }
    const char *slash = strrchr(path, '/');
    char dir[4096];
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else
        snprintf(dir, sizeof dir, "%.*s", (int)(slash == path ? 1 : slash - path), path);
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        snprintf(err, errsz, "%s: directory %s does not exist", path, dir);
        return -1;
    }
    if (access(dir, W_OK) != 0) {
        snprintf(err, errsz, "%s: cannot write in %s: %s", path, dir, strerror(errno));
        return -1;
    }
    return 0;
}

void tool_xform(const double m[12], const double p[3], const double d[3], double po[3], double dout[3]) {
    for (int r = 0; r < 3; r++) {
        po[r] = m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3];
        dout[r] = m[4 * r] * d[0] + m[4 * r + 1] * d[1] + m[4 * r + 2] * d[2];
    }
}

void tool_json_str(FILE *f, const char *s) {
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20)
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}
