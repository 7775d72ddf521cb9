/* Voxel-grid sources: the exact integrator against a fine march, tight bounds,
 * the raw and NRRD importers (detached, attached, LIST, gzip) with their error
 * messages, and the real volumes of ../shared/data baked and checked against
 * the exact answer. */
#include "testutil.h"

#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

static const char *data_dir = VXT_SOURCE_DIR "/../shared/data";

static double rel_err(double a, double b) {
    return fabs(a - b) / (fabs(b) + 1e-3);
}

static vxt_volume *synthetic(vxt_filter filter) {
    uint32_t dims[3] = {7, 5, 6};
    float vals[7 * 5 * 6];
    uint64_t rng = 77;
    for (int i = 0; i < 7 * 5 * 6; i++)
        vals[i] = (float)(test_uniform(&rng) < 0.3 ? 0 : 2 * test_uniform(&rng));
    vals[0] = 0;
    double sp[3] = {0.5, 0.25, 1.0}, org[3] = {-1, 2, 0.5};
    vxt_volume_options o;
    vxt_volume_options_init(&o);
    o.filter = filter;
    vxt_volume *v = NULL;
    vxt_diag d;
    if (vxt_volume_create(dims, VXT_VOXEL_F32, 0, vals, sizeof vals, sp, org, &o, &v, &d) != VXT_OK) {
        fprintf(stderr, "%s\n", d.message);
        abort();
    }
    return v;
}

static void test_exact_vs_march(void) {
    for (int fl = 0; fl < 2; fl++) {
        vxt_volume *v = synthetic((vxt_filter)fl);
        double lo[3], hi[3];
        CHECK(vxt_volume_bounds(v, lo, hi) == 1);
        uint64_t rng = 5;
        double worst = 0;
        for (int i = 0; i < 300; i++) {
            double o[3], d[3];
            vxt_random_line(&rng, lo, hi, o, d);
            double e = vxt_volume_integrate(v, o, d, 0, INFINITY);
            double m = vxt_volume_march(v, o, d, 0, INFINITY, 2e-5);
            worst = fmax(worst, rel_err(e, m));
        }
        printf("synthetic %s: exact vs 2e-5-step march, worst relative difference %.3g\n",
               fl ? "nearest" : "trilinear", worst);
        /* trilinear: a cubic per cell, so the midpoint march converges fast;
         * nearest: jumps at cell faces make the march first order (h / cell) */
        CHECK(worst < (fl ? 1e-3 : 1e-6));
        /* axis-aligned rays along cell faces and through voxel centres */
        double o[3] = {-1, 2.25, -5}, d[3] = {0, 0, 1};
        CHECK_NEAR(vxt_volume_integrate(v, o, d, 0, INFINITY), vxt_volume_march(v, o, d, 0, INFINITY, 1e-5),
                   1e-3);
        /* additivity */
        double oo[3] = {-2, 2.5, 2.0}, dd[3] = {0.8, 0.36, 0.48};
        double whole = vxt_volume_integrate(v, oo, dd, 0, 10);
        double split = vxt_volume_integrate(v, oo, dd, 0, 1.7) + vxt_volume_integrate(v, oo, dd, 1.7, 10);
        CHECK_NEAR(whole, split, 1e-9 * (1 + whole));
        vxt_volume_free(v);
    }
}

