/* feedcov: the statistics module's resamples on threads of the call's own (stats_impl.h).
 * GPL-3.0-or-later. */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stats_impl.h"

typedef struct runner {
    pthread_mutex_t lock;
    size_t next; /* the next task to start */
    size_t want; /* tasks from want on are not wanted (the done function said so) */
    fc_task_fn run;
    fc_task_done_fn done;
    void *ctx;
    size_t fail_task; /* the lowest failing task, or SIZE_MAX */
    fc_status fail_st;
    fc_error fail_err;
} runner;

typedef struct worker {
    runner *r;
    unsigned id;
} worker;

static void *work(void *arg)
{
    worker *w = arg;
    runner *r = w->r;
    fc_error err = {{0}};
    pthread_mutex_lock(&r->lock);
    while (r->next < r->want && r->next < r->fail_task) {
        size_t i = r->next++;
        pthread_mutex_unlock(&r->lock);
        fc_status st = r->run(r->ctx, w->id, i, &err);
        pthread_mutex_lock(&r->lock);
        if (st != FC_OK) {
            if (i < r->fail_task) { /* no task after a failed one is needed */
                r->fail_task = i;
                r->fail_st = st;
                r->fail_err = err;
            }
        } else if (r->done) {
            size_t want = r->done(r->ctx, i);
            if (want < r->want)
                r->want = want;
        }
    }
    pthread_mutex_unlock(&r->lock);
    return NULL;
}

fc_status fc_tasks_run(size_t n, unsigned threads, fc_task_fn run, fc_task_done_fn done, void *ctx,
                       fc_error *err)
{
    runner r;
    memset(&r, 0, sizeof r);
    if (pthread_mutex_init(&r.lock, NULL) != 0)
        return fc_error_set(err, FC_ENOMEM, "could not create a lock for the resamples");
    r.want = n;
    r.run = run;
    r.done = done;
    r.ctx = ctx;
    r.fail_task = SIZE_MAX;
    if (threads < 1)
        threads = 1;
    if (threads > n)
        threads = n ? (unsigned)n : 1;
    worker *ws = malloc(threads * sizeof *ws);
    pthread_t *tids = malloc(threads * sizeof *tids);
    unsigned started = 0;
    if (ws && tids) {
        for (unsigned t = 1; t < threads; t++) {
            ws[t].r = &r;
            ws[t].id = t;
            if (pthread_create(&tids[t], NULL, work, &ws[t]) != 0)
                break; /* the threads started (and this one) do the rest */
            started = t;
        }
    }
    worker self = {&r, 0};
    work(&self);
    for (unsigned t = 1; t <= started; t++)
        pthread_join(tids[t], NULL);
    free(ws);
    free(tids);
    pthread_mutex_destroy(&r.lock);
    /* a task that failed after the answer was decided (started by another thread before
     * the done function said so) is not needed, and one thread would not have run it */
    if (r.fail_task < r.want) {
        if (err)
            *err = r.fail_err;
        return r.fail_st;
    }
    return FC_OK;
}

double fc_thread_seconds(void)
{
    struct timespec t;
    if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t) != 0)
        return 0.0;
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
