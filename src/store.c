/* The reader state a texture carries (store.h), and the one way a lookup or a
 * sample reaches table values, whatever holds them: resident tables, a stream
 * still arriving, or a lazy chunk cache. */
#include "store.h"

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

const float *vxt__cell(const vxt_texture *t, int l, int f, uint32_t j, uint32_t k) {
    const struct vxt__store *s = t->store;
    if (s && s->lazy) return vxt__lazy_cell(t, l, f, j, k);
    if (s && s->ready && !atomic_load_explicit(&s->ready[vxt__chunk_of(t, l, f, j, k)], memory_order_acquire))
        return NULL; /* not arrived yet */
    const vxt__level *L = &t->lv[l];
    if (!L->tab[f]) return NULL; /* held as binary16: its readers read lv[].half */
    return L->tab[f] + ((size_t)k * L->grid[f][0] + j) * L->per_cell[f];
}

void vxt__cells_lock(const vxt_texture *t) {
    if (vxt__lazy_of(t)) vxt__lazy_lock(t);
}

void vxt__cells_unlock(const vxt_texture *t) {
    if (vxt__lazy_of(t)) vxt__lazy_unlock(t);
}
