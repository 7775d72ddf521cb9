/* The Python module's C half (imported as vxt._vxt; python/vxt/__init__.py is
 * the interface people call): a Texture type over a vxt_texture, tracing from
 * NumPy arrays through the batch entry points with the GIL released, bakes of
 * a NumPy density or a scene text, exports as arrays.  Library errors become
 * vxt.VxtError carrying vxt_diag's message and the vxt_result code. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include "vxt.h"

#include <math.h>
#include <string.h>

static PyObject *VxtError; /* vxt.VxtError; its args are (message, code) */

static PyObject *raise_vxt(vxt_result r, const vxt_diag *d, const char *what) {
    const char *msg = d && d->message[0] ? d->message : vxt_strerror(r);
    PyObject *args = Py_BuildValue("(si)", msg, (int)r);
    if (args) PyErr_SetObject(VxtError, args);
    Py_XDECREF(args);
    (void)what;
    return NULL;
}

/* ---- the Texture type ---------------------------------------------------- */
typedef struct {
    PyObject_HEAD vxt_texture *t;
    int busy; /* calls running with the GIL released: close() waits for none */
} TextureObject;

static PyTypeObject TextureType;

static PyObject *texture_new(vxt_texture *t) {
    TextureObject *o = PyObject_New(TextureObject, &TextureType);
    if (!o) {
        vxt_texture_free(t);
        return NULL;
    }
    o->t = t;
    o->busy = 0;
    return (PyObject *)o;
}

static void texture_dealloc(TextureObject *o) {
    vxt_texture_free(o->t); /* busy is 0 here: a running call holds a reference */
    PyObject_Free(o);
}

static int open_or_raise(TextureObject *o) {
    if (o->t) return 1;
    PyErr_SetString(PyExc_ValueError, "vxt: the texture is closed");
    return 0;
}

static PyObject *texture_close(TextureObject *o, PyObject *unused) {
    (void)unused;
    if (o->busy) {
        PyErr_SetString(PyExc_RuntimeError, "vxt: close() while another thread is tracing this texture");
        return NULL;
    }
    vxt_texture_free(o->t);
    o->t = NULL;
    Py_RETURN_NONE;
}

static PyObject *texture_closed(TextureObject *o, void *unused) {
    (void)unused;
    return PyBool_FromLong(o->t == NULL);
}

/* An (n, 3) float64 C-contiguous copy or view of `obj`, every value finite;
 * NULL with a ValueError/TypeError naming `name` otherwise. */
static PyArrayObject *rays_arg(PyObject *obj, const char *name, npy_intp want_n) {
    PyArrayObject *a = (PyArrayObject *)PyArray_FROMANY(obj, NPY_DOUBLE, 0, 0, NPY_ARRAY_IN_ARRAY);
    if (!a) {
        PyObject *type, *value, *tb;
        PyErr_Fetch(&type, &value, &tb);
        PyErr_Format(PyExc_TypeError, "vxt: %s must be an (N, 3) array of real numbers (%S)", name,
                     value ? value : Py_None);
        Py_XDECREF(type);
        Py_XDECREF(value);
        Py_XDECREF(tb);
        return NULL;
    }
    if (PyArray_NDIM(a) == 1 && PyArray_DIM(a, 0) == 3) { /* one ray: a (3,) array reads as (1, 3) */
        npy_intp dims[2] = {1, 3};
        PyArray_Dims shape = {dims, 2};
        PyArrayObject *r = (PyArrayObject *)PyArray_Newshape(a, &shape, NPY_CORDER);
        Py_DECREF(a);
        if (!r) return NULL;
        a = r;
    }
    if (PyArray_NDIM(a) != 2 || PyArray_DIM(a, 1) != 3) {
        PyErr_Format(PyExc_ValueError, "vxt: %s must have shape (N, 3), not %d dimension(s) of %zd", name,
                     PyArray_NDIM(a), (Py_ssize_t)PyArray_DIM(a, PyArray_NDIM(a) - 1));
        Py_DECREF(a);
        return NULL;
    }
    if (want_n >= 0 && PyArray_DIM(a, 0) != want_n) {
        PyErr_Format(PyExc_ValueError, "vxt: %s has %zd rows, the first array %zd", name,
                     (Py_ssize_t)PyArray_DIM(a, 0), (Py_ssize_t)want_n);
        Py_DECREF(a);
        return NULL;
    }
    const double *p = PyArray_DATA(a);
    npy_intp n = PyArray_DIM(a, 0);
    for (npy_intp i = 0; i < 3 * n; i++)
        if (!isfinite(p[i])) {
            PyErr_Format(PyExc_ValueError, "vxt: %s[%zd, %d] is %s: rays must be finite", name,
                         (Py_ssize_t)(i / 3), (int)(i % 3), isnan(p[i]) ? "nan" : "infinite");
            Py_DECREF(a);
            return NULL;
        }
    return a;
}

