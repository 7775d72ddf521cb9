#include "svg.h"

#include <math.h>
#include <stdio.h>

static const char *colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                               "#9467bd", "#8c564b", "#e377c2", "#17becf"};

static double tr(double v, int lg) {
    return lg ? log10(v) : v;
}

int svg_write(const char *path, const svg_chart *c, const svg_series *s, size_t ns) {
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (size_t i = 0; i < ns; i++)
        for (size_t k = 0; k < s[i].n; k++) {
            double x = s[i].x[k], y = s[i].y[k];
            if ((c->logx && !(x > 0)) || (c->logy && !(y > 0)) || !isfinite(x) || !isfinite(y)) continue;
            x = tr(x, c->logx);
            y = tr(y, c->logy);
            x0 = fmin(x0, x), x1 = fmax(x1, x), y0 = fmin(y0, y), y1 = fmax(y1, y);
        }
    if (c->hline > 0) {
        double h = tr(c->hline, c->logy);
        y0 = fmin(y0, h), y1 = fmax(y1, h);
    }
    if (!(x1 >= x0)) x0 = 0, x1 = 1;
    if (!(y1 >= y0)) y0 = 0, y1 = 1;
    if (c->logx) x0 = floor(x0), x1 = ceil(x1);
    if (c->logy) y0 = floor(y0), y1 = ceil(y1);
    if (x1 - x0 < 1e-12) x1 = x0 + 1;
    if (y1 - y0 < 1e-12) y1 = y0 + 1;
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    const double W = 760, H = 480, L = 80, R = 200, T = 40, B = 60;
    double pw = W - L - R, ph = H - T - B;
#define PX(v) (L + ((v)-x0) / (x1 - x0) * pw)
#define PY(v) (T + ph - ((v)-y0) / (y1 - y0) * ph)
    fprintf(f,
            "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' font-family='sans-serif' "
            "font-size='12'>\n<rect width='100%%' height='100%%' fill='white'/>\n",
            W, H);
    fprintf(f, "<text x='%.0f' y='22' font-size='15' font-weight='bold'>%s</text>\n", L, c->title);
    fprintf(f, "<rect x='%.0f' y='%.0f' width='%.0f' height='%.0f' fill='none' stroke='#444'/>\n", L, T, pw,
            ph);
    /* ticks: decades on log axes, 5 divisions on linear ones */
    for (int axis = 0; axis < 2; axis++) {
        int lg = axis ? c->logy : c->logx;
        double a = axis ? y0 : x0, b = axis ? y1 : x1;
        int steps = lg ? (int)(b - a) : 5;
        for (int i = 0; i <= steps; i++) {
            double v = lg ? a + i : a + (b - a) * i / steps;
            double shown = lg ? pow(10, v) : v;
            if (axis) {
                fprintf(f, "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#ddd'/>\n", L, PY(v),
                        L + pw, PY(v));
                fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='end'>%g</text>\n", L - 6, PY(v) + 4, shown);
            } else {
                fprintf(f, "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#ddd'/>\n", PX(v), T, PX(v),
                        T + ph);
                fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='middle'>%g</text>\n", PX(v), T + ph + 18,
                        shown);
            }
        }
    }
    fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='middle'>%s</text>\n", L + pw / 2, H - 15, c->xlabel);
    fprintf(f, "<text transform='translate(18,%.1f) rotate(-90)' text-anchor='middle'>%s</text>\n",
            T + ph / 2, c->ylabel);
    if (c->hline > 0) {
        double h = tr(c->hline, c->logy);
        fprintf(f, "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#999' stroke-dasharray='2,3'/>\n",
                L, PY(h), L + pw, PY(h));
        if (c->hline_label)
            fprintf(f, "<text x='%.1f' y='%.1f' fill='#777'>%s</text>\n", L + 4, PY(h) - 4, c->hline_label);
    }
    for (size_t i = 0; i < ns; i++) {
        const char *col = colors[i % 8];
        fprintf(f, "<polyline fill='none' stroke='%s' stroke-width='2'%s points='", col,
                s[i].dashed ? " stroke-dasharray='6,4'" : "");
        for (size_t k = 0; k < s[i].n; k++) {
            double x = s[i].x[k], y = s[i].y[k];
            if ((c->logx && !(x > 0)) || (c->logy && !(y > 0))) continue;
            fprintf(f, "%.1f,%.1f ", PX(tr(x, c->logx)), PY(tr(y, c->logy)));
        }
        fprintf(f, "'/>\n");
        for (size_t k = 0; k < s[i].n; k++) {
            double x = s[i].x[k], y = s[i].y[k];
            if ((c->logx && !(x > 0)) || (c->logy && !(y > 0))) continue;
            fprintf(f, "<circle cx='%.1f' cy='%.1f' r='3.5' fill='%s'/>\n", PX(tr(x, c->logx)),
                    PY(tr(y, c->logy)), col);
            if (s[i].labels && s[i].labels[k])
                fprintf(f, "<text x='%.1f' y='%.1f' font-size='10' fill='%s'>%s</text>\n",
                        PX(tr(x, c->logx)) + 5, PY(tr(y, c->logy)) - 5, col, s[i].labels[k]);
        }
        fprintf(f, "<line x1='%.0f' y1='%.0f' x2='%.0f' y2='%.0f' stroke='%s' stroke-width='2'/>\n",
                W - R + 15, T + 12 + 18.0 * i, W - R + 40, T + 12 + 18.0 * i, col);
        fprintf(f, "<text x='%.0f' y='%.0f'>%s</text>\n", W - R + 46, T + 16 + 18.0 * i, s[i].name);
    }
    fprintf(f, "</svg>\n");
#undef PX
#undef PY
    return fclose(f) == 0 ? 0 : -1;
}