static void test_conventions(void) {
    /* u8 v/255 * scale, voxel centres at origin + i * spacing, zero outside */
    uint8_t vox[8] = {0, 255, 0, 0, 0, 0, 0, 51};
    uint32_t dims[3] = {2, 2, 2};
    double sp[3] = {2, 2, 2}, org[3] = {10, 0, 0};
    vxt_volume_options o;
    vxt_volume_options_init(&o);
    o.scale = 3;
    vxt_volume *v = NULL;
    CHECK_RC(vxt_volume_create(dims, VXT_VOXEL_U8, 0, vox, 8, sp, org, &o, &v, NULL), VXT_OK);
    double p1[3] = {12, 0, 0}, mid[3] = {11, 1, 1}, out[3] = {12.01, 0, 0};
    CHECK_NEAR(vxt_volume_density(v, p1), 3.0, 1e-6);
    CHECK_NEAR(vxt_volume_density(v, mid), 3 * (1 + 0.2) / 8, 1e-6);
    CHECK(vxt_volume_density(v, out) == 0);
    CHECK_NEAR(vxt_volume_max_density(v), 3.0, 1e-6);
    vxt_volume_free(v);
    /* i16 clamps negatives, u16 and big-endian */
    uint8_t be[16] = {0x7f, 0xff, 0x80, 0x00, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    CHECK_RC(vxt_volume_create(dims, VXT_VOXEL_I16, 1, be, 16, sp, org, NULL, &v, NULL), VXT_OK);
    double p0[3] = {10, 0, 0};
    CHECK_NEAR(vxt_volume_density(v, p0), 1.0, 1e-9);
    CHECK(vxt_volume_density(v, p1) == 0); /* 0x8000 = -32768 -> 0 */
    vxt_volume_free(v);
    CHECK_RC(vxt_volume_create(dims, VXT_VOXEL_U16, 1, be, 16, sp, org, NULL, &v, NULL), VXT_OK);
    CHECK_NEAR(vxt_volume_density(v, p1), 32768.0 / 65535, 1e-9);
    vxt_volume_free(v);
    /* transfer function: value -> extinction, then scale */
    double tv[2] = {0.1, 0.5}, te[2] = {0, 4};
    vxt_volume_options_init(&o);
    o.transfer_values = tv;
    o.transfer_extinction = te;
    o.transfer_count = 2;
    CHECK_RC(vxt_volume_create(dims, VXT_VOXEL_U8, 0, vox, 8, sp, org, &o, &v, NULL), VXT_OK);
    CHECK_NEAR(vxt_volume_density(v, p1), 4.0, 1e-6);
    double last[3] = {12, 2, 2};
    CHECK_NEAR(vxt_volume_density(v, last), 4 * (0.2 - 0.1) / 0.4, 1e-6);
    vxt_volume_free(v);
    /* tight bounds: non-zero voxels 1 and 7 span the whole grid; pad one voxel */
    uint8_t one[27] = {0};
    one[13] = 9; /* centre voxel of 3x3x3 */
    uint32_t d3[3] = {3, 3, 3};
    double sp1[3] = {1, 1, 1};
    CHECK_RC(vxt_volume_create(d3, VXT_VOXEL_U8, 0, one, 27, sp1, NULL, NULL, &v, NULL), VXT_OK);
    double lo[3], hi[3];
    CHECK(vxt_volume_bounds(v, lo, hi) == 1);
    CHECK(lo[0] == 0 && hi[0] == 2 && lo[2] == 0 && hi[2] == 2);
    vxt_source src;
    vxt_source_from_volume(v, &src);
    CHECK(src.box_min[1] == 0 && src.box_max[1] == 2 && src.integrate != NULL);
    vxt_volume_free(v);
    vxt_diag d;
    CHECK_RC(vxt_volume_create(dims, VXT_VOXEL_U8, 0, vox, 7, sp, org, NULL, &v, &d), VXT_ERR_INVALID_ARG);
    CHECK(strstr(d.message, "need 8 bytes, got 7") != NULL);
    vxt_volume_options_init(&o);
    o.max_voxels = 7;
    CHECK_RC(vxt_volume_create(dims, VXT_VOXEL_U8, 0, vox, 8, sp, org, &o, &v, &d), VXT_ERR_LIMIT);
    CHECK(strstr(d.message, "max_voxels") != NULL);
}

static void write_file(const char *path, const void *data, size_t n) {
    FILE *f = fopen(path, "wb");
    if (!f) abort();
    fwrite(data, 1, n, f);
    fclose(f);
}

static void expect_nrrd_error(const char *dir, const char *name, const char *header, vxt_result want,
                              const char *needle) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    write_file(path, header, strlen(header));
    vxt_volume *v = NULL;
    vxt_diag d;
    vxt_result r = vxt_volume_load_nrrd(path, NULL, &v, &d);
    if (r != want || !strstr(d.message, needle)) {
        fprintf(stderr, "%s: got %d '%s', expected %d with '%s'\n", name, (int)r, r ? d.message : "",
                (int)want, needle);
        test_failures++;
    }
    CHECK(v == NULL);
}