/* The two (n, 3) arrays of a trace; 0 with an exception set on failure. */
static int ray_pair(PyObject *oa, PyObject *ob, const char *na, const char *nb, PyArrayObject **a,
                    PyArrayObject **b) {
    *a = rays_arg(oa, na, -1);
    if (!*a) return 0;
    *b = rays_arg(ob, nb, PyArray_DIM(*a, 0));
    if (!*b) {
        Py_DECREF(*a);
        return 0;
    }
    return 1;
}

static PyArrayObject *vector(npy_intp n) {
    return (PyArrayObject *)PyArray_SimpleNew(1, &n, NPY_DOUBLE);
}

typedef void (*batch_fn)(const vxt_texture *, size_t, const double *, const double *, double *, double *);

/* tau (and transmittance) of n rays or segments through a batch entry point. */
static PyObject *batch(TextureObject *o, PyObject *args, PyObject *kw, batch_fn fn, const char *na,
                       const char *nb) {
    static char *names[2][3] = {{"origins", "dirs", "transmittance"}, {"a", "b", "transmittance"}};
    PyObject *oa, *ob;
    int want_t = 0;
    char **kwl = names[fn == vxt_trace_batch ? 0 : 1];
    char *kwlist[] = {kwl[0], kwl[1], kwl[2], NULL};
    if (!PyArg_ParseTupleAndKeywords(args, kw, "OO|p", kwlist, &oa, &ob, &want_t)) return NULL;
    if (!open_or_raise(o)) return NULL;
    PyArrayObject *a, *b;
    if (!ray_pair(oa, ob, na, nb, &a, &b)) return NULL;
    npy_intp n = PyArray_DIM(a, 0);
    PyArrayObject *tau = vector(n), *T = want_t ? vector(n) : NULL;
    if (!tau || (want_t && !T)) {
        Py_DECREF(a);
        Py_DECREF(b);
        Py_XDECREF(tau);
        Py_XDECREF(T);
        return NULL;
    }
    o->busy++;
    Py_INCREF(o);
    PyThreadState *ts = PyEval_SaveThread();
    fn(o->t, (size_t)n, PyArray_DATA(a), PyArray_DATA(b), PyArray_DATA(tau), T ? PyArray_DATA(T) : NULL);
    PyEval_RestoreThread(ts);
    o->busy--;
    Py_DECREF(o);
    Py_DECREF(a);
    Py_DECREF(b);
    if (!T) return (PyObject *)tau;
    return Py_BuildValue("(NN)", tau, T);
}

static PyObject *texture_trace(TextureObject *o, PyObject *args, PyObject *kw) {
    return batch(o, args, kw, vxt_trace_batch, "origins", "dirs");
}

static PyObject *texture_trace_segment(TextureObject *o, PyObject *args, PyObject *kw) {
    return batch(o, args, kw, vxt_trace_segment_batch, "a", "b");
}

/* Every field of vxt_hit for n rays, one vxt_trace (or vxt_trace_segment) each. */
enum { H_TAU, H_T, H_TIN, H_TOUT, H_U, H_V, H_ALPHA, H_BETA, H_CHORD, H_LEVEL, H_DOUBLES };
static const char *hit_names[H_DOUBLES] = {"tau", "transmittance", "t_in", "t_out",     "u",
                                           "v",   "alpha",         "beta", "tau_chord", "level"};

static void hits_run(const vxt_texture *t, int segments, size_t n, const double *a, const double *b,
                     double **col, int *face, unsigned *flags, double *rad) {
    for (size_t i = 0; i < n; i++) {
        vxt_hit h = {.struct_size = sizeof h};
        if (segments)
            vxt_trace_segment(t, a + 3 * i, b + 3 * i, &h);
        else
            vxt_trace(t, a + 3 * i, b + 3 * i, &h);
        double v[H_DOUBLES] = {h.tau, h.transmittance, h.t_in, h.t_out,     h.u,
                               h.v,   h.alpha,         h.beta, h.tau_chord, h.level};
        for (int c = 0; c < H_DOUBLES; c++)
            col[c][i] = v[c];
        face[i] = h.face;
        flags[i] = h.flags;
        memcpy(rad + 3 * i, h.radiance, sizeof h.radiance);
    }
}

