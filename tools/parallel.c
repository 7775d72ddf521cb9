/* tool_parallel: chunks handed out in order under one lock; the threads are
 * the render's only shared state besides the read-only texture. */
#include "parallel.h"

#include <pthread.h>
#include <unistd.h>

#define MAX_THREADS 64

typedef struct job {
    void (*fn)(void *ctx, size_t begin, size_t end);
    void *ctx;
    size_t n, chunk, next;
    pthread_mutex_t mu;
} job;

static void *worker(void *arg) {
    job *J = arg;
    for (;;) {
        pthread_mutex_lock(&J->mu);
        size_t b = J->next;
        J->next = b < J->n ? b + J->chunk : b;
        pthread_mutex_unlock(&J->mu);
        if (b >= J->n) return NULL;
        J->fn(J->ctx, b, b + J->chunk < J->n ? b + J->chunk : J->n);
    }
}

int tool_cores(void) {
    long c = sysconf(_SC_NPROCESSORS_ONLN);
    return c < 1 ? 1 : c > MAX_THREADS ? MAX_THREADS : (int)c;
}

void tool_parallel(int threads, size_t n, size_t chunk, void (*fn)(void *ctx, size_t begin, size_t end),
                   void *ctx) {
    if (threads <= 0) threads = tool_cores();
    if (threads > MAX_THREADS) threads = MAX_THREADS;
    if (chunk == 0) chunk = 1;
    job J = {fn, ctx, n, chunk, 0, PTHREAD_MUTEX_INITIALIZER};
    pthread_t tid[MAX_THREADS];
    int started = 0;
    for (int i = 1; i < threads && (size_t)i * chunk < n; i++)
        if (pthread_create(&tid[started], NULL, worker, &J) == 0) started++;
    worker(&J); /* no thread started: the caller does it all */
    for (int i = 0; i < started; i++)
        pthread_join(tid[i], NULL);
    pthread_mutex_destroy(&J.mu);
}