/* Headers a reader must refuse, each with its message. */
static void nrrd_errors(const char *dir) {
    expect_nrrd_error(dir, "e1.nhdr", "P6\n", VXT_ERR_PARSE, "not a NRRD file");
    expect_nrrd_error(dir, "e2.nhdr",
                      "NRRD0004\ndimension: 3\nsizes: 4 3 2\nencoding: raw\ndata file: v.raw\n",
                      VXT_ERR_PARSE, "no 'type' field");
    expect_nrrd_error(dir, "e3.nhdr", "NRRD0004\ntype: double\n", VXT_ERR_PARSE, "type 'double' unsupported");
    expect_nrrd_error(dir, "e4.nhdr", "NRRD0004\ntype: uchar\ndimension: 2\n", VXT_ERR_PARSE, "dimension 2");
    expect_nrrd_error(dir, "e5.nhdr",
                      "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 3 3\nencoding: raw\ndata file: v.raw\n",
                      VXT_ERR_TRUNCATED, "v.raw: has 24 bytes, the header");
    expect_nrrd_error(dir, "e6.nhdr",
                      "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 3 1\nencoding: raw\ndata file: v.raw\n",
                      VXT_ERR_INVALID_ARG, "dims[2] = 1");
    expect_nrrd_error(dir, "e7.nhdr",
                      "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 3 2\nencoding: raw\ndata file: v.raw\n",
                      VXT_ERR_CORRUPT, "e7.nhdr say 12 (wrong sizes or type?)");
    expect_nrrd_error(dir, "e8.nhdr",
                      "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 3 2\nencoding: gzip\ndata file: v.raw\n",
                      VXT_ERR_INFLATE, "encoding is gzip but the data is not");
    expect_nrrd_error(
        dir, "e9.nhdr",
        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 3 2\nencoding: raw\ndata file: missing.raw\n",
        VXT_ERR_IO, "missing.raw: cannot open");
    expect_nrrd_error(dir, "e10.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 x 2\n", VXT_ERR_PARSE,
                      "sizes '4 x 2'");
    expect_nrrd_error(dir, "e11.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 3 2\nencoding: bzip2\n",
                      VXT_ERR_PARSE, "encoding 'bzip2' unsupported");
    expect_nrrd_error(
        dir, "e12.nhdr",
        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 40000 40000 40000\nencoding: raw\ndata file: v.raw\n",
        VXT_ERR_LIMIT, "max_voxels");
}

