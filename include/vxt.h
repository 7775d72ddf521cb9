/* libvxt: volumetric textures (precomputed optical depth on the faces of a box).
 *
 * Data flows source -> baker -> texture -> container (.vxt) and back
 * container -> texture -> lookups/traces.  See format-spec/vxt.md for the file
 * layout and README.md for the conventions.
 *
 * Thread safety: a vxt_texture is immutable once vxt_bake() or a vxt_open_*()
 * call returns it.  Every function taking `const vxt_texture *` (lookups,
 * traces, info, writing) may be called from any number of threads at once on
 * the same handle; lookups and traces do not allocate, but for the scratch
 * block of a sorted vxt_trace_batch (vxt_trace_batch_scratch takes yours).  vxt_scene is not thread-safe
 * while it is being built; once built, vxt_scene_density()/vxt_scene_integrate() are read-only and may be
 * called concurrently.  The library has no global state.
 *
 * Conventions.  Every fallible call returns a vxt_result; calls that can fail
 * for more than one reason also take a `vxt_diag *` (NULL if unwanted) naming
 * the field and the expected value.  The setters (vxt_scene_set_box,
 * vxt_scene_add_*, vxt_texture_set_*) take none: each checks its own arguments
 * only, against the range its comment gives, so VXT_ERR_INVALID_ARG says it all.
 * A NULL handle: destructors (vxt_*_free) do nothing, calls returning a
 * vxt_result return VXT_ERR_INVALID_ARG, getters give zeros, 0 or NULL.  The
 * lookups, traces and samples take a valid texture unchecked (the hot path).
 * Out-pointers must be valid. */
#ifndef VXT_H
#define VXT_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32) && defined(VXT_SHARED_BUILD)
#define VXT_API __declspec(dllexport)
#elif defined(__GNUC__)
#define VXT_API __attribute__((visibility("default")))
#else
#define VXT_API
#endif

#define VXT_VERSION_MAJOR  1
#define VXT_VERSION_MINOR  4
#define VXT_VERSION_PATCH  0
#define VXT_VERSION_STRING "1.4.0"
/* Highest container version this library reads and writes (format-spec/vxt.md);
 * a file is written with the lowest minor that holds what it uses. */
#define VXT_FORMAT_MAJOR 1
#define VXT_FORMAT_MINOR 9

typedef enum vxt_result {
    VXT_OK = 0,
    VXT_ERR_INVALID_ARG, /* a caller-supplied argument is out of range or NULL */
    VXT_ERR_NOMEM,       /* an allocation failed */
    VXT_ERR_IO,          /* reading or writing a file or callback failed */
    VXT_ERR_TRUNCATED,   /* the input ends before a structure it declares */
    VXT_ERR_MAGIC,       /* not a .vxt file (or damaged in transfer) */
    VXT_ERR_VERSION,     /* a container major version this library cannot read */
    VXT_ERR_UNSUPPORTED, /* a required feature flag, block or codec unknown here */
    VXT_ERR_CRC,         /* a checksum does not match */
    VXT_ERR_CORRUPT,     /* a field holds a value the spec forbids */
    VXT_ERR_LIMIT,       /* a declared size exceeds an open-option limit */
    VXT_ERR_INFLATE,     /* a zlib stream is malformed or has the wrong length */
    VXT_ERR_CANCELLED,   /* the progress callback asked to stop */
    VXT_ERR_PARSE        /* a scene text or a volume header has a syntax or value error */
    /* A worker thread that cannot start is no error: the work runs on the threads
     * that did, and the output is the same. */
} vxt_result;

/* A static English description of a result code (never NULL). */
VXT_API const char *vxt_strerror(vxt_result r);
/* The library's version as built (the VXT_VERSION_* of the library, which may
 * be newer than the header an application was compiled with) and the newest
 * container version it reads and writes; any pointer may be NULL.  Returns
 * VXT_VERSION_STRING of the library. */
VXT_API const char *vxt_version(int *major, int *minor, int *patch, int *format_major, int *format_minor);

/* Optional detail for a failed call: which field was wrong and why.  Pass NULL
 * if not wanted.  `message` is always NUL-terminated.  Frozen (no struct_size):
 * its layout will not change. */
typedef struct vxt_diag {
    vxt_result code;
    char message[256];
} vxt_diag;

/* Allocator hooks (all three or none); `user` is passed back unchanged.  They
 * are called from the library's own threads (baker, codec 5 writer, lazy reads). */
typedef struct vxt_allocator {
    void *(*malloc_fn)(void *user, size_t size);
    void *(*realloc_fn)(void *user, void *ptr, size_t size);
    void (*free_fn)(void *user, void *ptr);
    void *user;
} vxt_allocator;

/* A volumetric texture: box geometry, levels of tables, settings, metadata (opaque;
 * built by vxt_bake or vxt_open_*, freed by vxt_texture_free). */
typedef struct vxt_texture vxt_texture;

/* ---- direction parameterizations ------------------------------------------ */
typedef enum vxt_param {
    VXT_PARAM_HEMIOCT = 0, /* hemi-octahedral map of the inward hemisphere (per-face kinds) */
    VXT_PARAM_PAPER = 1,   /* the paper's (alpha, beta) angle grid, tangents included */
    /* not a direction map: tables over lines, one per pair of faces, indexed by
     * the entry node and the exit node (format-spec 4.4) */
    VXT_PARAM_PAIRS = 2 /* the baker's default */
} vxt_param;

/* Where a face's J x K spatial samples sit. */
typedef enum vxt_layout {
    VXT_LAYOUT_NODES = 0,  /* at the corners of J-1 x K-1 cells, face borders included (default) */
    VXT_LAYOUT_CENTRES = 1 /* at the centres of J x K cells (the paper), clamped at the borders */
} vxt_layout;

/* How lookups interpolate between direction samples (positions are always bilinear). */
typedef enum vxt_interp {
    VXT_INTERP_BILINEAR = 0, /* 2 x 2 direction samples: fastest */
    VXT_INTERP_CUBIC = 1     /* Catmull-Rom, 4 x 4 direction samples, exact at the samples and C1 between
                              * (the baker's default: same table, lower error) */
} vxt_interp;

typedef enum vxt_sample_type {
    VXT_SAMPLE_F32 = 1, /* IEEE binary32, little-endian */
    VXT_SAMPLE_F16 = 2  /* IEEE binary16, little-endian (half the size, ~1e-3 relative) */
} vxt_sample_type;

/* ---- analytic scenes ------------------------------------------------------- */
typedef struct vxt_scene vxt_scene;

/* Create an empty scene (box [0,1]^3 until set) with optional allocator. */
VXT_API vxt_result vxt_scene_create(const vxt_allocator *alloc, vxt_scene **out);
/* Free a scene; NULL is allowed. */
VXT_API void vxt_scene_free(vxt_scene *s);
/* Set the axis-aligned box the volume is clipped to (min < max on every axis). */
VXT_API vxt_result vxt_scene_set_box(vxt_scene *s, const double lo[3], const double hi[3]);
/* Add rho = density * exp(-|x-c|^2 / (2 sigma^2)); sigma > 0, density >= 0. */
VXT_API vxt_result vxt_scene_add_gaussian(vxt_scene *s, const double c[3], double sigma, double density);
/* Add a homogeneous sphere of extinction `density` (radius > 0, density >= 0). */
VXT_API vxt_result vxt_scene_add_sphere(vxt_scene *s, const double c[3], double radius, double density);
/* Add an Ebert-style procedural cloud: fBm of gradient noise (`octaves` 1..12,
 * permutation from `seed`) in the ellipsoid of centre c and radii r:
 * rho = density * max(0, e + 0.8 fbm(q) - 0.2), q = (x - c) / r, e = 1 - |q|^2.
 * No closed form: its integral is numeric (Gauss-Legendre panels an eighth of the
 * finest octave's wavelength), within about 1e-4 relative. */