static PyObject *texture_hits(TextureObject *o, PyObject *args, PyObject *kw) {
    static char *kwlist[] = {"a", "b", "segments", NULL};
    PyObject *oa, *ob;
    int segments = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "OO|p", kwlist, &oa, &ob, &segments)) return NULL;
    if (!open_or_raise(o)) return NULL;
    PyArrayObject *a, *b;
    if (!ray_pair(oa, ob, segments ? "a" : "origins", segments ? "b" : "dirs", &a, &b)) return NULL;
    npy_intp n = PyArray_DIM(a, 0), n3[2] = {n, 3};
    PyObject *out = PyDict_New();
    PyArrayObject *cols[H_DOUBLES], *face = (PyArrayObject *)PyArray_SimpleNew(1, &n, NPY_INT32),
                                    *flags = (PyArrayObject *)PyArray_SimpleNew(1, &n, NPY_UINT32),
                                    *rad = (PyArrayObject *)PyArray_SimpleNew(2, n3, NPY_DOUBLE);
    int ok = out && face && flags && rad;
    for (int c = 0; c < H_DOUBLES; c++)
        ok = (cols[c] = vector(n)) != NULL && ok;
    double *col[H_DOUBLES];
    for (int c = 0; ok && c < H_DOUBLES; c++)
        col[c] = PyArray_DATA(cols[c]);
    if (ok) {
        o->busy++;
        Py_INCREF(o);
        PyThreadState *ts = PyEval_SaveThread();
        hits_run(o->t, segments, (size_t)n, PyArray_DATA(a), PyArray_DATA(b), col, PyArray_DATA(face),
                 PyArray_DATA(flags), PyArray_DATA(rad));
        PyEval_RestoreThread(ts);
        o->busy--;
        Py_DECREF(o);
    }
    for (int c = 0; c < H_DOUBLES; c++)
        if (cols[c] && (!ok || PyDict_SetItemString(out, hit_names[c], (PyObject *)cols[c]))) ok = 0;
    ok = ok && !PyDict_SetItemString(out, "face", (PyObject *)face) &&
         !PyDict_SetItemString(out, "flags", (PyObject *)flags) &&
         !PyDict_SetItemString(out, "radiance", (PyObject *)rad);
    for (int c = 0; c < H_DOUBLES; c++)
        Py_XDECREF(cols[c]);
    Py_XDECREF(face);
    Py_XDECREF(flags);
    Py_XDECREF(rad);
    Py_DECREF(a);
    Py_DECREF(b);
    if (!ok) {
        Py_XDECREF(out);
        return PyErr_Occurred() ? NULL : PyErr_NoMemory();
    }
    return out;
}

/* ---- facts ----------------------------------------------------------------- */
static PyObject *tuple3(const double v[3]) {
    return Py_BuildValue("(ddd)", v[0], v[1], v[2]);
}

static PyObject *matrix12(const double m[12]) {
    PyObject *t = PyTuple_New(12);
    for (int i = 0; t && i < 12; i++)
        PyTuple_SET_ITEM(t, i, PyFloat_FromDouble(m[i]));
    return t;
}

static PyObject *faces_list(const vxt_info *in) {
    PyObject *l = PyList_New(6);
    for (int f = 0; l && f < 6; f++) {
        const vxt_face_info *F = &in->faces[f];
        PyObject *d = Py_BuildValue("{s:N,s:N,s:N,s:N,s:(dd),s:(II),s:K}", "S", tuple3(F->S), "Up",
                                    tuple3(F->Up), "N", tuple3(F->N), "origin", tuple3(F->origin), "extent",
                                    F->extent[0], F->extent[1], "grid", F->grid[0], F->grid[1],
                                    "values_per_sample", (unsigned long long)in->values_per_sample[f]);
        if (!d) {
            Py_DECREF(l);
            return NULL;
        }
        PyList_SET_ITEM(l, f, d);
    }
    return l;
}

static PyObject *meta_dict(const vxt_texture *t) {
    PyObject *m = PyDict_New();
    for (size_t i = 0; m && i < vxt_texture_meta_count(t); i++) {
        const char *k, *v;
        vxt_texture_meta_at(t, i, &k, &v);
        /* not PyDict_SetItemString, which interns each key: with a file's keys
         * that cost 4.7 bytes of RSS a call here (Python 3.11), this none */
        PyObject *key = PyUnicode_DecodeUTF8(k, (Py_ssize_t)strlen(k), "replace");
        PyObject *s = PyUnicode_DecodeUTF8(v, (Py_ssize_t)strlen(v), "replace");
        int bad = !key || !s || PyDict_SetItem(m, key, s);
        Py_XDECREF(key);
        Py_XDECREF(s);
        if (bad) {
            Py_DECREF(m);
            return NULL;
        }
    }
    return m;
}

