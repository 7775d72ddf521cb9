/* Analytic scenes: isotropic Gaussians and homogeneous spheres, with exact
 * line integrals, and the text scene format. */
#include "noise.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct item {
    int kind; /* 0 gaussian, 1 sphere, 2 noise cloud */
    double c[3], r, density;
    vxt__noise_cloud *noise; /* kind 2 */
} item;

struct vxt_scene {
    vxt_allocator alloc;
    const vxt_allocator *ap;
    double lo[3], hi[3];
    int box_set;
    item *items;
    size_t count, cap;
};

vxt_result vxt_scene_create(const vxt_allocator *a, vxt_scene **out) {
    if (!out) return VXT_ERR_INVALID_ARG;
    *out = NULL;
    vxt_scene *s = vxt__calloc(a, 1, sizeof *s);
    if (!s) return VXT_ERR_NOMEM;
    if (a) {
        s->alloc = *a;
        s->ap = &s->alloc;
    }
    for (int i = 0; i < 3; i++) {
        s->lo[i] = 0;
        s->hi[i] = 1;
    }
    *out = s;
    return VXT_OK;
}

void vxt_scene_free(vxt_scene *s) {
    if (!s) return;
    const vxt_allocator *a = s->ap;
    for (size_t i = 0; i < s->count; i++)
        vxt__free(a, s->items[i].noise);
    vxt__free(a, s->items);
    vxt__free(a, s);
}

