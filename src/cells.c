/* The one way a lookup or a sample reaches table values, whatever holds them:
 * resident tables, a stream still arriving, or a lazy chunk cache. */
#include "internal.h"

const float *vxt__cell(const vxt_texture *t, int l, int f, uint32_t j, uint32_t k) {
    if (t->lazy) return vxt__lazy_cell(t, l, f, j, k);
    if (t->ready && !atomic_load_explicit(&t->ready[vxt__chunk_of(t, l, f, j, k)], memory_order_acquire))
        return NULL; /* not arrived yet */
    const vxt__level *L = &t->lv[l];
    return L->tab[f] + ((size_t)k * L->grid[f][0] + j) * L->per_cell[f];
}

void vxt__cells_lock(const vxt_texture *t) {
    if (t->lazy) vxt__lazy_lock(t);
}

void vxt__cells_unlock(const vxt_texture *t) {
    if (t->lazy) vxt__lazy_unlock(t);
}