static PyObject *texture_info(TextureObject *o, PyObject *unused) {
    (void)unused;
    if (!open_or_raise(o)) return NULL;
    vxt_info in = {.struct_size = sizeof in};
    vxt_texture_info(o->t, &in);
    return Py_BuildValue(
        "{s:(ii),s:s,s:s,s:s,s:i,s:(II),s:N,s:N,s:K,s:K,s:K,s:d,s:s,s:i,s:i,s:i,s:i,s:i,"
        "s:N,s:N,s:N,s:N,s:N,s:N,s:N,s:d,s:s,s:d,s:d,s:i,s:d,s:s,s:N}",
        "format_version", in.format_major, in.format_minor, "param", vxt_param_name(in.param), "interp",
        vxt_interp_name(in.interp), "sample_type", in.type == VXT_SAMPLE_F16 ? "float16" : "float32",
        "levels", in.level_count, "angles", in.angles[0], in.angles[1], "box_min", tuple3(in.box_min),
        "box_max", tuple3(in.box_max), "value_count", (unsigned long long)in.value_count,
        "all_levels_value_count", (unsigned long long)in.all_levels_value_count, "decoded_bytes",
        (unsigned long long)in.decoded_bytes, "max_error", in.max_error, "error_metric",
        vxt_error_metric_name(in.error_metric), "lines_once", in.lines_once, "has_transform",
        in.has_transform, "profiles", in.profiles, "radiance", in.radiance, "half_tables", in.half_tables,
        "faces", faces_list(&in), "meta", meta_dict(o->t), "object_to_world", matrix12(in.object_to_world),
        "world_to_object", matrix12(in.world_to_object), "light_dir", tuple3(in.light_dir), "light_color",
        tuple3(in.light_color), "albedo", tuple3(in.albedo), "phase_g", in.phase_g, "resident",
        vxt_resident_name(in.resident), "resident_max_dtau", in.resident_max_dtau, "resident_max_dt",
        in.resident_max_dt, "emission", in.emission, "emission_scale", in.emission_scale, "emission_name",
        in.emission_name, "emission_color", tuple3(in.emission_color));
}

static PyObject *texture_chunk_count(TextureObject *o, PyObject *unused) {
    (void)unused;
    if (!open_or_raise(o)) return NULL;
    return PyLong_FromSize_t(vxt_texture_chunk_count(o->t));
}

/* Read and check chunk i (a lazily opened texture); None if good, else the message. */
static PyObject *texture_check_chunk(TextureObject *o, PyObject *arg) {
    if (!open_or_raise(o)) return NULL;
    Py_ssize_t i = PyNumber_AsSsize_t(arg, PyExc_OverflowError);
    if (i == -1 && PyErr_Occurred()) return NULL;
    if (i < 0 || (size_t)i >= vxt_texture_chunk_count(o->t)) {
        PyErr_Format(PyExc_IndexError, "vxt: chunk %zd out of range (the file has %zu)", i,
                     vxt_texture_chunk_count(o->t));
        return NULL;
    }
    vxt_diag d = {0};
    vxt_result r;
    o->busy++;
    PyThreadState *ts = PyEval_SaveThread();
    r = vxt_texture_check_chunk(o->t, (size_t)i, &d);
    PyEval_RestoreThread(ts);
    o->busy--;
    if (r == VXT_OK) Py_RETURN_NONE;
    return PyUnicode_FromString(d.message[0] ? d.message : vxt_strerror(r));
}

static PyObject *texture_write(TextureObject *o, PyObject *args) {
    const char *path;
    if (!PyArg_ParseTuple(args, "s", &path) || !open_or_raise(o)) return NULL;
    vxt_diag d = {0};
    vxt_result r;
    o->busy++;
    PyThreadState *ts = PyEval_SaveThread();
    r = vxt_write_file(o->t, path, &d);
    PyEval_RestoreThread(ts);
    o->busy--;
    if (r != VXT_OK) return raise_vxt(r, &d, path);
    Py_RETURN_NONE;
}