static int finite3(const double v[3]) {
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

vxt_result vxt_scene_set_box(vxt_scene *s, const double lo[3], const double hi[3]) {
    if (!s || !lo || !hi || !finite3(lo) || !finite3(hi)) return VXT_ERR_INVALID_ARG;
    for (int i = 0; i < 3; i++)
        if (!(lo[i] < hi[i])) return VXT_ERR_INVALID_ARG;
    memcpy(s->lo, lo, sizeof s->lo);
    memcpy(s->hi, hi, sizeof s->hi);
    s->box_set = 1;
    return VXT_OK;
}

/* Items whose extent (Gaussians: 4 sigma) reaches past this from the origin
 * are refused: distances and their squares must stay finite, or the closed
 * forms give NaN (a fuzzed "gaussian ... 6e307" did). */
#define SCENE_MAX_COORD 1e150

static vxt_result add_item(vxt_scene *s, int kind, const double c[3], double r, double density) {
    if (!s || !c || !finite3(c) || !(r > 0) || !isfinite(r) || !(density >= 0) || !isfinite(density))
        return VXT_ERR_INVALID_ARG;
    for (int i = 0; i < 3; i++)
        if (!(fabs(c[i]) + (kind == 0 ? 4 * r : r) <= SCENE_MAX_COORD)) return VXT_ERR_INVALID_ARG;
    if (s->count == s->cap) {
        size_t cap = s->cap ? s->cap * 2 : 16;
        item *n = vxt__realloc(s->ap, s->items, cap * sizeof *n);
        if (!n) return VXT_ERR_NOMEM;
        s->items = n;
        s->cap = cap;
    }
    item *it = &s->items[s->count++];
    it->kind = kind;
    memcpy(it->c, c, sizeof it->c);
    it->r = r;
    it->density = density;
    it->noise = NULL;
    if (!s->box_set) {
        /* Until a box is given, it bounds the items (Gaussians to 4 sigma). */
        double ext = kind == 0 ? 4 * r : r;
        for (int i = 0; i < 3; i++) {
            double a = c[i] - ext, b = c[i] + ext;
            if (s->count == 1 || a < s->lo[i]) s->lo[i] = a;
            if (s->count == 1 || b > s->hi[i]) s->hi[i] = b;
        }
    }
    return VXT_OK;
}

vxt_result vxt_scene_add_noise(vxt_scene *s, const double c[3], const double r[3], double density,
                               int octaves, uint32_t seed) {
    if (!s || !c || !r || !finite3(c) || !finite3(r) || octaves < 1 || octaves > 12)
        return VXT_ERR_INVALID_ARG;
    for (int i = 0; i < 3; i++)
        if (!(r[i] > 0)) return VXT_ERR_INVALID_ARG;
    vxt__noise_cloud *n = vxt__malloc(s->ap, sizeof *n);
    if (!n) return VXT_ERR_NOMEM;
    int box_was_set = s->box_set;
    double rmax = fmax(r[0], fmax(r[1], r[2]));
    vxt_result res = add_item(s, 2, c, rmax, density);
    if (res != VXT_OK) {
        vxt__free(s->ap, n);
        return res;
    }
    vxt__noise_init(n, c, r, density, octaves, seed);
    s->items[s->count - 1].noise = n;
    if (!box_was_set) /* add_item bounded the sphere of radius max(r): tighten to the ellipsoid */
        for (int i = 0; i < 3; i++) {
            if (s->count == 1 || c[i] - r[i] < s->lo[i]) s->lo[i] = c[i] - r[i];
            if (s->count == 1 || c[i] + r[i] > s->hi[i]) s->hi[i] = c[i] + r[i];
        }
    return VXT_OK;
}

vxt_result vxt_scene_add_gaussian(vxt_scene *s, const double c[3], double sigma, double density) {
    return add_item(s, 0, c, sigma, density);
}

vxt_result vxt_scene_add_sphere(vxt_scene *s, const double c[3], double radius, double density) {
    return add_item(s, 1, c, radius, density);
}

void vxt_scene_box(const vxt_scene *s, double lo[3], double hi[3]) {
    if (!s) {
        memset(lo, 0, 3 * sizeof *lo);
        memset(hi, 0, 3 * sizeof *hi);
        return;
    }
    memcpy(lo, s->lo, sizeof s->lo);
    memcpy(hi, s->hi, sizeof s->hi);
}

static int inside_box(const vxt_scene *s, const double p[3]) {
    for (int i = 0; i < 3; i++)
        if (p[i] < s->lo[i] || p[i] > s->hi[i]) return 0;
    return 1;
}

double vxt_scene_density(const vxt_scene *s, const double p[3]) {
    if (!inside_box(s, p)) return 0;
    double sum = 0;
    for (size_t i = 0; i < s->count; i++) {
        const item *it = &s->items[i];
        double r2 = 0;
        for (int k = 0; k < 3; k++)
            r2 += (p[k] - it->c[k]) * (p[k] - it->c[k]);
        if (it->kind == 0)
            sum += it->density * exp(-r2 / (2 * it->r * it->r));
        else if (it->kind == 2)
            sum += vxt__noise_density(it->noise, p);
        else if (r2 <= it->r * it->r)
            sum += it->density;
    }
    return sum;
}

/* erf(b) - erf(a) without cancellation in the tails. */
static double erf_diff(double a, double b) {
    if (a > 0 && b > 0) return erfc(a) - erfc(b);
    if (a < 0 && b < 0) return erfc(-b) - erfc(-a);
    return erf(b) - erf(a);
}

double vxt_scene_integrate(const vxt_scene *s, const double o[3], const double d[3], double t0, double t1) {
    double c0, c1;
    if (!vxt__clip_box(s->lo, s->hi, o, d, &c0, &c1)) return 0;
    if (c0 > t0) t0 = c0;
    if (c1 < t1) t1 = c1;
    if (!(t1 > t0)) return 0;
    double sum = 0;
    for (size_t i = 0; i < s->count; i++) {
        const item *it = &s->items[i];
        if (it->kind == 2) {
            sum += vxt__noise_integrate(it->noise, o, d, t0, t1);
            continue;
        }
        double cp[3] = {it->c[0] - o[0], it->c[1] - o[1], it->c[2] - o[2]};
        double tc = cp[0] * d[0] + cp[1] * d[1] + cp[2] * d[2];
        double q[3] = {cp[0] - tc * d[0], cp[1] - tc * d[1], cp[2] - tc * d[2]};
        double b2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2]; /* squared miss distance */
        if (it->kind == 0) {
            double sg = it->r, k = 1.0 / (sg * 1.41421356237309504880);
            sum += it->density * exp(-b2 / (2 * sg * sg)) * sg * 1.25331413731550025121 *
                   erf_diff((t0 - tc) * k, (t1 - tc) * k);
        } else {
            double h2 = it->r * it->r - b2;
            if (h2 <= 0) continue;
            double h = sqrt(h2);
            double a = tc - h > t0 ? tc - h : t0, b = tc + h < t1 ? tc + h : t1;
            if (b > a) sum += it->density * (b - a);
        }
    }
    return sum;
}

