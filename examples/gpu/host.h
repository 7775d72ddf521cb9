/* The host side of libvxt's GPU path, as an engine would write it: a headless
 * OpenGL 4.5 core context (EGL, surfaceless), an export read from its EXR with
 * OpenEXRCore alone (no libvxt), uploaded as a 2D texture array with the
 * VxtParams block filled from its vxt* attributes, and shaders/vxt.glsl run
 * over a buffer of rays in a compute shader.  Used by examples/gpu/render.c
 * and tests/test_gpu.c. */
#ifndef VXT_GPU_HOST_H
#define VXT_GPU_HOST_H

#include <stddef.h>

typedef struct gpuh gpuh;

/* Outcome of gpuh_open: ready, no EGL/GL 4.5 on this machine, or an error. */
enum { GPUH_OK = 0, GPUH_NO_GPU = 1, GPUH_ERROR = 2 };

/* Create the context; on failure *out is NULL and err says why.  `renderer`
 * (may be NULL) gets GL_RENDERER | GL_VERSION. */
int gpuh_open(gpuh **out, char *renderer, size_t rsz, char *err, size_t errsz);
/* Read part `part` of an export (`vxt export` output) and upload it; the
 * texture's bytes go to *bytes (may be NULL).  0 on success. */
int gpuh_load_exr(gpuh *g, const char *path, int part, size_t *bytes, char *err, size_t errsz);
/* Compile the compute shader around the sampler at glsl_path.  0 on success. */
int gpuh_build(gpuh *g, const char *glsl_path, char *err, size_t errsz);
/* Transmittance of n world-space rays (ox oy oz dx dy dz each) into T;
 * *seconds (may be NULL) gets the dispatch's wall time.  0 on success. */
int gpuh_run(gpuh *g, size_t n, const float *rays, float *T, double *seconds, char *err, size_t errsz);
/* Lit files (docs/gpu.md "Radiance"): after gpuh_load_exr, the export's part
 * "radiance" and what it was baked for (light, colour x albedo, phase), bound
 * as texture unit 1 (RG); and its part "emission" when it has one, unit 2
 * (RG; the sampler defines VXT_ES_EMISSION).  0 on success. */
int gpuh_load_radiance(gpuh *g, const char *path, size_t *bytes, char *err, size_t errsz);
/* Whether gpuh_load_radiance found an emission part. */
int gpuh_has_emission(const gpuh *g);
/* Like gpuh_build, for a sampler that defines vec4 vxt_lit(vec3 o, vec3 d)
 * (radiance, tau) with uniforms vxt_light_dir, vxt_light_rgb, vxt_phase_g. */
int gpuh_build_lit(gpuh *g, const char *glsl_path, char *err, size_t errsz);
/* (radiance R, G, B, tau) of n rays into L (4 floats a ray).  0 on success. */
int gpuh_run_lit(gpuh *g, size_t n, const float *rays, float *L, double *seconds, char *err, size_t errsz);
void gpuh_close(gpuh *g);

#endif
