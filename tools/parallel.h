/* Work split over threads for the tool's renders (parallel.c). */
#ifndef VXT_TOOL_PARALLEL_H
#define VXT_TOOL_PARALLEL_H

#include <stddef.h>

/* fn(ctx, begin, end) over [0, n) in chunks of `chunk`, on `threads` threads
 * (the caller's among them; 0: every core online).  A chunk's answers depend
 * on its items alone, never on which thread ran it, so the output is the same
 * for any thread count. */
void tool_parallel(int threads, size_t n, size_t chunk, void (*fn)(void *ctx, size_t begin, size_t end),
                   void *ctx);
/* The cores online, 1 ... 64. */
int tool_cores(void);

#endif