static PyObject *layout_dict(const vxt_export_layout *L) {
    PyObject *pairs = PyList_New(L->layers), *grid = PyList_New(6), *scale = PyList_New(6);
    for (uint32_t p = 0; pairs && p < L->layers; p++)
        PyList_SET_ITEM(pairs, p, Py_BuildValue("(ii)", L->layer_faces[p][0], L->layer_faces[p][1]));
    for (int f = 0; grid && scale && f < 6; f++) {
        PyList_SET_ITEM(grid, f, Py_BuildValue("(II)", L->grid[f][0], L->grid[f][1]));
        PyList_SET_ITEM(scale, f, Py_BuildValue("(dd)", L->pos_scale[f][0], L->pos_scale[f][1]));
    }
    return Py_BuildValue("{s:i,s:s,s:s,s:I,s:I,s:I,s:N,s:N,s:N,s:d,s:(II)}", "level", L->level, "param",
                         vxt_param_name(L->param), "interp", vxt_interp_name(L->interp), "width", L->width,
                         "height", L->height, "layers", L->layers, "layer_faces", pairs, "grid", grid,
                         "pos_scale", scale, "pos_bias", L->pos_bias, "angles", L->angles[0], L->angles[1]);
}

/* (tables, layout): level `level`'s export as a (layers, height, width) array. */
static PyObject *texture_export(TextureObject *o, PyObject *args, PyObject *kw) {
    static char *kwlist[] = {"level", "half", NULL};
    int level = 0, half = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|ip", kwlist, &level, &half) || !open_or_raise(o))
        return NULL;
    vxt_export_layout L = {.struct_size = sizeof L};
    vxt_diag d = {0};
    vxt_result r = vxt_export_layout_of(o->t, level, &L, &d);
    if (r != VXT_OK) return raise_vxt(r, &d, "export");
    npy_intp dims[3] = {L.layers, L.height, L.width};
    PyArrayObject *a = (PyArrayObject *)PyArray_SimpleNew(3, dims, half ? NPY_FLOAT16 : NPY_FLOAT32);
    if (!a) return NULL;
    vxt_sample_type ty = half ? VXT_SAMPLE_F16 : VXT_SAMPLE_F32;
    o->busy++;
    PyThreadState *ts = PyEval_SaveThread();
    r = vxt_export_tables(o->t, level, ty, PyArray_DATA(a), PyArray_NBYTES(a), &d);
    PyEval_RestoreThread(ts);
    o->busy--;
    if (r != VXT_OK) {
        Py_DECREF(a);
        return raise_vxt(r, &d, "export");
    }
    return Py_BuildValue("(NN)", a, layout_dict(&L));
}

typedef vxt_result (*export_fn)(const vxt_texture *, vxt_sample_type, void *, size_t, vxt_diag *);

/* (tables, layout): radiance or emission tables as a (layers, height, width, 2)
 * array, [..., 0] toward the pair's face f, [..., 1] toward g (level 0's layout). */
static PyObject *export_pairs(TextureObject *o, PyObject *args, PyObject *kw, export_fn fn,
                              const char *what) {
    static char *kwlist[] = {"half", NULL};
    int half = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|p", kwlist, &half) || !open_or_raise(o)) return NULL;
    vxt_export_layout L = {.struct_size = sizeof L};
    vxt_diag d = {0};
    vxt_result r = vxt_export_layout_of(o->t, 0, &L, &d);
    if (r != VXT_OK) return raise_vxt(r, &d, what);
    npy_intp dims[4] = {L.layers, L.height, L.width, 2};
    PyArrayObject *a = (PyArrayObject *)PyArray_SimpleNew(4, dims, half ? NPY_FLOAT16 : NPY_FLOAT32);
    if (!a) return NULL;
    o->busy++;
    PyThreadState *ts = PyEval_SaveThread();
    r = fn(o->t, half ? VXT_SAMPLE_F16 : VXT_SAMPLE_F32, PyArray_DATA(a), PyArray_NBYTES(a), &d);
    PyEval_RestoreThread(ts);
    o->busy--;
    if (r != VXT_OK) {
        Py_DECREF(a);
        return raise_vxt(r, &d, what);
    }
    return Py_BuildValue("(NN)", a, layout_dict(&L));
}

static PyObject *texture_export_radiance(TextureObject *o, PyObject *args, PyObject *kw) {
    return export_pairs(o, args, kw, vxt_export_radiance, "export_radiance");
}

static PyObject *texture_export_emission(TextureObject *o, PyObject *args, PyObject *kw) {
    return export_pairs(o, args, kw, vxt_export_emission, "export_emission");
}