/* ---- text format ---- */

/* The numbers after an item's keyword; -1: too many, -2: token *got (copied
 * into bad) is not a finite number. */
static int parse_numbers(const char *p, const char *end, double *v, int want, int *got, char bad[24]) {
    int n = 0;
    while (p < end) {
        while (p < end && (*p == ' ' || *p == '\t' || *p == '\r'))
            p++;
        if (p >= end) break;
        if (n == want) return -1; /* too many */
        char buf[64];
        size_t len = 0;
        while (p < end && !isspace((unsigned char)*p) && len < sizeof buf - 1)
            buf[len++] = *p++;
        buf[len] = 0;
        char *e;
        errno = 0;
        double x = strtod(buf, &e);
        if ((p < end && !isspace((unsigned char)*p)) || *e || e == buf || errno == ERANGE || !isfinite(x)) {
            snprintf(bad, 24, "%.20s%s", buf, len > 20 ? "..." : "");
            *got = n;
            return -2;
        }
        v[n++] = x;
    }
    *got = n;
    return 0;
}

vxt_result vxt_scene_parse(vxt_scene *s, const char *text, size_t len, const char *name, vxt_diag *diag) {
    VXT__FAIL_IF(!s || (!text && len), diag, VXT_ERR_INVALID_ARG, "no scene or text");
    if (!name) name = "<scene>";
    const char *p = text, *end = text + len;
    int line = 0, items = 0, box_line = 0;
    while (p < end) {
        line++;
        const char *eol = memchr(p, '\n', (size_t)(end - p));
        if (!eol) eol = end;
        const char *q = p, *stop = eol;
        const char *hash = memchr(q, '#', (size_t)(stop - q));
        if (hash) stop = hash;
        VXT__FAIL_IF(memchr(q, '\0', (size_t)(stop - q)), diag, VXT_ERR_PARSE,
                     "%s:%d: NUL byte in scene text", name, line);
        while (q < stop && isspace((unsigned char)*q))
            q++;
        if (q < stop) {
            const char *w = q;
            while (q < stop && !isspace((unsigned char)*q))
                q++;
            size_t wl = (size_t)(q - w);
            struct {
                const char *kw;
                int n;
                const char *form;
            } kinds[] = {{"box", 6, "box xmin ymin zmin xmax ymax zmax"},
                         {"gaussian", 5, "gaussian cx cy cz sigma density"},
                         {"sphere", 5, "sphere cx cy cz radius density"},
                         {"noise", 9, "noise cx cy cz rx ry rz density octaves seed"}};
            int k = -1;
            for (int i = 0; i < 4; i++)
                if (wl == strlen(kinds[i].kw) && !memcmp(w, kinds[i].kw, wl)) k = i;
            VXT__FAIL_IF(k < 0, diag, VXT_ERR_PARSE,
                         "%s:%d: unknown item '%.*s' (expected box, gaussian, sphere or noise)", name, line,
                         (int)(wl > 40 ? 40 : wl), w);
            double v[9];
            int got = 0;
            char bad[24] = "";
            int rc = parse_numbers(q, stop, v, kinds[k].n, &got, bad);
            if (rc == -2) {
                char field[24] = "?"; /* the got-th name after the keyword in the form */
                const char *f = kinds[k].form;
                for (int i = 0; i <= got && f; i++)
                    f = strchr(f, ' ') ? strchr(f, ' ') + 1 : NULL;
                if (f) snprintf(field, sizeof field, "%.*s", (int)strcspn(f, " "), f);
                return vxt__fail(diag, VXT_ERR_PARSE, "%s:%d: %s %s is '%s', not a finite number (%s)", name,
                                 line, kinds[k].kw, field, bad, kinds[k].form);
            }
            VXT__FAIL_IF(rc == -1 || got != kinds[k].n, diag, VXT_ERR_PARSE, "%s:%d: expected %d numbers: %s",
                         name, line, kinds[k].n, kinds[k].form);
            vxt_result r;
            if (k == 0) {
                VXT__FAIL_IF(box_line, diag, VXT_ERR_PARSE,
                             "%s:%d: a second 'box' line (the first is on line %d)", name, line, box_line);
                box_line = line;
                r = vxt_scene_set_box(s, v, v + 3);
                VXT__FAIL_IF(r != VXT_OK, diag, VXT_ERR_PARSE, "%s:%d: box needs min < max on every axis",
                             name, line);
            } else if (k == 3) {
                VXT__FAIL_IF(v[7] != floor(v[7]) || v[7] < 1 || v[7] > 12 || v[8] != floor(v[8]) ||
                                 v[8] < 0 || v[8] > 4294967295.0,
                             diag, VXT_ERR_PARSE,
                             "%s:%d: noise needs an integer octaves in 1 .. 12 and an integer seed >= 0",
                             name, line);
                r = vxt_scene_add_noise(s, v, v + 3, v[6], (int)v[7], (uint32_t)v[8]);
                VXT__FAIL_IF(r == VXT_ERR_NOMEM, diag, r, "%s:%d: out of memory", name, line);
                VXT__FAIL_IF(
                    r != VXT_OK, diag, VXT_ERR_PARSE,
                    "%s:%d: noise needs radii > 0, density >= 0 and its extent within 1e150 of the origin",
                    name, line);
                items++;
            } else {
                r = k == 1 ? vxt_scene_add_gaussian(s, v, v[3], v[4])
                           : vxt_scene_add_sphere(s, v, v[3], v[4]);
                VXT__FAIL_IF(r == VXT_ERR_NOMEM, diag, r, "%s:%d: out of memory", name, line);
                VXT__FAIL_IF(r != VXT_OK, diag, VXT_ERR_PARSE,
                             "%s:%d: %s needs %s > 0, density >= 0 and its extent within 1e150 of the origin",
                             name, line, kinds[k].kw, k == 1 ? "sigma" : "radius");
                items++;
            }
        }
        p = eol < end ? eol + 1 : end;
    }
    (void)items;
    return VXT_OK;
}