VXT_API vxt_result vxt_scene_add_noise(vxt_scene *s, const double c[3], const double r[3], double density,
                                       int octaves, uint32_t seed);
/* Parse scene text (one item a line, '#' comments) and add its items; `name`
 * names the input in diagnostics ("file:line: ..."). */
VXT_API vxt_result vxt_scene_parse(vxt_scene *s, const char *text, size_t len, const char *name,
                                   vxt_diag *diag);
/* Read and parse a scene file. */
VXT_API vxt_result vxt_scene_load(vxt_scene *s, const char *path, vxt_diag *diag);
/* The box of a scene. */
VXT_API void vxt_scene_box(const vxt_scene *s, double lo[3], double hi[3]);
/* Gaussians, spheres and noise blobs added so far (0: the medium is empty). */
VXT_API size_t vxt_scene_item_count(const vxt_scene *s);
/* Density at a point (zero outside the box). */
VXT_API double vxt_scene_density(const vxt_scene *s, const double p[3]);
/* Exact optical depth along o + t d, t in [t0, t1], |d| = 1, clipped to the box. */
VXT_API double vxt_scene_integrate(const vxt_scene *s, const double o[3], const double d[3], double t0,
                                   double t1);

/* ---- voxel grids ------------------------------------------------------------ */
/* A voxel grid: voxel (i, j, k) has its centre at origin + (i, j, k) * spacing,
 * x fastest.  density = scale * transfer(normalized value), with normalized value
 * u8 v/255, u16 v/65535, i16 max(v, 0)/32767, f32 v, and transfer the identity
 * unless set.  The field is the trilinear interpolant between voxel centres and
 * zero outside the box the centres span (or, with VXT_FILTER_NEAREST, the value
 * of the nearest voxel inside the box of the voxels' cells). */
typedef struct vxt_volume vxt_volume;

typedef enum vxt_voxel_type {
    VXT_VOXEL_U8 = 1,
    VXT_VOXEL_U16 = 2,
    VXT_VOXEL_I16 = 3,
    VXT_VOXEL_F32 = 4
} vxt_voxel_type;

typedef enum vxt_filter {
    VXT_FILTER_TRILINEAR = 0, /* smooth fields: clouds, smoke, scans */
    VXT_FILTER_NEAREST = 1    /* label data */
} vxt_filter;

typedef struct vxt_volume_options {
    size_t struct_size; /* sizeof(vxt_volume_options) */
    double scale;       /* density per normalized unit (default 1) */
    vxt_filter filter;  /* default VXT_FILTER_TRILINEAR */
    /* Optional piecewise-linear transfer: normalized value -> extinction, through
     * `transfer_count` >= 2 points with increasing values (clamped outside). */
    const double *transfer_values, *transfer_extinction;
    size_t transfer_count;
    uint64_t max_voxels; /* refuse larger grids before allocating (default 2^30) */
    const vxt_allocator *alloc;
} vxt_volume_options;

/* Defaults for vxt_volume_options, written for the caller's struct (the macro
 * passes its size: the library writes no more, sets struct_size to it). */
VXT_API void vxt_volume_options_init_sized(vxt_volume_options *o, size_t struct_size);
#define vxt_volume_options_init(o) vxt_volume_options_init_sized((o), sizeof *(o))
/* Build a volume from voxels in memory (copied); spacing > 0, origin NULL = 0. */
VXT_API vxt_result vxt_volume_create(const uint32_t dims[3], vxt_voxel_type type, int big_endian,
                                     const void *data, size_t size, const double spacing[3],
                                     const double origin[3], const vxt_volume_options *opt, vxt_volume **out,
                                     vxt_diag *diag);
/* Read a headerless raw file of dims voxels of `type`. */
VXT_API vxt_result vxt_volume_load_raw(const char *path, const uint32_t dims[3], vxt_voxel_type type,
                                       int big_endian, const double spacing[3], const double origin[3],
                                       const vxt_volume_options *opt, vxt_volume **out, vxt_diag *diag);
/* Read a NRRD volume: attached (.nrrd) or detached (.nhdr) header, `data file`
 * single or LIST, raw or gzip encoding, 3 dimensions, uchar/short/ushort/float. */
VXT_API vxt_result vxt_volume_load_nrrd(const char *path, const vxt_volume_options *opt, vxt_volume **out,
                                        vxt_diag *diag);
/* Read a float grid of an OpenVDB file (the first float grid if grid_name is
 * NULL), densified over its active bounding box, placed by the grid's
 * transform.  Returns VXT_ERR_UNSUPPORTED when built without OpenVDB. */
VXT_API vxt_result vxt_volume_load_vdb(const char *path, const char *grid_name, const vxt_volume_options *opt,
                                       vxt_volume **out, vxt_diag *diag);
/* Non-zero if this build can read OpenVDB files. */
VXT_API int vxt_have_openvdb(void);
/* Free a volume; NULL is allowed. */
VXT_API void vxt_volume_free(vxt_volume *v);
/* Grid size, spacing and origin. */
VXT_API void vxt_volume_grid(const vxt_volume *v, uint32_t dims[3], double spacing[3], double origin[3]);
/* Tight box of non-zero density padded by one voxel (the default baking box);
 * returns 0 if the volume is empty everywhere (then the box is the domain). */
VXT_API int vxt_volume_bounds(const vxt_volume *v, double lo[3], double hi[3]);
/* The grid's object-to-world map, 3x4 row-major: the identity unless the file
 * gave rotated axes (NRRD space directions of an oblique scan), when the grid
 * sits at the object origin with per-axis spacings and this rotates and places
 * it.  Returns 1 if not the identity; pass it to vxt_texture_set_transform. */
VXT_API int vxt_volume_transform(const vxt_volume *v, double m[12]);
/* Largest density of the grid. */
VXT_API double vxt_volume_max_density(const vxt_volume *v);
/* Density at a point. */
VXT_API double vxt_volume_density(const vxt_volume *v, const double p[3]);
/* Exact optical depth along o + t d, t in [t0, t1], |d| = 1: a 3D DDA through
 * the cells with empty bricks skipped, and 2-point Gauss-Legendre per cell
 * segment (exact: the trilinear field is a cubic along a ray inside a cell). */
VXT_API double vxt_volume_integrate(const vxt_volume *v, const double o[3], const double d[3], double t0,
                                    double t1);
/* Fixed-step midpoint ray march (a baseline and a cross-check): step in world units. */
VXT_API double vxt_volume_march(const vxt_volume *v, const double o[3], const double d[3], double t0,
                                double t1, double step);

/* ---- density sources -------------------------------------------------------- */
/* What the baker integrates.  `density` is required; `integrate`, when given,
 * must return the exact integral of density along o + t d for t in [t0, t1]
 * (|d| = 1); without it the baker integrates numerically with Gauss-Legendre
 * panels of length `step`.  Both must be safe to call from many threads. */
typedef struct vxt_source {
    size_t struct_size;            /* sizeof(vxt_source) */
    double box_min[3], box_max[3]; /* where the density lives: numeric integrals see none outside */
    double (*density)(void *user, const double p[3]);
    double (*integrate)(void *user, const double o[3], const double d[3], double t0, double t1);
    void *user;
    double step; /* numeric panel length in box units; <= 0 picks min extent / 256 */
} vxt_source;