static void test_nrrd_forms(void) {
    char dir[256];
    snprintf(dir, sizeof dir, "%s/nrrd-work", VXT_BINARY_DIR);
    mkdir(dir, 0755);
    uint8_t vox[4 * 3 * 2];
    for (int i = 0; i < 24; i++)
        vox[i] = (uint8_t)(i * 10);
    char p[512];
    snprintf(p, sizeof p, "%s/v.raw", dir);
    write_file(p, vox, 24);
    snprintf(p, sizeof p, "%s/v1.raw", dir);
    write_file(p, vox, 12);
    snprintf(p, sizeof p, "%s/v2.raw", dir);
    write_file(p, vox + 12, 12);
    snprintf(p, sizeof p, "%s/v.raw.gz", dir);
    gzFile g = gzopen(p, "wb");
    gzwrite(g, vox, 24);
    gzclose(g);
    /* attached header */
    const char *att = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 3 2\nspacings: 1 2 3\n"
                      "space origin: (1,2,3)\nencoding: raw\n\n";
    char buf[256];
    size_t hl = strlen(att);
    memcpy(buf, att, hl);
    memcpy(buf + hl, vox, 24);
    snprintf(p, sizeof p, "%s/att.nrrd", dir);
    write_file(p, buf, hl + 24);
    const char *forms[][2] = {
        {"det.nhdr", "NRRD0004\n# c\ntype: uint8\ndimension: 3\nsizes: 4 3 2\nspacings: 1 2 3\n"
                     "space origin: (1,2,3)\nencoding: raw\ndata file: v.raw\n"},
        {"list.nhdr", "NRRD0005\ntype: unsigned char\ndimension: 3\nsizes: 4 3 2\nspacings: 1 2 3\n"
                      "space origin: (1, 2, 3)\nkinds: domain domain domain\nencoding: raw\ndata file: LIST "
                      "2\nv1.raw\nv2.raw\n"},
        {"gz.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 3 2\n"
                    "space directions: (1,0,0) (0,2,0) (0,0,3)\nspace origin: (1,2,3)\nencoding: gzip\ndata "
                    "file: v.raw.gz\n"},
        {"att.nrrd", NULL}};
    for (int i = 0; i < 4; i++) {
        if (forms[i][1]) {
            snprintf(p, sizeof p, "%s/%s", dir, forms[i][0]);
            write_file(p, forms[i][1], strlen(forms[i][1]));
        } else {
            snprintf(p, sizeof p, "%s/%s", dir, forms[i][0]);
        }
        vxt_volume *v = NULL;
        vxt_diag d;
        vxt_result r = vxt_volume_load_nrrd(p, NULL, &v, &d);
        if (r != VXT_OK) {
            fprintf(stderr, "%s: %s\n", forms[i][0], d.message);
            test_failures++;
            continue;
        }
        uint32_t dims[3];
        double sp[3], org[3];
        vxt_volume_grid(v, dims, sp, org);
        CHECK(dims[0] == 4 && dims[1] == 3 && dims[2] == 2 && sp[1] == 2 && sp[2] == 3 && org[0] == 1 &&
              org[2] == 3);
        double q[3] = {1 + 3, 2 + 2 * 2, 3 + 3 * 1}; /* voxel (3, 2, 1) = index 23 */
        CHECK_NEAR(vxt_volume_density(v, q), 230 / 255.0, 1e-6);
        vxt_volume_free(v);
    }
    nrrd_errors(dir);
    /* raw import */
    snprintf(p, sizeof p, "%s/v.raw", dir);
    uint32_t dims[3] = {4, 3, 2}, bad[3] = {4, 4, 2};
    vxt_volume *v = NULL;
    vxt_diag d;
    CHECK_RC(vxt_volume_load_raw(p, dims, VXT_VOXEL_U8, 0, NULL, NULL, NULL, &v, &d), VXT_OK);
    vxt_volume_free(v);
    CHECK_RC(vxt_volume_load_raw(p, bad, VXT_VOXEL_U8, 0, NULL, NULL, NULL, &v, &d), VXT_ERR_TRUNCATED);
    CHECK(strstr(d.message, "raw 4 x 4 x 2 uint8") != NULL);
    CHECK_RC(vxt_volume_load_raw(p, dims, VXT_VOXEL_U16, 0, NULL, NULL, NULL, &v, &d), VXT_ERR_TRUNCATED);
}

typedef struct real {
    const char *file;
    double scale;
    uint32_t dims[3];
    double rms16; /* measured rms |dT| at 16 cells / 16 angles, plus margin */
} real;

static double rms_dT(const vxt_volume *v, int cells, int angles, uint64_t seed, double *maxT) {
    vxt_source src;
    vxt_source_from_volume(v, &src);
    vxt_bake_options bo;
    vxt_bake_options_init(&bo);
    bo.param = VXT_PARAM_HEMIOCT; /* per-face tables */
    bo.cells = cells;
    bo.angles = angles;
    vxt_texture *t = NULL;
    vxt_diag d;
    if (vxt_bake(&src, &bo, &t, &d) != VXT_OK) {
        fprintf(stderr, "bake: %s\n", d.message);
        test_failures++;
        return INFINITY;
    }
    double rms = 0;
    *maxT = 0;
    int n = 3000;
    for (int k = 0; k < n; k++) {
        double o[3], dr[3];
        vxt_random_line(&seed, src.box_min, src.box_max, o, dr);
        double e = vxt_volume_integrate(v, o, dr, 0, INFINITY), b = vxt_trace(t, o, dr, NULL);
        double eT = fabs(exp(-e) - exp(-b));
        *maxT = fmax(*maxT, eT);
        rms += eT * eT;
    }
    vxt_texture_free(t);
    return sqrt(rms / n);
}

