/* Minimal SVG line/scatter charts for the benchmark (log or linear axes). */
#ifndef VXT_BENCH_SVG_H
#define VXT_BENCH_SVG_H

#include <stddef.h>

typedef struct svg_series {
    const char *name;
    size_t n;
    const double *x, *y;
    const char *const *labels; /* optional per-point labels */
    int dashed;
} svg_series;

typedef struct svg_chart {
    const char *title, *xlabel, *ylabel;
    int logx, logy;
    double hline; /* a horizontal reference line (e.g. 1/255), 0 for none */
    const char *hline_label;
} svg_chart;

/* Write the chart; returns 0 on success. */
int svg_write(const char *path, const svg_chart *c, const svg_series *s, size_t ns);

#endif