/* Fill a source that integrates a scene exactly (the scene must outlive it);
 * the macro passes the caller's struct size, as for the option inits. */
VXT_API void vxt_source_from_scene_sized(const vxt_scene *s, vxt_source *out, size_t struct_size);
#define vxt_source_from_scene(s, out) vxt_source_from_scene_sized((s), (out), sizeof *(out))
/* Fill a source that integrates the volume exactly over its tight bounds (the
 * volume must outlive it). */
VXT_API void vxt_source_from_volume_sized(const vxt_volume *v, vxt_source *out, size_t struct_size);
#define vxt_source_from_volume(v, out) vxt_source_from_volume_sized((v), (out), sizeof *(out))
/* Integral of the source along a segment, exact if it has `integrate` (else
 * numeric panels over the segment's part inside the source's box). */
VXT_API double vxt_source_integrate(const vxt_source *src, const double o[3], const double d[3], double t0,
                                    double t1);
/* A directional light over a source: dir toward the light (any length > 0),
 * colour, albedo per channel, Henyey-Greenstein g (vxt_lighting_init: colour
 * and albedo 1, g 0, dir +z). */
typedef struct vxt_lighting {
    size_t struct_size; /* sizeof(vxt_lighting): vxt_lighting_init sets it */
    double dir[3], color[3], albedo[3], phase_g;
    /* 1.3: light emitted per unit length, emission_scale x emission's density
     * (the same in R, G, B; NULL: none) */
    const vxt_source *emission;
    double emission_scale;    /* default 1 */
    double emission_color[3]; /* 1.4: the emitted light's colour per channel (default 1, 1, 1) */
} vxt_lighting;
/* Defaults for vxt_lighting (the macro passes the caller's struct size). */
VXT_API void vxt_lighting_init_sized(vxt_lighting *l, size_t struct_size);
#define vxt_lighting_init(l) vxt_lighting_init_sized((l), sizeof *(l))
/* The Henyey-Greenstein phase function scaled so isotropic is 1, at cosine
 * mu between the light's travel and the scattered direction. */
VXT_API double vxt_phase_hg(double g, double mu);
/* The exact reference of a lit ray (single scattering): along o + s d over
 * [t0, t1] clipped to the box, in `steps` equal steps (0: 512), each step's
 * tau integrated exactly and the light's transmittance exactly along a shadow
 * ray from its midpoint; rgb gets the light scattered back toward o, plus
 * the emission's light reaching o (each step's emission integrated exactly, dimmed by
 * the step's own tau as for a constant density).  Returns
 * the ray's tau.  Slow (a shadow integral a step): for tests and references. */
VXT_API double vxt_source_lit(const vxt_source *src, const vxt_lighting *l, const double o[3],
                              const double d[3], double t0, double t1, int steps, double rgb[3]);
/* Fixed-step midpoint march of the source's density over [t0, t1] clipped to
 * its box (ceil(length / step) equal steps; a baseline, as vxt_volume_march). */
VXT_API double vxt_source_march(const vxt_source *src, const double o[3], const double d[3], double t0,
                                double t1, double step);

/* ---- baking ---------------------------------------------------------------- */
/* Progress in [0, 1]; return non-zero to cancel.  Called on the thread that
 * called vxt_bake(), never on a worker. */
typedef int (*vxt_progress_fn)(void *user, double fraction);

/* What an error budget bounds, at every sample of the full-resolution table. */
typedef enum vxt_error_metric {
    VXT_ERROR_TRANSMITTANCE = 0, /* |exp(-tau) - exp(-tau_stored)| (caps tau near -ln(E/2)) */
    VXT_ERROR_TAU = 1,           /* |tau - tau_stored| */
    /* the largest |exp(-k tau) - exp(-k tau_stored)| for density scales k in
     * [1/4, 4]: transmittance, and tau kept where T is small (format-spec 6.6) */
    VXT_ERROR_SCALES = 2
} vxt_error_metric;

typedef struct vxt_bake_options {
    size_t struct_size;   /* sizeof(vxt_bake_options) */
    int cells;            /* cells along the longest box edge (default 16); other edges get
                             the count that keeps cells nearly square */
    int angles;           /* direction samples per axis (default 16) */
    vxt_param param;      /* default VXT_PARAM_PAIRS */
    vxt_layout layout;    /* default VXT_LAYOUT_NODES */
    vxt_sample_type type; /* default VXT_SAMPLE_F32 */
    int threads;          /* 0 = all online cores */
    int tile_cells;       /* cells per tile edge in the container (0, the default: 16; face pairs
                             with max_error: 32 while a chunk's values fit in 32 MiB) */
    vxt_progress_fn progress;
    void *progress_user;
    const vxt_allocator *alloc;
    /* > 0: write quadtree-coded tables (codec 2) whose reconstruction is within
     * max_error of the baked value at every table sample; needs angles = 2^L + 1
     * and VXT_SAMPLE_F32. */
    double max_error;
    vxt_error_metric error_metric; /* default VXT_ERROR_SCALES */
    /* Levels of detail, finest included: 0 = as many as halve down to 3 direction
     * samples or 2 cells (at most 16), 1 = the finest only. */
    int levels;
    vxt_interp interp; /* default VXT_INTERP_CUBIC; recorded in the file, readers interpolate that way */
    /* Non-zero (needs max_error > 0): ignore cells and angles and choose the
     * grid and direction count whose written file meets p99 of the error metric
     * <= max_error on held-out random lines through the box, with the smallest
     * file; the search and the measured error are recorded as vxt:auto.* meta. */
    int auto_resolution;
    int auto_rays; /* held-out lines the search estimates on (default 3000) */
    /* Non-zero: store each line once (tau is the same both ways): a ray whose
     * object-space direction has d.x < 0 is answered by its reverse from where it
     * leaves, so tables keep d.x >= 0 plus the margin lookups blend (format-spec
     * 7.1).  60-70 % of the bytes; a view of one face then also reads the faces
     * its rays leave through. */
    int lines_once;
    /* Non-zero (face pairs): also store each line's depth profile, the
     * cumulative tau along it (format-spec 13), so segments and rays from
     * inside read tau between two points instead of a share of the chord. */
    int profiles;
    /* Profile knots fit within this error in tau at 64 points of every line
     * (0: max_error if set -- half of it with auto_resolution, whose check
     * then covers segments too --, else 0.005). */
    double profile_error;
    /* auto_resolution: held-out lines (and, with profiles, segments) the
     * written files are checked on (default 30000: a p99 from 3000 lines is
     * off by up to 15 %).  Last, so the earlier fields keep their offsets. */
    int auto_check_rays;
    /* > 0: also store a density sketch with this many intervals along the
     * box's longest edge (format-spec 14; 32 is a good start): segments and
     * rays from inside then read the chord's tau times the share the sketch
     * puts between their ends.  Depth profiles, where both are stored, win. */
    int sketch_cells;
    /* > 0: also store a light volume (format-spec 15): the transmittance from
     * every node of a grid with this many intervals along the longest edge to
     * the box's exit along light_dir (object space, toward the light), so that
     * shadow rays that way from inside read it in one lookup. */
    int light_cells;
    double light_dir[3];
    /* Non-zero (face-pair tables): also store radiance tables (format-spec 16):
     * for every line, the single-scattered light of the directional light
     * toward light_dir reaching each of its ends, so that vxt_trace answers a
     * lit ray's radiance with its tau (vxt_hit.radiance).  Needs a light
     * volume (light_cells 0 takes 64).  The light's colour, the albedo
     * (scattering / extinction, per channel) and the Henyey-Greenstein phase
     * g in (-1, 1) (isotropic 1, vdb_render's convention) are recorded, not
     * baked in: the tables hold the geometric integral. */
    int radiance;
    double light_color[3]; /* default 1, 1, 1 */
    double albedo[3];      /* default 1, 1, 1: in [0, 1] */
    double phase_g;        /* default 0 */
    int radiance_steps;    /* steps a line is integrated in (0: 16, the default) */
    /* 1.3, with radiance: light emitted per unit length (fire, flames) is
     * emission_scale x the density of `emission` (another source in the same
     * object space: a temperature or flame grid), the same in R, G, B; each
     * line also stores what reaches each end, so that vxt_hit.radiance holds
     * it (format-spec 16.4).  NULL: none.  The name (at most 63 bytes) is
     * recorded in the file, informative. */
    const vxt_source *emission;
    double emission_scale;     /* default 1: finite, > 0 */
    const char *emission_name; /* NULL records "" */
    /* 1.4: the emitted light's colour, R, G, B (default 1, 1, 1: finite, >= 0),
     * recorded and applied at lookup: the tables stay grey */
    double emission_color[3];
} vxt_bake_options;

