/* feedcov tests: the image front end measured from two threads at once, and with one
 * thread or several per call, gives the same particles as alone (image.h: "any number of
 * threads may measure at once"). GPL-3.0-or-later. */
#include <math.h>
#include <stddef.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "feedcov/image.h"
#include "scene.h"
#include "testutil.h"

typedef struct job {
    const void *data;
    int w, h, ch;
    int threads, rounds;
    fc_particle *ref;
    size_t nref;
    int mismatches, failures;
} job;

static fc_image_result *measure_once(const job *j, fc_status *st, fc_error *err)
{
    fc_image_view v = {j->data, j->w, j->h, j->ch, 8, (size_t)j->w * j->ch};
    fc_image_options o;
    fc_image_options_default(&o);
    o.threads = j->threads;
    o.want_outlines = 1;
    fc_image_result *r = NULL;
    *st = fc_image_measure_view(&v, &o, &r, err);
    return r;
}

static void *run(void *arg)
{
    job *j = arg;
    for (int k = 0; k < j->rounds; k++) {
        fc_status st;
        fc_error err = {0};
        fc_image_result *r = measure_once(j, &st, &err);
        if (st != FC_OK) {
            j->failures++;
            continue;
        }
        const size_t n = fc_image_result_count(r);
        if (n != j->nref ||
            memcmp(fc_image_result_particles(r), j->ref, n * sizeof(fc_particle)) != 0)
            j->mismatches++;
        fc_image_result_free(r);
    }
    return NULL;
}

/* A scene of n discs and polygons of colour col on bg, drawn from seed. */
static void *make_scene(int w, int h, int ch, unsigned seed, const double *col, const double *bg,
                        int n)
{
    lcg = 88172645463325252ull ^ seed;
    scene s = scene_new(w, h, ch, bg);
    for (int i = 0; i < n; i++) {
        pt p[64];
        const double cx = 30 + (w - 60) * urand(), cy = 30 + (h - 60) * urand();
        const int sides = i % 2 ? 64 : 5 + i % 4;
        regular(p, sides, cx, cy, 6 + 10 * urand(), urand() * 3, 1 + urand());
        draw(&s, p, sides, col, bg);
    }
    void *q = quantise(&s, 8, 0.01, NULL);
    free(s.v);
    return q;
}

int main(void)
{
    const double bgA[1] = {0.85}, fgA[1] = {0.2}, bgB[3] = {0.1, 0.12, 0.1},
                 fgB[3] = {0.7, 0.5, 0.3};
    job a = {make_scene(900, 700, 1, 7, fgA, bgA, 160), 900, 700, 1, 1, 6, NULL, 0, 0, 0};
    job b = {make_scene(800, 600, 3, 8, fgB, bgB, 140), 800, 600, 3, 2, 6, NULL, 0, 0, 0};
    job *jobs[2] = {&a, &b};
    /* the references: each alone, on one thread */
    for (int i = 0; i < 2; i++) {
        job *j = jobs[i];
        const int t = j->threads;
        j->threads = 1;
        fc_status st;
        fc_error err = {0};
        fc_image_result *r = measure_once(j, &st, &err);
        CHECK(st == FC_OK, "scene %d alone: %s", i, err.msg);
        if (st != FC_OK)
            return fc_test_summary("test_threads");
        j->nref = fc_image_result_count(r);
        j->ref = malloc(j->nref * sizeof(fc_particle));
        memcpy(j->ref, fc_image_result_particles(r), j->nref * sizeof(fc_particle));
        fc_image_result_free(r);
        CHECK(j->nref > 100, "scene %d: %zu particles", i, j->nref);
        j->threads = t;
    }
    /* the same scene on 3 threads per call: the same bytes */
    a.threads = 3;
    run(&a);
    CHECK(a.failures == 0 && a.mismatches == 0,
          "3 threads per call: %d failures, %d of %d results differ from 1 thread", a.failures,
          a.mismatches, a.rounds);
    a.threads = 1;
    a.failures = a.mismatches = 0;
    /* both at once, from two threads, several times each */
    pthread_t ta, tb;
    const int ca = pthread_create(&ta, NULL, run, &a), cb = pthread_create(&tb, NULL, run, &b);
    CHECK(ca == 0 && cb == 0, "threads started (%d, %d)", ca, cb);
    if (ca == 0)
        pthread_join(ta, NULL);
    if (cb == 0)
        pthread_join(tb, NULL);
    for (int i = 0; i < 2; i++)
        CHECK(jobs[i]->failures == 0 && jobs[i]->mismatches == 0,
              "scene %d measured beside the other: %d failures, %d of %d results differ", i,
              jobs[i]->failures, jobs[i]->mismatches, jobs[i]->rounds);
    /* options from a caller built against an earlier header: the size it knew, the rest
     * the defaults; a size the library cannot know is refused */
    {
        fc_image_view v = {a.data, a.w, a.h, a.ch, 8, (size_t)a.w * a.ch};
        fc_image_options o;
        fc_image_options_default(&o);
        CHECK(o.size == sizeof o, "fc_image_options_default sets size %zu", o.size);
        o.size = offsetof(fc_image_options, want_outlines) + sizeof(int);
        fc_image_result *r = NULL;
        fc_error err = {0};
        fc_status st = fc_image_measure_view(&v, &o, &r, &err);
        CHECK(st == FC_OK && fc_image_result_count(r) == a.nref,
              "options of the earliest size: status %d, %zu particles (%zu) %s", st,
              st == FC_OK ? fc_image_result_count(r) : 0, a.nref, err.msg);
        fc_image_result_free(r);
        r = NULL;
        o.size = 0;
        st = fc_image_measure_view(&v, &o, &r, &err);
        CHECK(st == FC_EINVAL && r == NULL && strstr(err.msg, "fc_image_options.size 0"),
              "options of size 0 refused: status %d, '%s'", st, err.msg);
    }
    for (int i = 0; i < 2; i++) {
        free((void *)jobs[i]->data);
        free(jobs[i]->ref);
    }
    return fc_test_summary("test_threads");
}