static PyObject *texture_enter(PyObject *o, PyObject *unused) {
    (void)unused;
    if (!open_or_raise((TextureObject *)o)) return NULL;
    Py_INCREF(o);
    return o;
}

static PyObject *texture_exit(TextureObject *o, PyObject *args) {
    (void)args;
    return texture_close(o, NULL);
}

static PyMethodDef texture_methods[] = {
    {"trace", (PyCFunction)(void (*)(void))texture_trace, METH_VARARGS | METH_KEYWORDS,
     "trace(origins, dirs, transmittance=False): tau of (N, 3) rays; with transmittance, (tau, T)"},
    {"trace_segment", (PyCFunction)(void (*)(void))texture_trace_segment, METH_VARARGS | METH_KEYWORDS,
     "trace_segment(a, b, transmittance=False): tau between (N, 3) points a and b"},
    {"hits", (PyCFunction)(void (*)(void))texture_hits, METH_VARARGS | METH_KEYWORDS,
     "hits(a, b, segments=False): every vxt_hit field, one array each"},
    {"info", (PyCFunction)texture_info, METH_NOARGS, "info(): the file's facts as a dict"},
    {"chunk_count", (PyCFunction)texture_chunk_count, METH_NOARGS, "chunk_count(): chunks of the file"},
    {"check_chunk", (PyCFunction)texture_check_chunk, METH_O, "check_chunk(i): None, or what is wrong"},
    {"write", (PyCFunction)texture_write, METH_VARARGS, "write(path): write the file atomically"},
    {"export", (PyCFunction)(void (*)(void))texture_export, METH_VARARGS | METH_KEYWORDS,
     "export(level=0, half=False): (tables, layout)"},
    {"export_radiance", (PyCFunction)(void (*)(void))texture_export_radiance, METH_VARARGS | METH_KEYWORDS,
     "export_radiance(half=False): (radiance, layout), (layers, height, width, 2): toward f, toward g"},
    {"export_emission", (PyCFunction)(void (*)(void))texture_export_emission, METH_VARARGS | METH_KEYWORDS,
     "export_emission(half=False): (emission, layout), as export_radiance: the light emitted toward f, "
     "toward g"},
    {"close", (PyCFunction)texture_close, METH_NOARGS, "close(): free the tables now"},
    {"__enter__", (PyCFunction)texture_enter, METH_NOARGS, NULL},
    {"__exit__", (PyCFunction)texture_exit, METH_VARARGS, NULL},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef texture_getset[] = {{"closed", (getter)texture_closed, NULL, "True after close()", NULL},
                                       {NULL, NULL, NULL, NULL, NULL}};

static PyTypeObject TextureType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "vxt._vxt.Texture",
    .tp_basicsize = sizeof(TextureObject),
    .tp_dealloc = (destructor)texture_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "A volumetric texture (vxt.open, vxt.bake).",
    .tp_methods = texture_methods,
    .tp_getset = texture_getset,
};

/* ---- module functions ------------------------------------------------------ */
static PyObject *mod_open(PyObject *self, PyObject *args, PyObject *kw) {
    (void)self;
    static char *kwlist[] = {"path", "lazy", "cache_bytes", "resident", NULL};
    const char *path, *resident = "f32";
    int lazy = 0;
    unsigned long long cache = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "s|pKs", kwlist, &path, &lazy, &cache, &resident)) return NULL;
    vxt_open_options opt;
    vxt_open_options_init(&opt);
    opt.lazy = lazy;
    opt.resident = -1;
    for (int f = VXT_RESIDENT_F32; f <= VXT_RESIDENT_Q8; f++)
        if (!strcmp(resident, vxt_resident_name((vxt_resident)f))) opt.resident = f;
    if (opt.resident < 0)
        return PyErr_Format(PyExc_ValueError, "resident: '%s' is not 'f32', 'f16' or 'q8'", resident);
    if (cache) opt.cache_bytes = cache;
    vxt_texture *t = NULL;
    vxt_diag d = {0};
    vxt_result r;
    PyThreadState *ts = PyEval_SaveThread();
    r = vxt_open_file(path, &opt, &t, &d);
    PyEval_RestoreThread(ts);
    if (r != VXT_OK) return raise_vxt(r, &d, path);
    return texture_new(t);
}