/* Defaults for vxt_bake_options (the macro passes the caller's struct size:
 * the library writes no more, so an older program's struct is safe). */
VXT_API void vxt_bake_options_init_sized(vxt_bake_options *o, size_t struct_size);
#define vxt_bake_options_init(o) vxt_bake_options_init_sized((o), sizeof *(o))

/* Bake a source into a texture.  Output is identical for any thread count. */
VXT_API vxt_result vxt_bake(const vxt_source *src, const vxt_bake_options *opt, vxt_texture **out,
                            vxt_diag *diag);
/* ---- the texture: lifetime, metadata, settings --------------------------------- */
/* Free a texture; NULL is allowed. */
VXT_API void vxt_texture_free(vxt_texture *t);
/* Set a metadata key/value (UTF-8, NUL-terminated; key not starting "vxt:" is user
 * data, "vxt:" keys are reserved for the library and its tool).  Not thread-safe. */
VXT_API vxt_result vxt_texture_set_meta(vxt_texture *t, const char *key, const char *value);
/* Look a metadata value up; NULL if absent. */
VXT_API const char *vxt_texture_meta(const vxt_texture *t, const char *key);
/* Number of metadata entries and the i-th pair (sorted by key). */
VXT_API size_t vxt_texture_meta_count(const vxt_texture *t);
VXT_API void vxt_texture_meta_at(const vxt_texture *t, size_t i, const char **key, const char **value);
/* Make the writer code tables as quadtrees within `max_error` (0: flat tables).
 * Not thread-safe.  Needs angles = 2^L + 1 and float32 samples. */
VXT_API vxt_result vxt_texture_set_error_budget(vxt_texture *t, vxt_error_metric metric, double max_error);
/* Replace the coarse levels by `count` levels in all (1 = finest only, 0 = the
 * default), each prefiltered from the next finer: transmittance averaged over the
 * coarse sample's tent footprint, stored as optical depth.  Not thread-safe. */
VXT_API vxt_result vxt_texture_build_levels(vxt_texture *t, int count, vxt_diag *diag);
/* Interpolate directions bilinearly or by Catmull-Rom (recorded in the file).
 * Not thread-safe. */
VXT_API vxt_result vxt_texture_set_interp(vxt_texture *t, vxt_interp interp);
/* Per-face tables: read a ray that leaves within 10 degrees of its exit face's
 * plane, more obliquely than it entered, at its exit end (on, the default of a
 * bake without lines_once; recorded in the file, format-spec 7.3) or always at
 * its entry (off: what readers before 0.3 do).  Not thread-safe. */
VXT_API vxt_result vxt_texture_set_oblique_exits(vxt_texture *t, int on);
/* Place the box in the world: 3x4 row-major object-to-world affine map
 * (invertible).  Optical depth is a property of the medium and does not scale
 * with the transform.  Not thread-safe. */
VXT_API vxt_result vxt_texture_set_transform(vxt_texture *t, const double m[12]);
/* Hold a resident, complete face-pair texture's tables as binary16 (half the
 * memory; values rounded to nearest, below 2^-14 to 0): lookups still work,
 * writing, export and levels then fail.  Not thread-safe. */
VXT_API vxt_result vxt_texture_hold_half(vxt_texture *t, vxt_diag *diag);
/* How a resident face-pair texture's tables are held (vxt_texture_hold, the
 * open option `resident`, `--resident`): float32 as read, binary16, or q8 --
 * 8 bits a value, sqrt(tau) in 256 steps per block (an entry node's exit
 * nodes on one exit face), a quarter of float32's memory; vxt_info's
 * resident_max_dtau and resident_max_dt give the largest change made. */
typedef enum vxt_resident { VXT_RESIDENT_F32 = 0, VXT_RESIDENT_F16 = 1, VXT_RESIDENT_Q8 = 2 } vxt_resident;
/* Hold the tables in `form` (F16 as vxt_texture_hold_half); F32 on float32
 * tables does nothing, and a form other than the one held is refused (read
 * the file again).  Writing, export and levels then fail.  Not thread-safe. */
VXT_API vxt_result vxt_texture_hold(vxt_texture *t, vxt_resident form, vxt_diag *diag);
/* The name of a form ("f32", "f16", "q8"; "?" for others). */
VXT_API const char *vxt_resident_name(vxt_resident form);

/* ---- reading ------------------------------------------------------------------ */
typedef struct vxt_open_options {
    size_t struct_size;          /* sizeof(vxt_open_options) */
    uint64_t max_decoded_bytes;  /* total decoded table bytes (default 4 GiB) */
    uint64_t max_chunk_bytes;    /* one chunk, compressed or not (default 256 MiB) */
    uint32_t max_cells_per_axis; /* J and K (default 65536) */
    uint32_t max_angles;         /* direction samples per axis (default 4096) */
    uint32_t max_chunks;         /* index entries (default 1 << 20) */
    uint64_t max_meta_bytes;     /* metadata block (default 16 MiB) */
    const vxt_allocator *alloc;
    /* Non-zero: read only the header, blocks and index now and each chunk when a
     * query first needs it (thread-safe; the source must outlive the texture:
     * the buffer of vxt_open_memory, the callback of vxt_open_callbacks, which
     * is then called under a lock; vxt_open_file maps the file). */
    int lazy;
    uint64_t cache_bytes; /* lazy: decoded chunks kept (default 64 MiB; at least one chunk) */
    /* Non-zero: leave a file's depth profiles unread, as a reader without them
     * would (their index is still checked); segments then get the chord's share.
     * A lazy read fetches profile chunks as segments need them, unless this is set. */
    int skip_profiles;
    /* Non-zero: hold a face-pair file's tables as binary16 once read, as
     * vxt_texture_hold_half does (other files are read as float32; vxt_info's
     * half_tables tells).  Needs a resident read: not with lazy, nor a stream. */
    int half_tables;
    /* vxt_resident: how to hold a face-pair file's tables once read (0: float32;
     * half_tables set: binary16), as vxt_texture_hold; the same rules. */
    int resident;
} vxt_open_options;

/* Safe defaults for vxt_open_options (the macro passes the caller's struct size). */
VXT_API void vxt_open_options_init_sized(vxt_open_options *o, size_t struct_size);
#define vxt_open_options_init(o) vxt_open_options_init_sized((o), sizeof *(o))