static void test_real_volumes(void) {
    struct stat st;
    if (stat(data_dir, &st) != 0) {
        fprintf(stderr, "test_volume: %s not found: the real-data checks need ../shared beside the clone\n",
                data_dir);
        test_failures++;
        return;
    }
    /* measured rms |dT| at 16/16: cloud 0.154, neghip 0.056, stent 0.09 */
    real vols[] = {{"wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr", 0.05, {126, 86, 154}, 0.2},
                   {"neghip/neghip_64x64x64_uint8.nhdr", 0.05, {64, 64, 64}, 0.08},
                   {"stent/stent_128x128x256_uint8.nhdr", 1.0, {128, 128, 256}, 0.13}};
    for (int i = 0; i < 3; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/%s", data_dir, vols[i].file);
        vxt_volume_options o;
        vxt_volume_options_init(&o);
        o.scale = vols[i].scale;
        vxt_volume *v = NULL;
        vxt_diag d;
        CHECK_RC(vxt_volume_load_nrrd(path, &o, &v, &d), VXT_OK);
        if (!v) {
            fprintf(stderr, "%s\n", d.message);
            continue;
        }
        uint32_t dims[3];
        double sp[3];
        vxt_volume_grid(v, dims, sp, NULL);
        CHECK(!memcmp(dims, vols[i].dims, sizeof dims));
        double lo[3], hi[3];
        CHECK(vxt_volume_bounds(v, lo, hi) == 1);
        /* exact integrator vs a fine march (1/16 voxel midpoint steps) */
        uint64_t rng = 100 + i;
        double worst = 0, mean_tau = 0;
        for (int k = 0; k < 150; k++) {
            double or [3], dr[3];
            vxt_random_line(&rng, lo, hi, or, dr);
            double e = vxt_volume_integrate(v, or, dr, 0, INFINITY);
            double m = vxt_volume_march(v, or, dr, 0, INFINITY, sp[0] / 16);
            worst = fmax(worst, fabs(e - m) / (e + 1e-2));
            mean_tau += e / 150;
        }
        /* bake, compare with the exact integral on random lines; finer
         * directions must pay */
        double max16, max32;
        double rms16 = rms_dT(v, 16, 16, 900 + i, &max16), rms32 = rms_dT(v, 16, 32, 900 + i, &max32);
        printf(
            "%s: %ux%ux%u, mean tau %.3g, exact vs march worst %.2g; 16 cells: 16 angles max |dT| %.3f rms "
            "%.4f, 32 angles max %.3f rms %.4f\n",
            vols[i].file, dims[0], dims[1], dims[2], mean_tau, worst, max16, rms16, max32, rms32);
        CHECK(worst < 5e-4); /* measured <= 1.3e-4: the march, not the integrator, limits it */
        CHECK(mean_tau > 0.1);
        CHECK(rms16 < vols[i].rms16);
        CHECK(rms32 < 0.9 * rms16); /* measured 0.77, 0.58, 0.85 (the stent is cell-limited) */
        vxt_volume_free(v);
    }
    /* the raw file of the cloud equals its NRRD */
    char raw[512], nh[512];
    snprintf(raw, sizeof raw, "%s/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.raw", data_dir);
    snprintf(nh, sizeof nh, "%s/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr", data_dir);
    uint32_t dims[3] = {126, 86, 154};
    double sp[3] = {3.3333333, 3.3333333, 3.3333333};
    vxt_volume *a = NULL, *b = NULL;
    CHECK_RC(vxt_volume_load_raw(raw, dims, VXT_VOXEL_U8, 0, sp, NULL, NULL, &a, NULL), VXT_OK);
    CHECK_RC(vxt_volume_load_nrrd(nh, NULL, &b, NULL), VXT_OK);
    if (a && b) {
        double o[3] = {-10, 143, 256}, dd[3] = {1, 0, 0};
        double x = vxt_volume_integrate(a, o, dd, 0, INFINITY),
               y = vxt_volume_integrate(b, o, dd, 0, INFINITY);
        CHECK(x > 1 && x == y);
    }
    vxt_volume_free(a);
    vxt_volume_free(b);
}

