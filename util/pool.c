/* A thread pool over a fixed list of items, finished items handed to one
 * consumer in completion order, with a bound on those waiting (fct_pool). */
#include "facet_util.h"

#include <pthread.h>
#include <stdlib.h>
#include <time.h>

struct fct_pool {
    fct_pool_fn fn;
    void *ctx;
    size_t n;
    pthread_mutex_t mu;
    pthread_cond_t ready, space;
    size_t next;           /* next item to take */
    size_t *done;          /* items in completion order */
    size_t done_n, popped; /* pushed / popped */
    size_t max_pending;
    int stop;
    pthread_t *threads;
    unsigned n_threads;
};

static void *worker(void *arg)
{
    fct_pool *P = arg;
    for (;;) {
        pthread_mutex_lock(&P->mu);
        while (!P->stop && P->next < P->n && P->done_n - P->popped >= P->max_pending)
            pthread_cond_wait(&P->space, &P->mu);
        if (P->stop || P->next >= P->n) {
            pthread_mutex_unlock(&P->mu);
            return NULL;
        }
        size_t i = P->next++;
        pthread_mutex_unlock(&P->mu);
        P->fn(P->ctx, i);
        pthread_mutex_lock(&P->mu);
        P->done[P->done_n++] = i;
        pthread_cond_signal(&P->ready);
        pthread_mutex_unlock(&P->mu);
    }
}

int fct_pool_new(fct_pool **out, size_t n_items, unsigned threads, size_t max_pending,
                 fct_pool_fn fn, void *ctx)
{
    *out = NULL;
    fct_pool *P = calloc(1, sizeof *P);
    if (P) P->done = calloc(n_items ? n_items : 1, sizeof *P->done);
    if (!P || !P->done) {
        free(P);
        return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    }
    P->fn = fn;
    P->ctx = ctx;
    P->n = n_items;
    P->max_pending = max_pending;
    pthread_mutex_init(&P->mu, NULL);
    pthread_cond_init(&P->ready, NULL);
    pthread_cond_init(&P->space, NULL);
    P->threads = calloc(threads ? threads : 1u, sizeof *P->threads);
    for (unsigned i = 0; P->threads && i < threads; i++)
        if (pthread_create(&P->threads[P->n_threads], NULL, worker, P) == 0) P->n_threads++;
    *out = P;
    return FCT_OK;
}

unsigned fct_pool_threads(const fct_pool *p) { return p->n_threads; }

size_t fct_pool_pop(fct_pool *P, double timeout)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    double t = (double)ts.tv_sec + ts.tv_nsec * 1e-9 + timeout;
    ts.tv_sec = (time_t)t;
    ts.tv_nsec = (long)((t - (double)ts.tv_sec) * 1e9);
    size_t r = FCT_POOL_NONE;
    pthread_mutex_lock(&P->mu);
    while (P->popped == P->done_n)
        if (pthread_cond_timedwait(&P->ready, &P->mu, &ts) != 0) break;
    if (P->popped < P->done_n) {
        r = P->done[P->popped++];
        pthread_cond_signal(&P->space);
    }
    pthread_mutex_unlock(&P->mu);
    return r;
}

void fct_pool_free(fct_pool *P)
{
    if (!P) return;
    pthread_mutex_lock(&P->mu);
    P->stop = 1;
    pthread_cond_broadcast(&P->space);
    pthread_mutex_unlock(&P->mu);
    for (unsigned i = 0; i < P->n_threads; i++) pthread_join(P->threads[i], NULL);
    pthread_mutex_destroy(&P->mu);
    pthread_cond_destroy(&P->ready);
    pthread_cond_destroy(&P->space);
    free(P->threads);
    free(P->done);
    free(P);
}