/* pread-style callback: read exactly `size` bytes at `offset` into `dst`;
 * return the number of bytes read (less than size only at end of input). */
typedef size_t (*vxt_read_fn)(void *user, uint64_t offset, void *dst, size_t size);

/* Open from a memory buffer: read whole and not retained after return, unless
 * opt->lazy, when it must outlive the texture (chunks are read on demand). */
VXT_API vxt_result vxt_open_memory(const void *data, size_t size, const vxt_open_options *opt,
                                   vxt_texture **out, vxt_diag *diag);
/* Open from a read callback of an input of `size` bytes. */
VXT_API vxt_result vxt_open_callbacks(vxt_read_fn read, void *user, uint64_t size,
                                      const vxt_open_options *opt, vxt_texture **out, vxt_diag *diag);
/* Open a file by path (memory-mapped when opt->lazy is set). */
VXT_API vxt_result vxt_open_file(const char *path, const vxt_open_options *opt, vxt_texture **out,
                                 vxt_diag *diag);

/* ---- writing ------------------------------------------------------------------ */
/* Sink for the encoder: write `size` bytes; return 0 on success. */
typedef int (*vxt_write_fn)(void *user, const void *data, size_t size);

/* Serialize to a sink; bytes are written front to back, no seeking. */
VXT_API vxt_result vxt_write(const vxt_texture *t, vxt_write_fn write, void *user, vxt_diag *diag);
/* Serialize into a new buffer (free it with the texture's allocator, or free()
 * when none was given). */
VXT_API vxt_result vxt_write_memory(const vxt_texture *t, void **data, size_t *size, vxt_diag *diag);
/* Write a file atomically: a temporary file beside `path`, renamed on success;
 * on failure no file is left and an existing `path` is untouched. */
VXT_API vxt_result vxt_write_file(const vxt_texture *t, const char *path, vxt_diag *diag);

/* ---- information ---------------------------------------------------------------- */
/* Structs the library writes into (vxt_info, vxt_level_info, vxt_part_info,
 * vxt_export_layout, vxt_io_stats, vxt_chunk_info, vxt_hit, vxt_stream_status)
 * begin with struct_size, which the caller sets (`vxt_info i = {.struct_size = sizeof i};`):
 * the library writes no byte at or past it, so a program built against an
 * older header keeps its memory; 0 reads as the 1.0 size.  vxt_face_info and
 * vxt_diag are frozen: they will not change. */
typedef struct vxt_face_info {
    double S[3], Up[3], N[3]; /* orthonormal frame, N into the box, S = Up x N */
    double origin[3];         /* face corner where (u, v) = (0, 0) */
    double extent[2];         /* face size along S and Up */
    double T[12], Tinv[12];   /* face-local <-> object, 3x4 row-major */
    uint32_t grid[2];         /* spatial samples J (along S) x K (along Up); see vxt_layout */
} vxt_face_info;

typedef struct vxt_info {
    size_t struct_size;              /* the caller sets it: sizeof(vxt_info) (library.md "Getters") */
    int level_count;                 /* levels of detail, 0 the finest */
    int lines_once;                  /* each line stored at one end (vxt_bake_options.lines_once) */
    int oblique_exits;               /* per-face: oblique exits read at the exit end (set_oblique_exits) */
    uint64_t all_levels_value_count; /* samples of every level */
    int format_major, format_minor;
    vxt_param param;
    vxt_layout layout;
    vxt_sample_type type;
    uint32_t angles[2]; /* direction samples along the two direction axes */
    double box_min[3], box_max[3];
    double object_to_world[12], world_to_object[12];
    int has_transform;
    uint32_t tile_cells;
    vxt_interp interp;
    double max_error; /* the budget the writer codes with (0: flat tables) */
    vxt_error_metric error_metric;
    uint64_t value_count;   /* samples of the full-resolution tables over all faces */
    uint64_t decoded_bytes; /* value_count * sample size */
    vxt_face_info faces[6];
    /* values per spatial sample of each face at level 0: angles[0] * angles[1],
     * or with VXT_PARAM_PAIRS the exit nodes of the faces after it */
    uint64_t values_per_sample[6];
    int profiles;             /* the file carries depth profiles (vxt_bake_options.profiles) */
    int profiles_ready;       /* they answer segment queries now (not while streaming, nor lazy) */
    double profile_error;     /* their knot budget in tau */
    uint64_t profile_bytes;   /* their chunks in the file, leaders included (0 if baked) */
    uint32_t sketch_nodes[3]; /* the density sketch's nodes along x, y, z (0 if none) */
    double sketch_scale;      /* the density its top code stands for */
    uint32_t light_nodes[3];  /* the light volume's nodes along x, y, z (0 if none) */
    double light_dir[3];      /* its direction toward the light, object space, unit */
    int half_tables;          /* the tables are held as binary16 (vxt_texture_hold_half) */
    int radiance;             /* radiance tables (format-spec 16): vxt_hit.radiance is answered */
    double light_color[3], albedo[3], phase_g; /* what they were baked for (radiance only) */
    vxt_resident resident;                     /* how the tables are held (vxt_texture_hold) */
    /* the largest change holding made to a value: |d tau| and |d exp(-tau)| (0 as float32) */
    double resident_max_dtau, resident_max_dt;
    /* 1.3: emission tables (format-spec 16.4): radiance includes emitted light */
    int emission;
    double emission_scale;    /* what the emission's density was scaled by */
    char emission_name[64];   /* the emission grid's recorded name, NUL-terminated */
    double emission_color[3]; /* 1.4: its colour (1, 1, 1 when the file records none) */
} vxt_info;

/* Describe a texture (zeros and VXT_ERR_INVALID_ARG for a NULL one). */
VXT_API vxt_result vxt_texture_info(const vxt_texture *t, vxt_info *info);

typedef struct vxt_level_info {
    size_t struct_size; /* sizeof(vxt_level_info) */
    uint32_t angles[2];
    uint32_t grid[6][2];           /* spatial samples J x K of each face at this level */
    uint64_t value_count;          /* samples of the level */
    uint64_t stored_bytes;         /* its chunks in the file, leaders included (0 if baked) */
    size_t chunks, chunks_ready;   /* chunks of the level; how many are decoded (streams) */
    uint64_t values_per_sample[6]; /* as vxt_info.values_per_sample, at this level */
} vxt_level_info;

/* Describe level `level` (0 finest); VXT_ERR_INVALID_ARG, nothing written, if out of range. */
VXT_API vxt_result vxt_texture_level(const vxt_texture *t, int level, vxt_level_info *out);

/* ---- bakes in parts (README "Bakes past one machine") --------------------------- */
/* A share of a bake, baked on its own (another process, another machine) and
 * merged with the others into a texture identical to vxt_bake's: part I of N
 * holds a deterministic range of level-0 spatial samples, in the order face,
 * k, j, balanced by value count.  Options must give the resolution
 * (auto_resolution 0); threads and progress apply to the part's bake. */
typedef struct vxt_part vxt_part;
typedef struct vxt_part_info {
    size_t struct_size;            /* sizeof(vxt_part_info) */
    uint32_t index, count;         /* part `index` of `count` */
    uint64_t fingerprint;          /* of the source, box and options: equal in parts of one bake */
    uint64_t cell_begin, cell_end; /* its level-0 spatial samples */
    uint64_t cell_count;           /* of the whole bake */
    uint64_t value_count;          /* its values */
} vxt_part_info;

