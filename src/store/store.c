/* The reader state a texture carries (store.h), and the one way a lookup or a
 * sample reaches table values, whatever holds them: resident tables, a stream
 * still arriving, or a lazy chunk cache. */
#include "store.h"
#include "profile.h"

vxt_result vxt__store_attach(vxt_texture *t, size_t count, vxt_diag *diag) {
    vxt__store_free(t);
    struct vxt__store *s = vxt__calloc(t->ap, 1, sizeof *s);
    if (s) s->chunks = vxt__calloc(t->ap, count ? count : 1, sizeof *s->chunks);
    if (!s || !s->chunks) {
        vxt__free(t->ap, s);
        return vxt__fail(diag, VXT_ERR_NOMEM, "out of memory for the chunk index");
    }
    s->chunk_count = count;
    atomic_init(&s->partial, 0);
    atomic_init(&s->prof_done, 0);
    t->store = s;
    return VXT_OK;
}

vxt_result vxt__store_stream(vxt_texture *t, vxt_diag *diag) {
    struct vxt__store *s = t->store;
    size_t n = s->chunk_count;
    s->ready = vxt__calloc(t->ap, n ? n : 1, sizeof *s->ready);
    VXT__FAIL_IF(!s->ready, diag, VXT_ERR_NOMEM, "stream: out of memory");
    for (size_t i = 0; i < n; i++)
        atomic_init(&s->ready[i], 0);
    atomic_init(&s->partial, 1);
    return VXT_OK;
}

void vxt__store_free(vxt_texture *t) {
    struct vxt__store *s = t->store;
    if (!s) return;
    vxt__lazy_free(t);
    vxt__free(t->ap, (void *)s->ready);
    vxt__free(t->ap, s->chunks);
    vxt__free(t->ap, s->prof_chunks);
    vxt__free(t->ap, s);
    t->store = NULL;
}

int vxt__incomplete(const vxt_texture *t) {
    const struct vxt__store *s = t->store;
    return s && (s->lazy || (s->ready && atomic_load_explicit(&s->partial, memory_order_acquire)));
}

int vxt__cell_ref(const vxt_texture *t, int l, int f, uint32_t j, uint32_t k, vxt__cellref *out) {
    const struct vxt__store *s = t->store;
    const vxt__level *L = &t->lv[l];
    size_t at = ((size_t)k * L->grid[f][0] + j) * L->per_cell[f];
    out->f32 = NULL;
    out->f16 = NULL;
    out->q8 = NULL;
    if (s && s->lazy) return (out->f32 = vxt__lazy_cell(t, l, f, j, k)) != NULL;
    if (s && s->ready && !atomic_load_explicit(&s->ready[vxt__chunk_of(t, l, f, j, k)], memory_order_acquire))
        return 0; /* not arrived yet */
    if (L->tab[f])
        out->f32 = L->tab[f] + at;
    else if (L->half[f])
        out->f16 = L->half[f] + at;
    else if (L->q8[f]) {
        out->q8 = L;
        out->q8_face = f;
        out->q8_cell = (size_t)k * L->grid[f][0] + j;
    }
    return out->f32 || out->f16 || out->q8;
}

const vxt__profile *vxt__cell_profiles(const vxt_texture *t, int f, uint32_t j, uint32_t k) {
    if (vxt__lazy_of(t)) return vxt__lazy_profiles(t, f, j, k);
    const vxt__level *L = &t->lv[0];
    return t->prof[f] ? t->prof[f] + ((size_t)k * L->grid[f][0] + j) * L->per_cell[f] : NULL;
}

const float *vxt__cell(const vxt_texture *t, int l, int f, uint32_t j, uint32_t k) {
    vxt__cellref c;
    return vxt__cell_ref(t, l, f, j, k, &c) ? c.f32 : NULL; /* binary16, q8: NULL */
}

void vxt__cells_lock(const vxt_texture *t) {
    if (vxt__lazy_of(t)) vxt__lazy_lock(t);
}

void vxt__cells_unlock(const vxt_texture *t) {
    if (vxt__lazy_of(t)) vxt__lazy_unlock(t);
}

int vxt__profiles_ready(const vxt_texture *t) {
    if (!t->profiles) return 0;
    if (t->prof_lazy) return 1; /* fetched with their tiles */
    if (!t->prof_resident) return 0;
    return !t->store || !t->store->ready || atomic_load_explicit(&t->store->prof_done, memory_order_acquire);
}