/* Bake options from the keywords the Python side passes (all present). */
static int bake_options(PyObject *o, vxt_bake_options *opt) {
    const char *param, *interp;
    if (!PyArg_ParseTuple(o, "iidiiss", &opt->cells, &opt->angles, &opt->max_error, &opt->levels,
                          &opt->threads, &param, &interp))
        return 0;
    if (vxt_param_from_name(param, &opt->param) || vxt_interp_from_name(interp, &opt->interp)) {
        PyErr_Format(PyExc_ValueError,
                     "vxt: param %s / interp %s: unknown (pairs, hemioct, paper; cubic, bilinear)", param,
                     interp);
        return 0;
    }
    return 1;
}

static PyObject *bake_source(const vxt_source *src, const vxt_bake_options *opt) {
    vxt_texture *t = NULL;
    vxt_diag d = {0};
    vxt_result r;
    PyThreadState *ts = PyEval_SaveThread();
    r = vxt_bake(src, opt, &t, &d);
    PyEval_RestoreThread(ts);
    if (r != VXT_OK) return raise_vxt(r, &d, "bake");
    return texture_new(t);
}

/* _bake_volume(density float32 (nz, ny, nx) C-contiguous, spacing, origin, scale, options). */
static PyObject *mod_bake_volume(PyObject *self, PyObject *args) {
    (void)self;
    PyArrayObject *a;
    double sp[3], org[3], scale;
    PyObject *opts;
    if (!PyArg_ParseTuple(args, "O!(ddd)(ddd)dO!", &PyArray_Type, &a, &sp[0], &sp[1], &sp[2], &org[0],
                          &org[1], &org[2], &scale, &PyTuple_Type, &opts))
        return NULL;
    if (PyArray_NDIM(a) != 3 || PyArray_TYPE(a) != NPY_FLOAT32 || !PyArray_IS_C_CONTIGUOUS(a)) {
        PyErr_SetString(PyExc_ValueError,
                        "vxt: _bake_volume needs a C-contiguous float32 (nz, ny, nx) array");
        return NULL;
    }
    vxt_bake_options opt;
    vxt_bake_options_init(&opt);
    if (!bake_options(opts, &opt)) return NULL;
    uint32_t dims[3] = {(uint32_t)PyArray_DIM(a, 2), (uint32_t)PyArray_DIM(a, 1),
                        (uint32_t)PyArray_DIM(a, 0)};
    vxt_volume_options vo;
    vxt_volume_options_init(&vo);
    vo.scale = scale;
    vxt_volume *v = NULL;
    vxt_diag d = {0};
    vxt_result r = vxt_volume_create(dims, VXT_VOXEL_F32, 0, PyArray_DATA(a), (size_t)PyArray_NBYTES(a), sp,
                                     org, &vo, &v, &d);
    if (r != VXT_OK) return raise_vxt(r, &d, "density");
    vxt_source src;
    vxt_source_from_volume(v, &src);
    PyObject *t = bake_source(&src, &opt);
    vxt_volume_free(v);
    return t;
}

static int ends_with(const char *s, const char *suffix) {
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && !strcmp(s + n - m, suffix);
}

/* _bake_file(path, grid or None, scale, options): a NRRD (.nhdr, .nrrd) or OpenVDB file. */
static PyObject *mod_bake_file(PyObject *self, PyObject *args) {
    (void)self;
    const char *path, *grid;
    double scale;
    PyObject *opts;
    if (!PyArg_ParseTuple(args, "szdO!", &path, &grid, &scale, &PyTuple_Type, &opts)) return NULL;
    vxt_bake_options opt;
    vxt_bake_options_init(&opt);
    if (!bake_options(opts, &opt)) return NULL;
    vxt_volume_options vo;
    vxt_volume_options_init(&vo);
    vo.scale = scale;
    vxt_volume *v = NULL;
    vxt_diag d = {0};
    vxt_result r;
    PyThreadState *ts = PyEval_SaveThread();
    if (ends_with(path, ".vdb"))
        r = vxt_volume_load_vdb(path, grid, &vo, &v, &d);
    else
        r = vxt_volume_load_nrrd(path, &vo, &v, &d);
    PyEval_RestoreThread(ts);
    if (r != VXT_OK) return raise_vxt(r, &d, path);
    vxt_source src;
    vxt_source_from_volume(v, &src);
    PyObject *t = bake_source(&src, &opt);
    vxt_volume_free(v);
    return t;
}

