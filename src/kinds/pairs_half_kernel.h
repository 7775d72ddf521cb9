/* The face-pair kernel over tables held as binary16, instantiated by
 * pairs_half.c once per way of widening them (as libdeflate instantiates its
 * templates per instruction set).  Define before including:
 *   HALF_FN    the function's name
 *   HALF_ATTR  its attributes (a target, or nothing)
 *   HALF_LOAD4 an inline function: four binary16 values at p as a v4f
 * Both instantiations widen exactly, so they answer bit for bit alike. */

/* Catmull-Rom with four taps on every axis: as the float32 kernel, 16 entry
 * nodes' 4 x 4 exit blocks, fixed trip counts; otherwise (quadrilinear, grids
 * of fewer than 4 nodes, coarse levels) every tap of nonzero weight. */
HALF_ATTR static float HALF_FN(const vxt__level *L, const vxt__entry *e, const vxt__axis ax[4]) {
    int f = e->f, g = e->g;
    size_t per = L->per_cell[f], row = L->grid[g][0], J = L->grid[f][0];
    const uint16_t *tab = L->half[f] + L->exit_off[f][g] + ax[3].i0 * row + ax[2].i0;
    tab += (ax[1].i0 * J + ax[0].i0) * per;
    v4f ju = {ax[2].w[0], ax[2].w[1], ax[2].w[2], ax[2].w[3]}, acc = {0, 0, 0, 0};
    if (ax[0].n == 4 && ax[1].n == 4 && ax[2].n == 4 && ax[3].n == 4) {
        v4f wx[4];
        for (int y = 0; y < 4; y++)
            wx[y] = ju * ax[3].w[y];
        const v4f wa = {ax[0].w[0], ax[0].w[1], ax[0].w[2], ax[0].w[3]};
        for (int b = 0; b < 4; b++) {
            const v4f wab = wa * ax[1].w[b]; /* w_b w_a, as the float32 kernel forms them */
            for (int a = 0; a < 4; a++) {
                const uint16_t *r = tab + ((size_t)b * J + a) * per;
                v4f s = HALF_LOAD4(r) * wx[0] + HALF_LOAD4(r + row) * wx[1] +
                        HALF_LOAD4(r + 2 * row) * wx[2] + HALF_LOAD4(r + 3 * row) * wx[3];
                acc += s * wab[a];
            }
        }
        return (acc[0] + acc[1]) + (acc[2] + acc[3]);
    }
    float sum = 0;
    for (int b = 0; b < ax[1].n; b++)
        for (int a = 0; a < ax[0].n; a++) {
            float w = ax[1].w[b] * ax[0].w[a];
            if (w == 0) continue; /* the border kernels' zero taps */
            const uint16_t *r = tab + ((size_t)b * J + a) * per;
            float s = 0;
            for (int y = 0; y < ax[3].n; y++, r += row) {
                if (ax[2].n == 4) {
                    v4f v = HALF_LOAD4(r) * ju;
                    s += ax[3].w[y] * ((v[0] + v[1]) + (v[2] + v[3]));
                    continue;
                }
                float rs = 0;
                for (int x = 0; x < ax[2].n; x++)
                    rs += ax[2].w[x] * vxt__half_widen(r[x]);
                s += ax[3].w[y] * rs;
            }
            sum += w * s;
        }
    return sum;
}