/* Bake part `index` of `count` (1 .. 65536) of what vxt_bake(src, opt) bakes. */
VXT_API vxt_result vxt_bake_part(const vxt_source *src, const vxt_bake_options *opt, uint32_t index,
                                 uint32_t count, vxt_part **out, vxt_diag *diag);
/* Metadata and a transform the merged texture gets (vxt_texture_set_meta and
 * vxt_texture_set_transform after the bake, in the same order): every part of
 * a bake must carry the same. */
VXT_API vxt_result vxt_part_set_meta(vxt_part *p, const char *key, const char *value);
VXT_API vxt_result vxt_part_set_transform(vxt_part *p, const double m[12]);
/* Describe a part (zeros and VXT_ERR_INVALID_ARG for a NULL one). */
VXT_API vxt_result vxt_part_get_info(const vxt_part *p, vxt_part_info *out);
/* Write a part file (.vxtp, format-spec section 12) atomically; read one back,
 * checking every field and checksum. */
VXT_API vxt_result vxt_part_write_file(const vxt_part *p, const char *path, vxt_diag *diag);
VXT_API vxt_result vxt_part_read_file(const char *path, const vxt_allocator *alloc, vxt_part **out,
                                      vxt_diag *diag);
/* The same from memory (the diag names it "part"). */
VXT_API vxt_result vxt_part_read_memory(const void *data, size_t size, const vxt_allocator *alloc,
                                        vxt_part **out, vxt_diag *diag);
/* The texture of parts 0 .. N-1 (any order): refused, naming the argument,
 * unless they have one fingerprint, options, metadata and count, and each
 * index is there once. */
VXT_API vxt_result vxt_merge_parts(const vxt_part *const *parts, size_t n, vxt_texture **out, vxt_diag *diag);
VXT_API void vxt_part_free(vxt_part *p);

/* ---- GPU export (docs/gpu.md; shaders/vxt.glsl samples it) ---------------------- */
/* A level's tables as the layers of one 2D texture array of one channel (tau),
 * width x height texels a layer, rows y and columns x in the tables' own node
 * order: a face-pair texture has 15 layers, one per pair f < g in the order
 * (0,1), (0,2), .., (4,5), texel (x, y) the line from entry node y = k*J_f + j
 * of face f to exit node x = k'*J_g + j' of face g; a per-face texture has 6,
 * texel (x, y) direction sample x = b*na + a of spatial sample y = k*J + j.
 * Texels past a smaller table's rows or columns are 0. */
#define VXT_EXPORT_MAX_LAYERS 15
typedef struct vxt_export_layout {
    size_t struct_size; /* sizeof(vxt_export_layout) */
    int level;
    vxt_param param;
    vxt_interp interp;
    uint32_t width, height, layers;
    int layer_faces[VXT_EXPORT_MAX_LAYERS][2]; /* (f, g) of each pair layer; (f, -1) per face */
    uint32_t grid[6][2];                       /* spatial samples (nodes) J x K of each face */
    double pos_scale[6][2];                    /* sample coordinate along S, Up = u * pos_scale + pos_bias */
    double pos_bias;
    uint32_t angles[2];     /* direction samples na x nb of this level (per-face kinds) */
    double dir_scale;       /* level-0 direction coordinates to this level's */
    uint32_t param_samples; /* the n vxt_param_from_dir maps directions with (level 0's na) */
    int lines_once;         /* per-face: a direction with d.x < 0 is read at its exit end */
    int oblique_exits;      /* per-face: oblique exits read at the exit end (format-spec 7.3) */
} vxt_export_layout;

/* The layout of level `level`'s export (box, faces and transform: vxt_texture_info). */
VXT_API vxt_result vxt_export_layout_of(const vxt_texture *t, int level, vxt_export_layout *out,
                                        vxt_diag *diag);
/* Bytes of the export of that layout in `type` (VXT_SAMPLE_F16 or VXT_SAMPLE_F32). */
VXT_API size_t vxt_export_size(const vxt_export_layout *layout, vxt_sample_type type);
/* Fill `out` (size bytes, at least vxt_export_size) with level `level`'s tables,
 * layer after layer, row after row: ready for glTexImage3D(GL_TEXTURE_2D_ARRAY,
 * .., GL_RED, GL_HALF_FLOAT or GL_FLOAT, out).  Reads a lazy texture's chunks;
 * VXT_ERR_TRUNCATED from a stream not complete. */
VXT_API vxt_result vxt_export_tables(const vxt_texture *t, int level, vxt_sample_type type, void *out,
                                     size_t size, vxt_diag *diag);
/* Fill `out` (2 x vxt_export_size of level 0's layout) with the radiance tables
 * (vxt_info.radiance) in level 0's layout, two values a texel (GL_RG): the light
 * scattered toward the pair's face f, then toward g, for unit colour, albedo and
 * phase (docs/gpu.md "Radiance").  VXT_ERR_INVALID_ARG if the texture has none. */
VXT_API vxt_result vxt_export_radiance(const vxt_texture *t, vxt_sample_type type, void *out, size_t size,
                                       vxt_diag *diag);
/* The emission tables (vxt_info.emission, 1.3) as vxt_export_radiance lays
 * out the radiance: two values a texel, toward f then g, added to each channel. */
VXT_API vxt_result vxt_export_emission(const vxt_texture *t, vxt_sample_type type, void *out, size_t size,
                                       vxt_diag *diag);

typedef struct vxt_io_stats {
    size_t struct_size;      /* sizeof(vxt_io_stats) */
    uint64_t bytes_read;     /* read from the source since open, header and index included */
    uint64_t chunks_fetched; /* chunk reads (a lazy texture re-reads an evicted chunk) */
    uint64_t evictions;      /* lazy: chunks dropped to stay within cache_bytes */
    uint64_t cached_bytes;   /* lazy: decoded bytes held now */
} vxt_io_stats;

/* What opening and querying a texture has read so far (zeros and
 * VXT_ERR_INVALID_ARG for a NULL texture). */
VXT_API vxt_result vxt_texture_io_stats(const vxt_texture *t, vxt_io_stats *out);
/* VXT_OK, or the first error a lazy fetch met (queries that needed the chunk
 * returned NaN); the message goes to diag. */
VXT_API vxt_result vxt_texture_status(const vxt_texture *t, vxt_diag *diag);

/* One chunk of the container a texture was read from (its index entry). */
/* How a chunk is stored (format-spec 5, 6): vxt_chunk_info.codec and .filter. */
typedef enum vxt_codec {
    VXT_CODEC_STORED = 0,
    VXT_CODEC_ZLIB = 1,
    VXT_CODEC_QUADTREE = 2,         /* quadtree tables of tau */
    VXT_CODEC_QUADTREE_OPACITY = 3, /* quadtree tables of opacity */
    VXT_CODEC_QUANT = 4,            /* uniform steps, predicted, zlib (read only) */
    VXT_CODEC_QUANT_RANGE = 5       /* uniform steps, predicted, range-coded */
} vxt_codec;
typedef enum vxt_chunk_filter {
    VXT_CHUNK_FILTER_NONE = 0,
    VXT_CHUNK_FILTER_CELL_DELTA = 1 /* each table minus the previous one, in byte planes */
} vxt_chunk_filter;

typedef struct vxt_chunk_info {
    size_t struct_size;                   /* sizeof(vxt_chunk_info) */
    uint32_t level, face, j0, k0, nj, nk; /* which tile of which face: spatial samples j0.., k0.. */
    uint32_t codec, filter;               /* vxt_codec, vxt_chunk_filter */
    uint64_t offset, stored_size, raw_size;
    uint32_t crc;
} vxt_chunk_info;

