/* NRRD files written by teem's own tool (`unu`, Debian teem-apps), not by us:
 * attached and detached headers, gzip and raw data, byte and line skips,
 * cell centring, rotated space directions.  Each must load to the grid unu
 * was given, every voxel (to 1e-12), and its exact line integrals must agree
 * with an independent march of the voxels we wrote. */
#include "testutil.h"

#include <unistd.h>

#define NX 7
#define NY 6
#define NZ 5

static float vals[NX * NY * NZ];
static char unu[64];

/* teem's unu, as Debian names it (teem-unu) or as teem does (unu); "" if absent. */
static void find_unu(void) {
    FILE *p = popen("command -v teem-unu || command -v unu", "r");
    unu[0] = 0;
    if (p) {
        if (fgets(unu, sizeof unu, p)) unu[strcspn(unu, "\n")] = 0;
        pclose(p);
    }
}

static int run(const char *cmd) {
    char full[2048];
    snprintf(full, sizeof full, "cd %s && %s %s > unu-%ld.log 2>&1", VXT_BINARY_DIR, unu, cmd,
             (long)getpid());
    int rc = system(full);
    if (rc != 0) fprintf(stderr, "unu failed (%d): %s\n", rc, full);
    return rc == 0;
}

static void write_file(const char *name, const char *prefix, size_t plen) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", VXT_BINARY_DIR, name);
    FILE *f = fopen(path, "wb");
    CHECK(f != NULL);
    if (!f) return;
    if (plen) fwrite(prefix, 1, plen, f);
    fwrite(vals, sizeof vals, 1, f); /* little-endian on every machine CI runs */
    fclose(f);
}

/* Trilinear value of our voxels at index-space point x (0 outside the lattice). */
static double field(const double x[3]) {
    const int n[3] = {NX, NY, NZ};
    int i[3];
    double f[3];
    for (int a = 0; a < 3; a++) {
        if (!(x[a] >= 0) || x[a] > n[a] - 1) return 0;
        i[a] = (int)x[a] > n[a] - 2 ? n[a] - 2 : (int)x[a];
        f[a] = x[a] - i[a];
    }
    double s = 0;
    for (int c = 0; c < 8; c++) {
        double w = 1;
        int at[3];
        for (int a = 0; a < 3; a++) {
            int up = (c >> a) & 1;
            w *= up ? f[a] : 1 - f[a];
            at[a] = i[a] + up;
        }
        s += w * vals[at[0] + NX * (at[1] + NY * at[2])];
    }
    return s;
}

/* The independent reference: a midpoint march of our own interpolant in index
 * space over the part of the line inside the lattice (the field is cut at its
 * border, a jump the midpoint rule must not straddle); kinks inside cost O(h^2). */
static double march(const double o[3], const double d[3], const double sp[3]) {
    const double lo[3] = {0, 0, 0}, hi[3] = {(NX - 1) * sp[0], (NY - 1) * sp[1], (NZ - 1) * sp[2]};
    const int n[3] = {NX, NY, NZ};
    double t0, t1;
    if (!test_clip(lo, hi, o, d, &t0, &t1)) return 0;
    if (t0 < 0) t0 = 0;
    if (!(t1 > t0)) return 0;
    const long steps = 200000;
    const double h = (t1 - t0) / steps;
    double s = 0;
    for (long i = 0; i < steps; i++) {
        double t = t0 + (i + 0.5) * h, x[3];
        for (int a = 0; a < 3; a++) {
            x[a] = (o[a] + t * d[a]) / sp[a];
            x[a] = x[a] < 0 ? 0 : x[a] > n[a] - 1 ? n[a] - 1 : x[a]; /* rounding at the ends */
        }
        s += field(x);
    }
    return s * h;
}

/* Load `name`, check the grid, every voxel and a few line integrals. */
static void check_file(const char *name, const double sp[3], const double *rot_origin) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", VXT_BINARY_DIR, name);
    vxt_volume *v = NULL;
    vxt_diag d;
    vxt_result r = vxt_volume_load_nrrd(path, NULL, &v, &d);
    if (r != VXT_OK) fprintf(stderr, "%s: %s\n", name, d.message);
    CHECK_RC(r, VXT_OK);
    if (!v) return;
    uint32_t dims[3];
    double spacing[3], org[3];
    vxt_volume_grid(v, dims, spacing, org);
    CHECK(dims[0] == NX && dims[1] == NY && dims[2] == NZ);
    for (int a = 0; a < 3; a++)
        CHECK_NEAR(spacing[a], sp[a], 1e-12);
    int bad = 0;
    for (int k = 0; k < NZ; k++)
        for (int j = 0; j < NY; j++)
            for (int i = 0; i < NX; i++) {
                double p[3] = {org[0] + i * sp[0], org[1] + j * sp[1], org[2] + k * sp[2]};
                /* i * 0.7 / 0.7 may miss i by an ulp: not bit for bit, but any
                 * misplaced or misread voxel is off by far more than this */
                if (!(fabs(vxt_volume_density(v, p) - vals[i + NX * (j + NY * k)]) <= 1e-12)) bad++;
            }
    CHECK(bad == 0);
    double m[12];
    int rotated = vxt_volume_transform(v, m);
    CHECK(rotated == (rot_origin != NULL));
    if (rot_origin) /* world = origin + i d0 + j d1 + k d2 (the directions unu was given) */
        for (int q = 0; q < 3; q++) {
            CHECK_NEAR(m[4 * q + 3], rot_origin[q], 1e-12);
            CHECK_NEAR(m[4 * q + 0] * sp[0], rot_origin[3 + q], 1e-12);
            CHECK_NEAR(m[4 * q + 1] * sp[1], rot_origin[6 + q], 1e-12);
            CHECK_NEAR(m[4 * q + 2] * sp[2], rot_origin[9 + q], 1e-12);
        }
    double lo[3], hi[3];
    vxt_volume_bounds(v, lo, hi);
    uint64_t rng = 3;
    for (int i = 0; i < 6; i++) {
        double o[3], dd[3], oi[3];
        vxt_random_line(&rng, lo, hi, o, dd);
        for (int a = 0; a < 3; a++)
            oi[a] = o[a] - org[a];
        double exact = vxt_volume_integrate(v, o, dd, 0, INFINITY), ref = march(oi, dd, sp);
        CHECK_NEAR(exact, ref, 1e-6 * ref + 1e-9);
    }
    /* and it bakes */
    vxt_source src;
    vxt_source_from_volume(v, &src);
    vxt_bake_options bo;
    vxt_bake_options_init(&bo);
    bo.cells = 4;
    vxt_texture *t = NULL;
    CHECK_RC(vxt_bake(&src, &bo, &t, NULL), VXT_OK);
    vxt_texture_free(t);
    vxt_volume_free(v);
}

