#include "svg.h"

#include <math.h>
#include <stdio.h>

static const char *colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                               "#9467bd", "#8c564b", "#e377c2", "#17becf"};

static double tr(double v, int lg) {
    return lg ? log10(v) : v;
}

/* The plot area and the data range it shows (transformed on log axes). */
typedef struct frame {
    double x0, x1, y0, y1;
    double W, H, L, R, T, B, pw, ph;
} frame;

static double px(const frame *F, double v) {
    return F->L + (v - F->x0) / (F->x1 - F->x0) * F->pw;
}
static double py(const frame *F, double v) {
    return F->T + F->ph - (v - F->y0) / (F->y1 - F->y0) * F->ph;
}
static int plotted(const svg_chart *c, double x, double y) {
    return !((c->logx && !(x > 0)) || (c->logy && !(y > 0)));
}

static void data_range(const svg_chart *c, const svg_series *s, size_t ns, frame *F) {
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (size_t i = 0; i < ns; i++)
        for (size_t k = 0; k < s[i].n; k++) {
            double x = s[i].x[k], y = s[i].y[k];
            if (!plotted(c, x, y) || !isfinite(x) || !isfinite(y)) continue;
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
    *F = (frame){x0, x1, y0, y1, 760, 480, 80, 200, 40, 60, 0, 0};
    F->pw = F->W - F->L - F->R;
    F->ph = F->H - F->T - F->B;
}

/* Ticks: decades on log axes, 5 divisions on linear ones. */
static void axes(FILE *f, const svg_chart *c, const frame *F) {
    for (int axis = 0; axis < 2; axis++) {
        int lg = axis ? c->logy : c->logx;
        double a = axis ? F->y0 : F->x0, b = axis ? F->y1 : F->x1;
        int steps = lg ? (int)(b - a) : 5;
        for (int i = 0; i <= steps; i++) {
            double v = lg ? a + i : a + (b - a) * i / steps;
            double shown = lg ? pow(10, v) : v;
            if (axis) {
                fprintf(f, "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#ddd'/>\n", F->L, py(F, v),
                        F->L + F->pw, py(F, v));
                fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='end'>%g</text>\n", F->L - 6, py(F, v) + 4,
                        shown);
            } else {
                fprintf(f, "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#ddd'/>\n", px(F, v), F->T,
                        px(F, v), F->T + F->ph);
                fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='middle'>%g</text>\n", px(F, v),
                        F->T + F->ph + 18, shown);
            }
        }
    }
    fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='middle'>%s</text>\n", F->L + F->pw / 2, F->H - 15,
            c->xlabel);
    fprintf(f, "<text transform='translate(18,%.1f) rotate(-90)' text-anchor='middle'>%s</text>\n",
            F->T + F->ph / 2, c->ylabel);
    if (c->hline > 0) {
        double h = tr(c->hline, c->logy);
        fprintf(f, "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#999' stroke-dasharray='2,3'/>\n",
                F->L, py(F, h), F->L + F->pw, py(F, h));
        if (c->hline_label)
            fprintf(f, "<text x='%.1f' y='%.1f' fill='#777'>%s</text>\n", F->L + 4, py(F, h) - 4,
                    c->hline_label);
    }
}

/* One series: its line, its points with their labels, its legend entry. */
static void series(FILE *f, const svg_chart *c, const svg_series *s, size_t i, const frame *F) {
    const char *col = colors[i % 8];
    fprintf(f, "<polyline fill='none' stroke='%s' stroke-width='2'%s points='", col,
            s->dashed ? " stroke-dasharray='6,4'" : "");
    for (size_t k = 0; k < s->n; k++)
        if (plotted(c, s->x[k], s->y[k]))
            fprintf(f, "%.1f,%.1f ", px(F, tr(s->x[k], c->logx)), py(F, tr(s->y[k], c->logy)));
    fprintf(f, "'/>\n");
    for (size_t k = 0; k < s->n; k++) {
        if (!plotted(c, s->x[k], s->y[k])) continue;
        double X = px(F, tr(s->x[k], c->logx)), Y = py(F, tr(s->y[k], c->logy));
        fprintf(f, "<circle cx='%.1f' cy='%.1f' r='3.5' fill='%s'/>\n", X, Y, col);
        if (s->labels && s->labels[k])
            fprintf(f, "<text x='%.1f' y='%.1f' font-size='10' fill='%s'>%s</text>\n", X + 5, Y - 5, col,
                    s->labels[k]);
    }
    fprintf(f, "<line x1='%.0f' y1='%.0f' x2='%.0f' y2='%.0f' stroke='%s' stroke-width='2'/>\n",
            F->W - F->R + 15, F->T + 12 + 18.0 * i, F->W - F->R + 40, F->T + 12 + 18.0 * i, col);
    fprintf(f, "<text x='%.0f' y='%.0f'>%s</text>\n", F->W - F->R + 46, F->T + 16 + 18.0 * i, s->name);
}

int svg_write(const char *path, const svg_chart *c, const svg_series *s, size_t ns) {
    frame F;
    data_range(c, s, ns, &F);
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fprintf(f,
            "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' font-family='sans-serif' "
            "font-size='12'>\n<rect width='100%%' height='100%%' fill='white'/>\n",
            F.W, F.H);
    fprintf(f, "<text x='%.0f' y='22' font-size='15' font-weight='bold'>%s</text>\n", F.L, c->title);
    fprintf(f, "<rect x='%.0f' y='%.0f' width='%.0f' height='%.0f' fill='none' stroke='#444'/>\n", F.L, F.T,
            F.pw, F.ph);
    axes(f, c, &F);
    for (size_t i = 0; i < ns; i++)
        series(f, c, &s[i], i, &F);
    fprintf(f, "</svg>\n");
    return fclose(f) == 0 ? 0 : -1;
}