/* Number of chunks of the file a texture was opened from (0 for a baked texture). */
VXT_API size_t vxt_texture_chunk_count(const vxt_texture *t);
/* Read, CRC-check and decode chunk i of a lazily opened texture (not cached);
 * VXT_OK for a texture opened whole or streamed (its chunks are checked as they
 * are read).  How `vxt verify` names each damaged chunk. */
VXT_API vxt_result vxt_texture_check_chunk(const vxt_texture *t, size_t i, vxt_diag *diag);
/* The i-th chunk in file order; VXT_ERR_INVALID_ARG, nothing written, if i is out of range. */
VXT_API vxt_result vxt_texture_chunk(const vxt_texture *t, size_t i, vxt_chunk_info *out);
/* Stored sample of face `face`, cell (j, k), direction sample (a, b), as decoded
 * (level 0; NaN while its chunk has not arrived).  Face-pair tables: `a` is the
 * index in the spatial sample's run (format-spec 4.4) and b is 0. */
VXT_API float vxt_sample(const vxt_texture *t, int face, uint32_t j, uint32_t k, uint32_t a, uint32_t b);
/* Face-pair tables: the stored tau of the line from node (ja, ka) of face fa to
 * node (jb, kb) of face fb, in either order, at `level`; NaN if out of range, not
 * a pair file, or not arrived. */
VXT_API float vxt_sample_line(const vxt_texture *t, int level, int fa, uint32_t ja, uint32_t ka, int fb,
                              uint32_t jb, uint32_t kb);
/* The same at level `level`. */
VXT_API float vxt_sample_at(const vxt_texture *t, int level, int face, uint32_t j, uint32_t k, uint32_t a,
                            uint32_t b);
/* Face coordinates (u, v) of spatial sample (j, k) of a face. */
VXT_API void vxt_sample_position(const vxt_texture *t, int face, uint32_t j, uint32_t k, double uv[2]);
/* The same at level `level`. */
VXT_API void vxt_sample_position_at(const vxt_texture *t, int level, int face, uint32_t j, uint32_t k,
                                    double uv[2]);
/* Face-local unit direction (d.S, d.Up, d.N) of direction sample (a, b). */
VXT_API void vxt_sample_direction(const vxt_texture *t, uint32_t a, uint32_t b, double d[3]);

/* ---- lookups and traces ------------------------------------------------------ */
/* Optical depth entering face `face` at face coordinates (u, v) (object units
 * from the face origin along S and Up) with the paper's angles alpha, beta in
 * radians, alpha = atan(d.S / d.N), beta = atan(d.Up / d.N), |alpha|,|beta| <= pi/2.
 * Bilinear over the four nearest spatial samples; over directions as the texture's vxt_interp says. */
VXT_API float vxt_lookup(const vxt_texture *t, int face, double u, double v, double alpha, double beta);
/* Same, with a face-local direction (d.S, d.Up, d.N), d.N >= 0, any length > 0. */
VXT_API float vxt_lookup_dir(const vxt_texture *t, int face, double u, double v, const double dlocal[3]);

enum {
    VXT_HIT_MISS = 1u << 0,     /* the ray does not meet the box: tau = 0 */
    VXT_HIT_INSIDE = 1u << 1,   /* origin inside the box: tau is an estimate (see trace) */
    VXT_HIT_EDGE = 1u << 2,     /* entry point on a box edge or corner */
    VXT_HIT_COARSER = 1u << 3,  /* answered from a coarser level than asked: finer data not in yet */
    VXT_HIT_NODATA = 1u << 4,   /* no level holds this ray's samples yet: tau = 0 */
    VXT_HIT_ESTIMATE = 1u << 5, /* part of a chord without depth profiles: its share of the chord's tau */
    VXT_HIT_PROFILE = 1u << 6,  /* part of a chord answered from the file's depth profiles */
    VXT_HIT_SKETCH = 1u << 7,   /* part of a chord: its share by the file's density sketch */
    VXT_HIT_LIGHT = 1u << 8,    /* from inside toward the file's light: its light volume */
    VXT_HIT_RADIANCE = 1u << 9  /* radiance holds the light scattered toward the ray's origin */
};

typedef struct vxt_hit {
    size_t struct_size;   /* sizeof(vxt_hit); 0 reads as the 1.0 size (library.md "Getters") */
    double tau;           /* optical depth along the ray inside the box */
    double transmittance; /* exp(-tau) */
    double t_in, t_out;   /* ray parameters (world) of box entry and exit; segments: of a + s (b - a) */
    double u, v;          /* entry point in face coordinates */
    double alpha, beta;   /* entry angles (radians) */
    double tau_chord;     /* the whole chord's tau (equals tau unless INSIDE) */
    int face;             /* entry face, -1 on a miss */
    unsigned flags;       /* VXT_HIT_* */
    double level;         /* level that answered (0 finest; fractional when two were blended) */
    /* With radiance tables, for a ray from outside the box (VXT_HIT_RADIANCE):
     * the single-scattered light reaching the origin, R, G, B (light colour x
     * albedo x phase x the table's integral), plus the emitted light reaching
     * it when the file has emission tables; a renderer composites
     * background x transmittance + radiance.  0 otherwise. */
    double radiance[3];
} vxt_hit;

/* Trace a world-space ray (dir need not be unit).  A ray that misses gives
 * tau = 0 and VXT_HIT_MISS.  A ray whose origin is inside the box gets the
 * part of its chord ahead of the origin, VXT_HIT_INSIDE, and tau_chord the
 * total: from depth profiles when the file has them (VXT_HIT_PROFILE), else
 * the chord's tau times the share its density sketch puts ahead of the origin
 * (VXT_HIT_SKETCH), else times the share of its length (exact for uniform
 * density; VXT_HIT_ESTIMATE); toward the light of a file's light volume, from
 * that volume (VXT_HIT_LIGHT).  `hit` may be NULL; the return value is tau. */
VXT_API double vxt_trace(const vxt_texture *t, const double origin[3], const double dir[3], vxt_hit *hit);
/* Trace a ray cone: `width` is its width at the origin and `spread` its growth
 * per unit length (2 tan of the half-angle; a pinhole camera's pixel gives
 * width 0, spread = pixel size / focal length), in world units.  Reads the
 * coarsest level that resolves the footprint at the entry point, blending the
 * two nearest levels in transmittance so nothing pops; width = spread = 0 is
 * vxt_trace. */
VXT_API double vxt_trace_footprint(const vxt_texture *t, const double origin[3], const double dir[3],
                                   double width, double spread, vxt_hit *hit);
/* Trace at a given level of detail (fractional: blended); clamped to the levels. */
VXT_API double vxt_trace_level(const vxt_texture *t, const double origin[3], const double dir[3],
                               double level, vxt_hit *hit);
/* Trace n rays: origins and dirs are 3n doubles; tau (n doubles) is required,
 * transmittance (n doubles) optional.  Answers are vxt_trace's bit for bit;
 * batches of 1024 rays or more over face-pair Catmull-Rom tables above 1 MiB
 * are looked up in locality order, through one scratch block from the
 * texture's allocator (vxt_batch_scratch_size; unsorted if refused). */
VXT_API void vxt_trace_batch(const vxt_texture *t, size_t n, const double *origins, const double *dirs,
                             double *tau, double *transmittance);
/* Bytes of scratch with which a batch of n rays or segments runs sorted (at
 * most about 15 MB: 116 bytes a query); 0 if it would not sort. */
VXT_API size_t vxt_batch_scratch_size(const vxt_texture *t, size_t n);
/* vxt_trace_batch with the caller's scratch and no allocation: sorted in
 * chunks that fit `size` bytes (any alignment; one call at a time per block),
 * unsorted if scratch is NULL or too small for 1024 rays. */