static void make_values(void) {
    uint64_t rng = 11;
    for (size_t i = 0; i < sizeof vals / sizeof *vals; i++)
        vals[i] = (float)(2 * test_uniform(&rng));
}

/* Whether unu is here; a skip is said, and in CI (which installs teem-apps,
 * scripts/deps.sh) it is a failure. */
static int have_unu(void) {
    find_unu();
    if (unu[0]) return 1;
    printf("SKIP: teem's unu not found (Debian teem-apps)\n");
    CHECK(getenv("CI") == NULL);
    return 0;
}

static void test_unu_files(void) {
    if (!have_unu()) return;
    make_values();
    write_file("unu-v.raw", NULL, 0);
    static const char skip[100] = "a 100-byte preamble before the samples";
    write_file("unu-bs.raw", skip, sizeof skip);
    static const char lines[] = "first line\nsecond line\n";
    write_file("unu-ls.raw", lines, sizeof lines - 1);
    const double sp[3] = {0.5, 0.6, 0.7};
    CHECK(run("make -i unu-v.raw -t float -s 7 6 5 -sp 0.5 0.6 0.7 -o unu-plain.nrrd"));
    CHECK(run("save -f nrrd -e gzip -i unu-plain.nrrd -o unu-gz-attached.nrrd"));
    CHECK(run("save -f nrrd -e gzip -i unu-plain.nrrd -o unu-gz-detached.nhdr"));
    CHECK(run("make -h -i unu-bs.raw -t float -s 7 6 5 -sp 0.5 0.6 0.7 -bs 100 -o unu-byteskip.nhdr"));
    CHECK(run("make -h -i unu-ls.raw -t float -s 7 6 5 -sp 0.5 0.6 0.7 -ls 2 -o unu-lineskip.nhdr"));
    CHECK(run("make -i unu-v.raw -t float -s 7 6 5 -sp 0.5 0.6 0.7 -cn cell cell cell -o unu-cell.nrrd"));
    CHECK(run("make -i unu-v.raw -t float -s 7 6 5 -spc RAS -orig \"(1,2,3)\" "
              "-dirs \"(0,0.5,0) (-0.6,0,0) (0,0,0.7)\" -o unu-rotated.nrrd"));
    check_file("unu-plain.nrrd", sp, NULL);
    check_file("unu-gz-attached.nrrd", sp, NULL);
    check_file("unu-gz-detached.nhdr", sp, NULL);
    check_file("unu-byteskip.nhdr", sp, NULL);
    check_file("unu-lineskip.nhdr", sp, NULL);
    check_file("unu-cell.nrrd", sp, NULL);
    const double rot[12] = {1, 2, 3, 0, 0.5, 0, -0.6, 0, 0, 0, 0, 0.7};
    check_file("unu-rotated.nrrd", sp, rot);
}

/* What unu writes that is not a scalar density, and a sheared grid, are
 * refused with the field named. */
static void test_unu_refusals(void) {
    if (!have_unu()) return;
    make_values();
    write_file("unu-r.raw", NULL, 0);
    static const struct {
        const char *cmd, *file, *want;
    } cases[] = {
        {"make -i unu-r.raw -t float -s 7 6 5 -spc RAS -orig \"(0,0,0)\" "
         "-dirs \"(0.5,0,0) (0.3,0.6,0) (0,0,0.7)\" -o unu-shear.nrrd",
         "unu-shear.nrrd", "not orthogonal"},
        {"make -i unu-r.raw -t float -s 3 7 10 -k 3-vector domain domain -o unu-vector.nrrd",
         "unu-vector.nrrd", "kinds"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        CHECK(run(cases[i].cmd));
        char path[512];
        snprintf(path, sizeof path, "%s/%s", VXT_BINARY_DIR, cases[i].file);
        vxt_volume *v = NULL;
        vxt_diag d;
        CHECK_RC(vxt_volume_load_nrrd(path, NULL, &v, &d), VXT_ERR_PARSE);
        CHECK(strstr(d.message, cases[i].want) != NULL && strstr(d.message, cases[i].file) != NULL);
        printf("%s: %s\n", cases[i].file, d.message);
    }
}

int main(int argc, char **argv) {
    TEST_CASE("unu_files", test_unu_files());
    TEST_CASE("unu_refusals", test_unu_refusals());
    return test_report("test_nrrd");
}