static void test_vdb(void) {
    char vdb[512], nh[512];
    snprintf(vdb, sizeof vdb, "%s/wdas_cloud/wdas_cloud_sixteenth.vdb", data_dir);
    snprintf(nh, sizeof nh, "%s/wdas_cloud/wdas_cloud_sixteenth_126x86x154_uint8.nhdr", data_dir);
    vxt_volume *a = NULL, *b = NULL;
    vxt_diag d;
    vxt_result r = vxt_volume_load_vdb(vdb, NULL, NULL, &a, &d);
    if (!vxt_have_openvdb()) {
        CHECK(r == VXT_ERR_UNSUPPORTED && strstr(d.message, "without OpenVDB") && a == NULL);
        printf("OpenVDB importer not built: refused with '%s'\n", d.message);
        return;
    }
    CHECK_RC(r, VXT_OK);
    CHECK_RC(vxt_volume_load_nrrd(nh, NULL, &b, NULL), VXT_OK);
    if (a && b) {
        uint32_t da[3], db[3];
        double sa[3], oa[3], ob[3];
        vxt_volume_grid(a, da, sa, oa);
        vxt_volume_grid(b, db, NULL, ob);
        /* the same 126 x 86 x 154 voxels and one background voxel around them
         * (OpenVDB's sampler ramps to it); the VDB keeps its index-space placement */
        CHECK(da[0] == db[0] + 2 && da[1] == db[1] + 2 && da[2] == db[2] + 2);
        CHECK_NEAR(sa[0], 3.3333333, 1e-6);
        CHECK_NEAR(oa[0], -67 * sa[0], 1e-6);
        CHECK_NEAR(oa[2], -91 * sa[0], 1e-6);
        /* the u8 copy is the float grid quantized to 1/255: integrals agree to that */
        uint64_t rng = 31;
        double lo[3], hi[3], worst = 0;
        vxt_volume_bounds(b, lo, hi);
        for (int i = 0; i < 200; i++) {
            double o[3], dd[3], oa2[3];
            vxt_random_line(&rng, lo, hi, o, dd);
            for (int k = 0; k < 3; k++)
                oa2[k] = o[k] - ob[k] + oa[k] + sa[0]; /* NRRD voxel 0 is the VDB's dense voxel 1 */
            double x = vxt_volume_integrate(a, oa2, dd, 0, INFINITY),
                   y = vxt_volume_integrate(b, o, dd, 0, INFINITY);
            worst = fmax(worst, fabs(x - y) / (x + 1));
        }
        printf("OpenVDB cloud vs its u8 copy: worst relative integral difference %.3g\n", worst);
        CHECK(worst < 5e-3);
    }
    vxt_volume_free(a);
    vxt_volume_free(b);
    CHECK_RC(vxt_volume_load_vdb(nh, NULL, NULL, &a, &d), VXT_ERR_IO); /* not a VDB file */
    CHECK(strstr(d.message, "OpenVDB") != NULL);
}

int main(int argc, char **argv) {
    TEST_CASE("exact_vs_march", test_exact_vs_march());
    TEST_CASE("conventions", test_conventions());
    TEST_CASE("nrrd_forms", test_nrrd_forms());
    TEST_CASE("real_volumes", test_real_volumes());
    TEST_CASE("vdb", test_vdb());
    return test_report("test_volume");
}