VXT_API void vxt_trace_batch_scratch(const vxt_texture *t, size_t n, const double *origins,
                                     const double *dirs, double *tau, double *transmittance, void *scratch,
                                     size_t size);
/* vxt_trace_batch over a file with radiance tables (1.3): also each ray's
 * radiance (3n doubles, R G B a ray), vxt_hit.radiance bit for bit (0 where
 * VXT_HIT_RADIANCE would be clear); sorted as vxt_trace_batch. */
VXT_API void vxt_trace_batch_lit(const vxt_texture *t, size_t n, const double *origins, const double *dirs,
                                 double *tau, double *radiance);
/* vxt_trace_batch_lit with the caller's scratch (vxt_batch_scratch_size) and no
 * allocation, as vxt_trace_batch_scratch (1.3). */
VXT_API void vxt_trace_batch_lit_scratch(const vxt_texture *t, size_t n, const double *origins,
                                         const double *dirs, double *tau, double *radiance, void *scratch,
                                         size_t size);
/* Optical depth between world points a and b (either inside, outside or on
 * the box; the segment is clipped to it), as vxt_trace answers a ray's part
 * of its chord; a == b or a segment missing the box gives 0. */
VXT_API double vxt_trace_segment(const vxt_texture *t, const double a[3], const double b[3], vxt_hit *hit);
/* The file's density sketch (format-spec 14) at object-space point p:
 * trilinear, clamped to the box; 0 if the texture has none. */
VXT_API double vxt_sketch_density(const vxt_texture *t, const double p[3]);
/* The file's light volume (format-spec 15) at object-space point p: the
 * transmittance toward its light, trilinear, clamped to the box; 1 if none. */
VXT_API double vxt_light_transmittance(const vxt_texture *t, const double p[3]);
/* vxt_trace_segment for n segments: a and b are 3n doubles; tau required,
 * transmittance optional; sorted as vxt_trace_batch is. */
VXT_API void vxt_trace_segment_batch(const vxt_texture *t, size_t n, const double *a, const double *b,
                                     double *tau, double *transmittance);
/* vxt_trace_segment_batch with the caller's scratch (vxt_batch_scratch_size), as
 * vxt_trace_batch_scratch. */
VXT_API void vxt_trace_segment_batch_scratch(const vxt_texture *t, size_t n, const double *a, const double *b,
                                             double *tau, double *transmittance, void *scratch, size_t size);

/* ---- random lines ---------------------------------------------------------- */
/* Uniform double in [0, 1) from *state (splitmix64: the same sequence on every
 * platform; any seed will do). */
VXT_API double vxt_random_uniform(uint64_t *state);
/* A random line meeting the box [lo, hi], isotropic and uniform ("IUR" lines:
 * direction uniform on the sphere, and the line's point in the plane through
 * the box centre perpendicular to it uniform on the disc of the box's bounding
 * sphere, drawn again until the line meets the box): o outside the box, d unit.
 * The resolution search, `vxt eval`, the tests and the benchmarks all measure
 * error on these lines. */
VXT_API void vxt_random_line(uint64_t *state, const double lo[3], const double hi[3], double o[3],
                             double d[3]);
/* A random view ray of the box [lo, hi]: the eye o uniform on the sphere of
 * radius twice the box's diagonal around its centre, d the unit direction from
 * it to a point uniform in the box -- rays a viewer aims at the volume, harder
 * than IUR lines, many of which clip a corner.  The resolution search checks
 * both; `vxt eval` reports both. */
VXT_API void vxt_random_view_ray(uint64_t *state, const double lo[3], const double hi[3], double o[3],
                                 double d[3]);

/* ---- streaming -------------------------------------------------------------- */
/* An incremental decoder: feed the file's bytes as they arrive, in pieces of any
 * size, and query its texture at any time.  Chunks arrive coarse level first;
 * queries answer from the finest level whose samples are in (vxt_hit.level and
 * VXT_HIT_COARSER / VXT_HIT_NODATA say which).  Memory: the decoded tables plus
 * one chunk.  Feeding and querying may run on different threads (one feeder). */
typedef struct vxt_stream vxt_stream;

typedef struct vxt_stream_status {
    size_t struct_size;              /* sizeof(vxt_stream_status) */
    uint64_t bytes_fed;              /* bytes accepted so far */
    uint64_t file_size;              /* from the header; 0 until it has arrived */
    size_t chunks_done, chunk_count; /* in file order: the tables', then any depth profiles' */
    int finest_complete;             /* finest level with every chunk in, -1 if none */
    int have_texture;                /* header, blocks and index are in: queries work */
    int done;                        /* the whole file arrived and checked */
} vxt_stream_status;

/* Start a stream (limits and allocator from opt, which may be NULL; lazy is ignored). */
VXT_API vxt_result vxt_stream_create(const vxt_open_options *opt, vxt_stream **out, vxt_diag *diag);
/* Feed the next `size` bytes.  An error is sticky: later calls return it. */
VXT_API vxt_result vxt_stream_feed(vxt_stream *s, const void *data, size_t size, vxt_diag *diag);
/* Declare the end of input: VXT_ERR_TRUNCATED if the file is not complete. */
VXT_API vxt_result vxt_stream_finish(vxt_stream *s, vxt_diag *diag);
/* The texture being decoded, NULL until the header, blocks and index are in;
 * owned by the stream (valid until vxt_stream_free or vxt_stream_take). */
VXT_API const vxt_texture *vxt_stream_texture(const vxt_stream *s);
/* Take ownership of the texture (complete or not; free it with vxt_texture_free);
 * the stream accepts no more bytes. */
VXT_API vxt_texture *vxt_stream_take(vxt_stream *s);
/* Progress of a stream (zeros and VXT_ERR_INVALID_ARG for a NULL one). */
VXT_API vxt_result vxt_stream_get_status(const vxt_stream *s, vxt_stream_status *st);
/* Free a stream and, unless taken, its texture; NULL is allowed. */
VXT_API void vxt_stream_free(vxt_stream *s);
/* The former name of vxt_stream_free, kept for programs written against 0.1. */
VXT_API void vxt_stream_destroy(vxt_stream *s);

/* Direction parameterization helpers (exposed for tools and tests). */
/* Names of the enums as the tool and the file's metadata spell them
 * ("hemioct", "paper", "pairs"; "bilinear", "cubic"; "transmittance", "tau",
 * "scales"); "?" for an unknown value. */
VXT_API const char *vxt_param_name(vxt_param p);
VXT_API const char *vxt_interp_name(vxt_interp i);
VXT_API const char *vxt_error_metric_name(vxt_error_metric m);
/* The value a name spells; 0 on success, -1 if the name is unknown. */
VXT_API int vxt_param_from_name(const char *name, vxt_param *out);
VXT_API int vxt_interp_from_name(const char *name, vxt_interp *out);
VXT_API int vxt_error_metric_from_name(const char *name, vxt_error_metric *out);
/* Map a face-local direction (z = d.N >= 0) to parameter-space coordinates in
 * [0, n-1] sample units for a table of n samples per axis. */
VXT_API void vxt_param_from_dir(vxt_param p, uint32_t n, const double d[3], double *fa, double *fb);
/* Unit face-local direction of fractional sample coordinates (fa, fb). */
VXT_API void vxt_param_to_dir(vxt_param p, uint32_t n, double fa, double fb, double d[3]);

#ifdef __cplusplus
}
#endif
#endif