/* _bake_scene(text, name, options): a scene in the format of docs/scene.md. */
static PyObject *mod_bake_scene(PyObject *self, PyObject *args) {
    (void)self;
    const char *text, *name;
    Py_ssize_t len;
    PyObject *opts;
    if (!PyArg_ParseTuple(args, "s#sO!", &text, &len, &name, &PyTuple_Type, &opts)) return NULL;
    vxt_bake_options opt;
    vxt_bake_options_init(&opt);
    if (!bake_options(opts, &opt)) return NULL;
    vxt_scene *sc = NULL;
    vxt_diag d = {0};
    vxt_result r = vxt_scene_create(NULL, &sc);
    if (r == VXT_OK) r = vxt_scene_parse(sc, text, (size_t)len, name, &d);
    if (r != VXT_OK) {
        vxt_scene_free(sc);
        return raise_vxt(r, &d, name);
    }
    vxt_source src;
    vxt_source_from_scene(sc, &src);
    PyObject *t = bake_source(&src, &opt);
    vxt_scene_free(sc);
    return t;
}

/* _scene_tau(text, name, origins, dirs): the scene's exact tau along each ray
 * (s >= 0), the reference the tests measure lookups against. */
static PyObject *mod_scene_tau(PyObject *self, PyObject *args) {
    (void)self;
    const char *text, *name;
    Py_ssize_t len;
    PyObject *oa, *ob;
    if (!PyArg_ParseTuple(args, "s#sOO", &text, &len, &name, &oa, &ob)) return NULL;
    PyArrayObject *a, *b;
    if (!ray_pair(oa, ob, "origins", "dirs", &a, &b)) return NULL;
    vxt_scene *sc = NULL;
    vxt_diag d = {0};
    vxt_result r = vxt_scene_create(NULL, &sc);
    if (r == VXT_OK) r = vxt_scene_parse(sc, text, (size_t)len, name, &d);
    npy_intp n = PyArray_DIM(a, 0);
    PyArrayObject *tau = r == VXT_OK ? vector(n) : NULL;
    if (tau) {
        const double *o = PyArray_DATA(a), *dir = PyArray_DATA(b);
        double *out = PyArray_DATA(tau);
        PyThreadState *ts = PyEval_SaveThread();
        for (npy_intp i = 0; i < n; i++) {
            const double *v = dir + 3 * i;
            double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), u[3] = {v[0] / l, v[1] / l, v[2] / l};
            out[i] = l > 0 ? vxt_scene_integrate(sc, o + 3 * i, u, 0, INFINITY) : 0;
        }
        PyEval_RestoreThread(ts);
    }
    vxt_scene_free(sc);
    Py_DECREF(a);
    Py_DECREF(b);
    if (r != VXT_OK) return raise_vxt(r, &d, name);
    return (PyObject *)tau;
}

static PyObject *mod_version(PyObject *self, PyObject *unused) {
    (void)self;
    (void)unused;
    int ma, mi, pa, fma, fmi;
    const char *s = vxt_version(&ma, &mi, &pa, &fma, &fmi);
    return Py_BuildValue("(s(iii)(ii))", s, ma, mi, pa, fma, fmi);
}

static PyMethodDef module_methods[] = {
    {"open", (PyCFunction)(void (*)(void))mod_open, METH_VARARGS | METH_KEYWORDS,
     "open(path, lazy=False, cache_bytes=0, resident='f32'): read a .vxt file, checking every byte"},
    {"_bake_volume", mod_bake_volume, METH_VARARGS, NULL},
    {"_bake_scene", mod_bake_scene, METH_VARARGS, NULL},
    {"_bake_file", mod_bake_file, METH_VARARGS, NULL},
    {"_scene_tau", mod_scene_tau, METH_VARARGS, NULL},
    {"version", mod_version, METH_NOARGS,
     "version(): (library version, (major, minor, patch), (format major, minor))"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_vxt", "libvxt's C API for Python", -1, module_methods, NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__vxt(void); /* the one symbol the module exports */
PyMODINIT_FUNC PyInit__vxt(void) {
    import_array();
    if (PyType_Ready(&TextureType) < 0) return NULL;
    PyObject *m = PyModule_Create(&module);
    if (!m) return NULL;
    VxtError = PyErr_NewExceptionWithDoc("vxt.VxtError", "An error libvxt reported: args (message, code).",
                                         PyExc_RuntimeError, NULL);
    Py_INCREF(&TextureType);
    if (!VxtError || PyModule_AddObject(m, "VxtError", VxtError) ||
        PyModule_AddObject(m, "Texture", (PyObject *)&TextureType)) {
        Py_DECREF(m);
        return NULL;
    }
    Py_INCREF(VxtError);
    return m;
}