size_t vxt_scene_item_count(const vxt_scene *s) {
    return s ? s->count : 0;
}

vxt_result vxt_scene_load(vxt_scene *s, const char *path, vxt_diag *diag) {
    VXT__FAIL_IF(!s || !path, diag, VXT_ERR_INVALID_ARG, "no scene or path");
    FILE *f;
    uint64_t fsize;
    VXT__FORWARD(vxt__open_regular(path, &f, &fsize, diag));
    size_t cap = 4096, len = 0;
    const size_t max = 64u << 20;
    char *buf = vxt__malloc(s->ap, cap);
    vxt_result r = VXT_OK;
    while (buf) {
        if (len == cap) {
            if (cap >= max) {
                r = vxt__fail(diag, VXT_ERR_LIMIT, "%s: scene text larger than 64 MiB", path);
                break;
            }
            char *n = vxt__realloc(s->ap, buf, cap * 2);
            if (!n) {
                r = vxt__fail(diag, VXT_ERR_NOMEM, "%s: out of memory", path);
                break;
            }
            buf = n;
            cap *= 2;
        }
        size_t got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (got == 0) {
            if (ferror(f)) r = vxt__fail(diag, VXT_ERR_IO, "%s: read error", path);
            break;
        }
    }
    fclose(f);
    VXT__FAIL_IF(!buf, diag, VXT_ERR_NOMEM, "%s: out of memory", path);
    if (r == VXT_OK) r = vxt_scene_parse(s, buf, len, path, diag);
    vxt__free(s->ap, buf);
    return r;
}
