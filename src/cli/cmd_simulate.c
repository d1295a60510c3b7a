/* feedcov simulate: Monte Carlo random deposition against the predictor (sect. 2.5).
 * GPL-3.0-or-later. */
#define _GNU_SOURCE
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "cli.h"
#include "outputs.h"
#include "report_patch.h"
#include "feedcov/feed.h"
#include "feedcov/io.h"
#include "feedcov/outline.h"
#include "feedcov/predict.h"
#include "feedcov/simulate.h"

static const char *CMD = "simulate";

static void usage(FILE *fp)
{
    fputs("Usage: feedcov simulate SHAPES [OPTIONS]\n"
          "\n"
          "Drops particles one by one at uniformly random positions and orientations on a\n"
          "periodic plane (no edge effects), tests overlaps exactly on the particles'\n"
          "outlines, and measures the plane fractions covered by free particles (touched by\n"
          "no other) and by sticking particles (touched by no earlier one) on a grid of\n"
          "deposition ratios omega, with standard errors from independent replicas. The\n"
          "same feed is run through the predictor (eqs. 21, 28 of Wen, Lohlefink, Rem 2021).\n"
          "\n"
          "SHAPES, repeatable and mixed freely (k: number fraction; give k for every shape\n"
          "or for none, which means equal fractions; lengths in any one unit):\n"
          "  --rect WxH[:k]            W x H rectangle\n"
          "  --ellipse AxB[:k]         ellipse with full axes A and B (A = B: an exact disc;\n"
          "                            otherwise a polygon of --ellipse-vertices vertices,\n"
          "                            whose own area and perimeter go to the predictor)\n"
          "  --disc D[:k]              disc of diameter D (exact)\n"
          "  --polygon N:R[:k]         regular N-gon of circumradius R\n"
          "  --particles FILE          particle outlines, one particle per line: x1 y1 x2 y2\n"
          "                            ... [:W] (at least 3 vertices, blanks or commas\n"
          "                            between numbers, '#' comments); each particle is one\n"
          "                            type, its number fraction W / (sum of W), or all the\n"
          "                            same without :W. Outlines may be non-convex but must\n"
          "                            be simple: as feedcov measure --outlines writes them,\n"
          "                            with their edge-correction weights as W\n"
          "  --hull                    use the convex hull of each --particles outline\n"
          "  --shape-factor S          identical particles of shape factor S >= 1, as in\n"
          "                            feedcov predict (the ellipse polygon of that shape\n"
          "                            factor; S below that of the regular polygon: a disc)\n"
          "  --mixture FILE.csv        types with columns k,area,perimeter as in feedcov\n"
          "                            predict, each the ellipse polygon of its area and\n"
          "                            shape factor\n"
          "  --sample FILE.csv         a measured sample as feedcov predict --particles takes it\n"
          "                            (columns area,hull_perimeter, optional weight): each\n"
          "                            particle the ellipse polygon of its area and shape\n"
          "                            factor (their outlines are not in the table)\n"
          "  --lognormal MU_A,SIGMA_A,MU_S,SIGMA_S\n"
          "                            a lognormal feed as in feedcov predict: ln(area) ~\n"
          "                            N(MU_A, SIGMA_A^2), ln(s - 1) ~ N(MU_S, SIGMA_S^2);\n"
          "                            --lognormal-types particles are sampled (seeded by\n"
          "                            --seed) as ellipse polygons of that area and shape\n"
          "                            factor; compared with the sample's own prediction\n"
          "                            and with the lognormal predictor (pred_lognormal_*)\n"
          "  --lognormal-types N       particles sampled from --lognormal (default 500)\n"
          "\n",
          fp);
    fputs("Options:\n"
          "  --omega-max W             last omega of the grid (default 1)\n"
          "  --points G                grid points omega_max g / G, g = 1..G (default 20)\n"
          "  --drops M                 particles dropped per replica (default 100000); the\n"
          "                            plane area is M Abar / omega_max\n"
          "  --replicas R              independent replicas (default 8; >= 2 for errors)\n"
          "  --seed N                  random seed (default 1); same seed, same numbers, for\n"
          "                            any --threads\n"
          "  --threads T               worker threads over replicas (default 1)\n"
          "  --ellipse-vertices N      vertices of a polygonal ellipse (default 128)\n"
          "  --json                    one JSON object on standard output instead of a table\n"
          "  -o, --output FILE         write to FILE (whole or not at all) instead of stdout\n"
          "  --png FILE                picture of a deposited patch (Fig. 3): free particles\n"
          "                            red, the rest blue\n"
          "  --png-mode free|stick     highlight free (default) or sticking particles\n"
          "  --png-particles N         particles on the pictured plane (default 2000)\n"
          "  --png-omega W             omega of the picture (default 0.25)\n"
          "  --png-size PX             picture width in pixels (default 800)\n"
          "  -h, --help                this help\n"
          "\n"
          "Output per omega: rho_free and rho_stick with standard errors, the predictor's\n"
          "values on an infinite plane (pred_*) and exactly for the simulated finite plane\n"
          "(pred_finite_*, eqs. 15 and 26 before their limits), and z = (sim - pred_finite) /\n"
          "se. For non-convex outlines the prediction is the convex theory with hull\n"
          "perimeters: the difference is reported, not hidden.\n"
          "\n"
          "Exit codes: 0 success, 2 usage, 3 invalid value, 4 unreadable input,\n"
          "5 malformed input, 6 output not written, 8 limit exceeded, 9 no PNG support.\n",
          fp);
}

enum {
    OPT_RECT = 1000,
    OPT_ELLIPSE,
    OPT_DISC,
    OPT_POLYGON,
    OPT_PARTICLES,
    OPT_HULL,
    OPT_OMEGA_MAX,
    OPT_POINTS,
    OPT_DROPS,
    OPT_REPLICAS,
    OPT_SEED,
    OPT_THREADS,
    OPT_ELLIPSE_VERTICES,
    OPT_JSON,
    OPT_PNG,
    OPT_PNG_MODE,
    OPT_PNG_PARTICLES,
    OPT_PNG_OMEGA,
    OPT_PNG_SIZE,
    OPT_LOGNORMAL,
    OPT_LOGNORMAL_TYPES,
    OPT_SHAPE_FACTOR,
    OPT_MIXTURE,
    OPT_SAMPLE
};

typedef struct spec {
    int kind; /* OPT_RECT, ... */
    const char *text;
} spec;

typedef struct sim_args {
    spec *specs;
    size_t nspecs;
    const char *particles;
    int hull;
    fc_simulate_options opt;
    unsigned long long ellipse_vertices;
    int json;
    const char *output;
    const char *png;
    int png_stick;
    unsigned long long png_particles, png_size;
    double png_omega;
    int lognormal;
    double ln[4];
    unsigned long long ln_types;
    int has_sf;
    double shape_factor;
    const char *mixture;
    const char *sample;
} sim_args;

static const char *kind_name(int k)
{
    switch (k) {
    case OPT_RECT:
        return "--rect";
    case OPT_ELLIPSE:
        return "--ellipse";
    case OPT_DISC:
        return "--disc";
    default:
        return "--polygon";
    }
}

/* What an option handler returns when the option is not one of its own. */
enum { NOT_MINE = -2 };

/* The particle sources: shapes, outlines, --shape-factor, --mixture, --sample,
 * --lognormal. Returns -1 when taken, NOT_MINE, or an exit code. */
static int feed_option(int c, const char *arg, sim_args *a)
{
    switch (c) {
    case OPT_RECT:
    case OPT_ELLIPSE:
    case OPT_DISC:
    case OPT_POLYGON:
        a->specs[a->nspecs].kind = c;
        a->specs[a->nspecs].text = arg;
        a->nspecs++;
        return -1;
    case OPT_PARTICLES:
        if (a->particles) {
            fc_cli_errorf(CMD, "--particles given twice");
            return FC_EXIT_USAGE;
        }
        a->particles = arg;
        return -1;
    case OPT_HULL:
        a->hull = 1;
        return -1;
    case OPT_LOGNORMAL:
        if (!fc_cli_parse_doubles(CMD, "--lognormal", arg, 4, a->ln))
            return FC_EXIT_USAGE;
        a->lognormal = 1;
        return -1;
    case OPT_SHAPE_FACTOR:
        if (!fc_cli_parse_double(CMD, "--shape-factor", arg, &a->shape_factor))
            return FC_EXIT_USAGE;
        a->has_sf = 1;
        return -1;
    case OPT_MIXTURE:
        a->mixture = arg;
        return -1;
    case OPT_SAMPLE:
        a->sample = arg;
        return -1;
    case OPT_LOGNORMAL_TYPES:
        if (!fc_cli_parse_size(CMD, "--lognormal-types", arg, 1000000, &a->ln_types))
            return FC_EXIT_USAGE;
        if (a->ln_types < 1) {
            fc_cli_errorf(CMD, "--lognormal-types: give at least 1 particle");
            return FC_EXIT_INVALID;
        }
        return -1;
    case OPT_ELLIPSE_VERTICES:
        if (!fc_cli_parse_size(CMD, "--ellipse-vertices", arg, 100000, &a->ellipse_vertices))
            return FC_EXIT_USAGE;
        return -1;
    default:
        return NOT_MINE;
    }
}

/* The simulation's grid and run: --omega-max, --points, --drops, --replicas, --seed,
 * --threads. Returns -1 when taken, NOT_MINE, or an exit code. */
static int run_option(int c, const char *arg, sim_args *a)
{
    unsigned long long u;
    switch (c) {
    case OPT_OMEGA_MAX:
        if (!fc_cli_parse_double(CMD, "--omega-max", arg, &a->opt.omega_max))
            return FC_EXIT_USAGE;
        if (!(a->opt.omega_max > 0.0)) {
            fc_cli_errorf(CMD, "--omega-max: %g must be > 0 (the omega grid would be empty)",
                          a->opt.omega_max);
            return FC_EXIT_INVALID;
        }
        return -1;
    case OPT_POINTS:
        if (!fc_cli_parse_size(CMD, "--points", arg, 1000000, &u))
            return FC_EXIT_USAGE;
        if (u < 1) {
            fc_cli_errorf(CMD, "--points: 0 gives an empty omega grid; give at least 1");
            return FC_EXIT_INVALID;
        }
        a->opt.npoints = (size_t)u;
        return -1;
    case OPT_DROPS:
        if (!fc_cli_parse_size(CMD, "--drops", arg, 1000000000, &u))
            return FC_EXIT_USAGE;
        a->opt.drops = (size_t)u;
        return -1;
    case OPT_REPLICAS:
        if (!fc_cli_parse_size(CMD, "--replicas", arg, 10000000, &u))
            return FC_EXIT_USAGE;
        a->opt.replicas = (size_t)u;
        return -1;
    case OPT_SEED:
        if (!fc_cli_parse_size(CMD, "--seed", arg, UINT64_MAX, &u))
            return FC_EXIT_USAGE;
        a->opt.seed = u;
        return -1;
    case OPT_THREADS:
        if (!fc_cli_parse_size(CMD, "--threads", arg, 1024, &u))
            return FC_EXIT_USAGE;
        a->opt.threads = (unsigned)u;
        return -1;
    default:
        return NOT_MINE;
    }
}

/* The outputs: -o, --json and the picture's --png*. Returns -1 when taken, NOT_MINE, or an
 * exit code. */
static int output_option(int c, const char *arg, sim_args *a)
{
    switch (c) {
    case 'o':
        a->output = arg;
        return -1;
    case OPT_JSON:
        a->json = 1;
        return -1;
    case OPT_PNG:
        a->png = arg;
        return -1;
    case OPT_PNG_MODE:
        if (strcmp(arg, "free") == 0)
            a->png_stick = 0;
        else if (strcmp(arg, "stick") == 0)
            a->png_stick = 1;
        else {
            fc_cli_errorf(CMD, "--png-mode: '%s' is not free or stick", arg);
            return FC_EXIT_USAGE;
        }
        return -1;
    case OPT_PNG_PARTICLES:
        if (!fc_cli_parse_size(CMD, "--png-particles", arg, 10000000, &a->png_particles))
            return FC_EXIT_USAGE;
        if (a->png_particles == 0) {
            fc_cli_errorf(CMD, "--png-particles: 0: give at least 1");
            return FC_EXIT_INVALID;
        }
        return -1;
    case OPT_PNG_OMEGA:
        if (!fc_cli_parse_double(CMD, "--png-omega", arg, &a->png_omega))
            return FC_EXIT_USAGE;
        if (!(a->png_omega > 0.0)) {
            fc_cli_errorf(CMD, "--png-omega: %g must be > 0", a->png_omega);
            return FC_EXIT_INVALID;
        }
        return -1;
    case OPT_PNG_SIZE:
        if (!fc_cli_parse_size(CMD, "--png-size", arg, 20000, &a->png_size))
            return FC_EXIT_USAGE;
        if (a->png_size < 16) {
            fc_cli_errorf(CMD, "--png-size: %llu pixels is too small; give 16 to 20000",
                          a->png_size);
            return FC_EXIT_INVALID;
        }
        return -1;
    default:
        return NOT_MINE;
    }
}

/* Exactly one particle source, --hull only with outlines, and a run that fits in memory.
 * Returns -1 to go on, else an exit code. */
static int check_args(const sim_args *a)
{
    int sources = (a->nspecs > 0) + (a->particles != NULL) + a->lognormal + a->has_sf +
                  (a->mixture != NULL) + (a->sample != NULL);
    if (sources == 0) {
        fc_cli_errorf(
            CMD, "no particles given: use --rect, --ellipse, --disc, --polygon, "
                 "--particles, --shape-factor, --mixture, --sample or --lognormal (see feedcov "
                 "simulate --help)");
        return FC_EXIT_USAGE;
    }
    if (sources > 1) {
        fc_cli_errorf(CMD, "shape options, --particles, --shape-factor, --mixture, --sample "
                           "and --lognormal cannot be mixed");
        return FC_EXIT_USAGE;
    }
    if (a->hull && !a->particles) {
        fc_cli_errorf(CMD, "--hull applies to --particles outlines only");
        return FC_EXIT_USAGE;
    }
    /* Each worker holds one replica of drops particles, about 50 bytes each; refuse what
     * cannot fit in this machine's memory before trying. */
    long pages = sysconf(_SC_PHYS_PAGES), psize = sysconf(_SC_PAGESIZE);
    if (pages > 0 && psize > 0) {
        unsigned nt = a->opt.threads ? a->opt.threads : 1;
        if (a->opt.replicas && nt > a->opt.replicas)
            nt = (unsigned)a->opt.replicas;
        double need = 50.0 * (double)a->opt.drops * nt, have = (double)pages * (double)psize;
        if (need > have) {
            fc_cli_errorf(CMD,
                          "--drops %zu with %u thread(s) needs about %.1f GB, more than this "
                          "machine's %.1f GB of memory",
                          a->opt.drops, nt, need / 1e9, have / 1e9);
            return FC_EXIT_LIMIT;
        }
    }
    return -1;
}

/* Returns -1 to go on, else an exit code. */
static int parse_args(int argc, char **argv, sim_args *a)
{
    static const struct option longopts[] = {
        {"rect", required_argument, NULL, OPT_RECT},
        {"ellipse", required_argument, NULL, OPT_ELLIPSE},
        {"disc", required_argument, NULL, OPT_DISC},
        {"polygon", required_argument, NULL, OPT_POLYGON},
        {"particles", required_argument, NULL, OPT_PARTICLES},
        {"hull", no_argument, NULL, OPT_HULL},
        {"omega-max", required_argument, NULL, OPT_OMEGA_MAX},
        {"points", required_argument, NULL, OPT_POINTS},
        {"drops", required_argument, NULL, OPT_DROPS},
        {"replicas", required_argument, NULL, OPT_REPLICAS},
        {"seed", required_argument, NULL, OPT_SEED},
        {"threads", required_argument, NULL, OPT_THREADS},
        {"ellipse-vertices", required_argument, NULL, OPT_ELLIPSE_VERTICES},
        {"json", no_argument, NULL, OPT_JSON},
        {"png", required_argument, NULL, OPT_PNG},
        {"png-mode", required_argument, NULL, OPT_PNG_MODE},
        {"png-particles", required_argument, NULL, OPT_PNG_PARTICLES},
        {"png-omega", required_argument, NULL, OPT_PNG_OMEGA},
        {"png-size", required_argument, NULL, OPT_PNG_SIZE},
        {"lognormal", required_argument, NULL, OPT_LOGNORMAL},
        {"lognormal-types", required_argument, NULL, OPT_LOGNORMAL_TYPES},
        {"shape-factor", required_argument, NULL, OPT_SHAPE_FACTOR},
        {"mixture", required_argument, NULL, OPT_MIXTURE},
        {"sample", required_argument, NULL, OPT_SAMPLE},
        {"output", required_argument, NULL, 'o'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    fc_simulate_options_default(&a->opt);
    a->ellipse_vertices = 128;
    a->png_particles = 2000;
    a->png_size = 800;
    a->png_omega = 0.25;
    a->ln_types = 500;
    opterr = 0;
    optind = 1;
    int c;
    while ((c = getopt_long(argc, argv, ":ho:", longopts, NULL)) != -1) {
        if (c == 'h') {
            usage(stdout);
            return FC_EXIT_OK;
        }
        if (c == ':') {
            fc_cli_errorf(CMD, "option %s needs a value (see feedcov simulate --help)",
                          argv[optind - 1]);
            return FC_EXIT_USAGE;
        }
        int rc = feed_option(c, optarg, a);
        if (rc == NOT_MINE)
            rc = run_option(c, optarg, a);
        if (rc == NOT_MINE)
            rc = output_option(c, optarg, a);
        if (rc == NOT_MINE) {
            fc_cli_bad_option(CMD, longopts, argv[optind - 1]);
            return FC_EXIT_USAGE;
        }
        if (rc >= 0)
            return rc;
    }
    if (optind < argc) {
        fc_cli_errorf(CMD, "unexpected argument '%s' (see feedcov simulate --help)", argv[optind]);
        return FC_EXIT_USAGE;
    }
    return check_args(a);
}

/* One finite decimal number filling text[0..len) (no hexadecimal: "0x2" is not 0 by 2). */
static int number_in(const char *text, size_t len, double *out)
{
    char buf[64];
    if (len == 0 || len >= sizeof buf)
        return 0;
    memcpy(buf, text, len);
    buf[len] = '\0';
    for (size_t i = 0; i < len; i++)
        if (buf[i] == 'x' || buf[i] == 'X')
            return 0;
    char *e;
    errno = 0;
    *out = strtod(buf, &e);
    return e == buf + len && isfinite(*out) && errno != ERANGE;
}

/* Parses "A<sep>B[:k]" (or "A[:k]" if sep is 0). */
static int parse_spec(const char *opt, const char *text, char sep, double *x, double *y, double *k,
                      int *has_k)
{
    const char *p = text;
    size_t n;
    if (sep) {
        n = strcspn(p, sep == 'x' ? "xX" : ":");
        if (p[n] == '\0' || !number_in(p, n, x))
            goto bad;
        p += n + 1;
        n = strcspn(p, ":");
        if (!number_in(p, n, y))
            goto bad;
    } else {
        n = strcspn(p, ":");
        if (!number_in(p, n, x))
            goto bad;
    }
    p += n;
    *has_k = 0;
    if (*p == ':') {
        p++;
        if (!number_in(p, strlen(p), k))
            goto bad;
        *has_k = 1;
    }
    return 1;
bad:
    fc_cli_errorf(CMD, "%s: '%s' is not of the form %s", opt, text,
                  sep == 'x' ? "AxB[:k]" : (sep ? "N:R[:k]" : "D[:k]"));
    return 0;
}

typedef struct typeset {
    size_t n, cap;
    fc_shape **shape;
    double *k;
    char **desc;
} typeset;

static void typeset_free(typeset *t)
{
    for (size_t i = 0; i < t->n; i++) {
        fc_shape_free(t->shape[i]);
        free(t->desc[i]);
    }
    free(t->shape);
    free(t->k);
    free(t->desc);
    memset(t, 0, sizeof *t);
}

static int typeset_push(typeset *t, fc_shape *s, double k, const char *desc)
{
    if (t->n == t->cap) {
        size_t cap = t->cap ? 2 * t->cap : 8;
        fc_shape **ns = realloc(t->shape, cap * sizeof *ns);
        if (ns)
            t->shape = ns;
        double *nk = realloc(t->k, cap * sizeof *nk);
        if (nk)
            t->k = nk;
        char **nd = realloc(t->desc, cap * sizeof *nd);
        if (nd)
            t->desc = nd;
        if (!ns || !nk || !nd)
            return 0;
        t->cap = cap;
    }
    char *d = strdup(desc);
    if (!d)
        return 0;
    t->shape[t->n] = s;
    t->k[t->n] = k;
    t->desc[t->n] = d;
    t->n++;
    return 1;
}

/* Reads the outline file (the library's outline format, include/feedcov/outline.h):
 * one particle per line. Returns an exit code or -1. */
static int read_outlines(const sim_args *a, typeset *ts)
{
    fc_error err = {{0}};
    fc_outline_reader *rd;
    fc_status st = fc_outline_reader_open(a->particles, &rd, &err);
    if (st != FC_OK) {
        if (st == FC_ENOMEM) {
            fc_cli_errorf(CMD, "out of memory");
            return FC_EXIT_INTERNAL;
        }
        fc_cli_errorf(CMD, "--particles %s: %s", a->particles, err.msg);
        return FC_EXIT_READ;
    }
    int rc = -1;
    for (;;) {
        size_t n, lineno;
        const double *xy;
        double wt;
        st = fc_outline_reader_next(rd, &n, &xy, &wt, &lineno, &err);
        if (st != FC_OK) {
            if (st == FC_ENOMEM) {
                fc_cli_errorf(CMD, "out of memory");
                rc = FC_EXIT_INTERNAL;
            } else {
                fc_cli_errorf(CMD, "--particles %s%s%s", a->particles, st == FC_EIO ? ": " : " ",
                              err.msg);
                rc = st == FC_EIO ? FC_EXIT_READ : FC_EXIT_FORMAT;
            }
            break;
        }
        if (n == 0)
            break;
        fc_shape *s;
        if (fc_shape_outline(n, xy, a->hull, &s, &err) != FC_OK) {
            fc_cli_errorf(CMD, "--particles %s line %zu: %s", a->particles, lineno, err.msg);
            rc = FC_EXIT_INVALID;
            break;
        }
        char desc[96];
        snprintf(desc, sizeof desc, "%s line %zu (%zu vertices%s)", a->particles, lineno,
                 fc_shape_vertices(s, &(const double *){NULL}), a->hull ? ", hull" : "");
        /* the weight for now (1 without one), made a number fraction below */
        if (!typeset_push(ts, s, wt >= 0 ? wt : 1.0, desc)) {
            fc_shape_free(s);
            fc_cli_errorf(CMD, "out of memory");
            rc = FC_EXIT_INTERNAL;
            break;
        }
    }
    fc_outline_reader_close(rd);
    if (rc < 0 && ts->n == 0) {
        fc_cli_errorf(CMD, "--particles %s: no outlines found", a->particles);
        rc = FC_EXIT_FORMAT;
    }
    double sum = 0.0;
    for (size_t i = 0; rc < 0 && i < ts->n; i++)
        sum += ts->k[i];
    if (rc < 0 && !(sum > 0.0 && isfinite(sum))) {
        fc_cli_errorf(CMD, "--particles %s: the weights :W sum to %g: at least one must be > 0",
                      a->particles, sum);
        rc = FC_EXIT_INVALID;
    }
    if (rc < 0) /* weighted: W / sum; else the same for all (W = 1) */
        for (size_t i = 0; i < ts->n; i++)
            ts->k[i] /= sum;
    return rc;
}

/* Builds the types from the shape options. Returns an exit code or -1. */
static int build_shapes(const sim_args *a, typeset *ts)
{
    size_t with_k = 0;
    for (size_t i = 0; i < a->nspecs; i++) {
        const spec *sp = &a->specs[i];
        double x = 0, y = 0, k = 0;
        int has_k;
        char sep = sp->kind == OPT_DISC ? 0 : (sp->kind == OPT_POLYGON ? ':' : 'x');
        if (!parse_spec(kind_name(sp->kind), sp->text, sep, &x, &y, &k, &has_k))
            return FC_EXIT_USAGE;
        if (has_k && !(k >= 0.0)) {
            fc_cli_errorf(CMD, "%s %s: number fraction k = %g must be >= 0", kind_name(sp->kind),
                          sp->text, k);
            return FC_EXIT_INVALID;
        }
        with_k += has_k;
        fc_shape *s = NULL;
        fc_error err = {{0}};
        fc_status st;
        switch (sp->kind) {
        case OPT_RECT:
            st = fc_shape_rect(x, y, &s, &err);
            break;
        case OPT_ELLIPSE:
            st = fc_shape_ellipse(x, y, (size_t)a->ellipse_vertices, &s, &err);
            break;
        case OPT_DISC:
            st = fc_shape_disc(x, &s, &err);
            break;
        default:
            if (x != floor(x) || x < 3.0 || x > 100000.0) {
                fc_cli_errorf(CMD, "--polygon %s: %g sides: give a whole number from 3 to 100000",
                              sp->text, x);
                return FC_EXIT_INVALID;
            }
            st = fc_shape_regular((size_t)x, y, &s, &err);
            break;
        }
        if (st != FC_OK) {
            fc_cli_errorf(CMD, "%s %s: %s", kind_name(sp->kind), sp->text, err.msg);
            return fc_cli_exit_code(st);
        }
        char desc[96];
        snprintf(desc, sizeof desc, "%s %s", kind_name(sp->kind) + 2, sp->text);
        if (!typeset_push(ts, s, has_k ? k : 1.0, desc)) {
            fc_shape_free(s);
            fc_cli_errorf(CMD, "out of memory");
            return FC_EXIT_INTERNAL;
        }
    }
    if (with_k && with_k != a->nspecs) {
        fc_cli_errorf(CMD, "give the number fraction :k for every shape or for none");
        return FC_EXIT_USAGE;
    }
    double sum = 0.0;
    for (size_t i = 0; i < ts->n; i++)
        sum += with_k ? ts->k[i] : 1.0;
    if (with_k && !(fabs(sum - 1.0) <= 1e-6)) {
        fc_cli_errorf(CMD, "number fractions k sum to %.10g, not 1", sum);
        return FC_EXIT_INVALID;
    }
    for (size_t i = 0; i < ts->n; i++)
        ts->k[i] = with_k ? ts->k[i] / sum : 1.0 / (double)ts->n;
    return -1;
}

/* --shape-factor and --mixture: ellipse polygons matched to area and shape factor.
 * Returns an exit code or -1. */
static int build_matched(const sim_args *a, typeset *ts)
{
    double *col[3] = {NULL, NULL, NULL};
    double one_k = 1.0, one_a = 1.0, one_p = 0.0;
    size_t n = 1;
    fc_error err = {{0}};
    fc_status st;
    const char *file = a->mixture ? a->mixture : a->sample;
    if (a->mixture) {
        fc_csv_column want[3] = {{"k", 1, 0.0, 0}, {"area", 1, 0.0, 1}, {"perimeter", 1, 0.0, 1}};
        st = fc_csv_read(a->mixture, 3, want, NULL, col, &n, &err);
        if (st != FC_OK)
            return fc_cli_fail(CMD, st, &err);
    } else if (a->sample) {
        /* read as k = weight (or 1), area, hull perimeter; k normalised below */
        double *t[3];
        st = fc_particles_read(a->sample, NULL, t, &n, &err);
        if (st != FC_OK)
            return fc_cli_fail(CMD, st, &err);
        col[0] = t[2];
        col[1] = t[0];
        col[2] = t[1];
        if (!col[0]) {
            col[0] = malloc(n * sizeof *col[0]);
            if (!col[0]) {
                free(col[1]);
                free(col[2]);
                fc_cli_errorf(CMD, "out of memory");
                return FC_EXIT_INTERNAL;
            }
            for (size_t i = 0; i < n; i++)
                col[0][i] = 1.0;
        }
    } else {
        one_p = a->shape_factor * sqrt(4.0 * M_PI); /* area 1: P = s sqrt(4 pi) */
        col[0] = &one_k;
        col[1] = &one_a;
        col[2] = &one_p;
    }
    int rc = -1;
    double ksum = 0.0;
    for (size_t i = 0; i < n && rc < 0; i++) {
        double s = col[2][i] / sqrt(4.0 * M_PI * col[1][i]);
        fc_shape *sh = NULL;
        st = fc_shape_matched(col[1][i], s, (size_t)a->ellipse_vertices, &sh, &err);
        if (st != FC_OK) {
            if (file)
                fc_cli_errorf(CMD, "%s %s row %zu: %s", a->mixture ? "--mixture" : "--sample", file,
                              i + 1, err.msg);
            else
                fc_cli_errorf(CMD, "--shape-factor %g: %s", a->shape_factor, err.msg);
            rc = fc_cli_exit_code(st);
            break;
        }
        char desc[96];
        snprintf(desc, sizeof desc, "%s matched to area and shape factor",
                 fc_shape_is_disc(sh, NULL) ? "disc" : "ellipse polygon");
        if (!typeset_push(ts, sh, col[0][i], desc)) {
            fc_shape_free(sh);
            fc_cli_errorf(CMD, "out of memory");
            rc = FC_EXIT_INTERNAL;
        }
        ksum += col[0][i];
    }
    if (rc < 0 && a->sample && !(ksum > 0.0)) {
        fc_cli_errorf(CMD, "--sample %s: the weights are all 0", a->sample);
        rc = FC_EXIT_INVALID;
    }
    if (rc < 0 && a->mixture && !(fabs(ksum - 1.0) <= 1e-6)) {
        fc_cli_errorf(CMD, "--mixture %s: number fractions k sum to %.10g, not 1", a->mixture,
                      ksum);
        rc = FC_EXIT_INVALID;
    }
    if (rc < 0)
        for (size_t i = 0; i < ts->n; i++)
            ts->k[i] /= ksum;
    if (file)
        for (int c = 0; c < 3; c++)
            free(col[c]);
    return rc;
}

/* Samples the --lognormal feed. Returns an exit code or -1. */
static int build_lognormal(const sim_args *a, typeset *ts)
{
    size_t n = (size_t)a->ln_types;
    fc_shape **sh = calloc(n, sizeof *sh);
    if (!sh) {
        fc_cli_errorf(CMD, "out of memory");
        return FC_EXIT_INTERNAL;
    }
    fc_error err = {{0}};
    fc_status st = fc_shapes_lognormal(a->ln[0], a->ln[1], a->ln[2], a->ln[3], n,
                                       (size_t)a->ellipse_vertices, a->opt.seed, sh, &err);
    if (st != FC_OK) {
        free(sh);
        fc_cli_errorf(CMD, "--lognormal: %s", err.msg);
        return fc_cli_exit_code(st);
    }
    int rc = -1;
    for (size_t i = 0; i < n; i++) {
        char desc[64];
        snprintf(desc, sizeof desc, "lognormal sample %zu", i + 1);
        if (rc < 0 && !typeset_push(ts, sh[i], 1.0 / (double)n, desc)) {
            fc_cli_errorf(CMD, "out of memory");
            rc = FC_EXIT_INTERNAL;
        }
        if (rc >= 0)
            fc_shape_free(sh[i]);
    }
    free(sh);
    return rc;
}

/* The picture of a deposited patch (report module), written whole or not at all to path.
 * Returns an exit code; prints its own message on failure. */
static int write_patch_png(const char *path, size_t ntypes, const fc_shape *const *shapes,
                           const fc_sim_particle *p, size_t n, double width, double height,
                           int highlight_sticking, unsigned px)
{
    fc_error err = {{0}};
    if (!fc_report_png_available()) {
        fc_cli_errorf(CMD, "--png: this build has no PNG support (install libpng-dev and rebuild)");
        return FC_EXIT_UNSUPPORTED;
    }
    fc_report_picture pic;
    if (fc_report_patch_draw(ntypes, shapes, p, n, width, height, highlight_sticking, px, &pic,
                             &err) != FC_OK) {
        fc_cli_errorf(CMD, "--png: %s", err.msg);
        return FC_EXIT_INTERNAL;
    }
    fc_cli_out out;
    if (!fc_cli_out_open(&out, CMD, path)) {
        fc_report_picture_free(&pic);
        return FC_EXIT_WRITE;
    }
    fc_status st = fc_report_png_write(out.fp, &pic, &err);
    fc_report_picture_free(&pic);
    if (st != FC_OK) {
        fc_cli_out_abort(&out);
        if (st == FC_ENOMEM) {
            fc_cli_errorf(CMD, "--png: %s", err.msg);
            return FC_EXIT_INTERNAL;
        }
        fc_cli_errorf(CMD, "--png %s: %s", path, err.msg);
        return FC_EXIT_WRITE;
    }
    return fc_cli_out_commit(&out, CMD) ? FC_EXIT_OK : FC_EXIT_WRITE;
}

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* JSON number that is null when not finite (an se of one replica). */
static void add_num(cJSON *o, const char *key, double v)
{
    if (isfinite(v))
        cJSON_AddNumberToObject(o, key, v);
    else
        cJSON_AddNullToObject(o, key);
}

/* One simulation in the making: the types, their feeds, the result and its predictions. */
typedef struct sim_run {
    const sim_args *a;
    typeset ts;
    size_t n; /* types */
    const fc_shape *const *shapes;
    double *area, *hullp;
    int all_convex;
    fc_feed *feed, *lnfeed; /* lnfeed: the lognormal model itself, for --lognormal */
    fc_sim_result *res;
    double elapsed; /* seconds of fc_simulate */
    size_t G;       /* grid points */
    int per_type;
    fc_point *pi, *pf, *pl; /* predicted: infinite plane, finite plane, lognormal model */
    double *tf, *tsk;       /* per type: [t * G + g] */
    double zmax, sim_max, om_max;
    fc_prediction pr;
} sim_run;

static void sim_run_free(sim_run *r)
{
    free(r->pi);
    free(r->pf);
    free(r->pl);
    fc_feed_free(r->lnfeed);
    free(r->tf);
    free(r->tsk);
    free(r->area);
    free(r->hullp);
    fc_sim_result_free(r->res);
    fc_feed_free(r->feed);
    typeset_free(&r->ts);
}

/* The options, then no output over another or over an input. Returns -1 to go on, else an
 * exit code. */
static int parse_and_check(int argc, char **argv, sim_args *a)
{
    int rc = parse_args(argc, argv, a);
    if (rc >= 0)
        return rc;
    fc_cli_paths ps = {0};
    fc_cli_paths_add(&ps, a->output ? "-o" : "the results", a->output ? a->output : "-", 0, 0);
    fc_cli_paths_add(&ps, "--png", a->png, 0, 0);
    fc_cli_paths_add(&ps, "--particles", a->particles, 0, 1);
    fc_cli_paths_add(&ps, "--mixture", a->mixture, 0, 1);
    fc_cli_paths_add(&ps, "--sample", a->sample, 0, 1);
    rc = fc_cli_paths_check(CMD, &ps);
    return rc == 0 ? -1 : rc;
}

/* The particle types from whichever source was given. Returns -1 to go on, else an exit
 * code. */
static int build_types(const sim_args *a, typeset *ts)
{
    if (a->particles)
        return read_outlines(a, ts);
    if (a->lognormal)
        return build_lognormal(a, ts);
    if (a->has_sf || a->mixture || a->sample)
        return build_matched(a, ts);
    return build_shapes(a, ts);
}

/* The types' areas and hull perimeters and the feeds the predictions are made for. */
static fc_status build_feeds(sim_run *r, fc_error *err)
{
    size_t n = r->n;
    r->area = malloc(n * sizeof *r->area);
    r->hullp = malloc(n * sizeof *r->hullp);
    if (!r->area || !r->hullp)
        return fc_error_set(err, FC_ENOMEM, "out of memory");
    r->all_convex = 1;
    for (size_t i = 0; i < n; i++) {
        r->area[i] = fc_shape_area(r->shapes[i]);
        r->hullp[i] = fc_shape_hull_perimeter(r->shapes[i]);
        r->all_convex &= fc_shape_is_convex(r->shapes[i]);
    }
    fc_status st = fc_feed_mixture(n, r->ts.k, r->area, r->hullp, NULL, &r->feed, err);
    if (st == FC_OK && r->a->lognormal) {
        const double *ln = r->a->ln;
        st = fc_feed_lognormal(ln[0], ln[1], ln[2], ln[3], NULL, &r->lnfeed, err);
    }
    return st;
}

/* The simulation, timed. */
static fc_status simulate(sim_run *r, fc_error *err)
{
    double t0 = now_seconds();
    fc_status st = fc_simulate(r->n, r->shapes, r->ts.k, &r->a->opt, &r->res, err);
    r->elapsed = now_seconds() - t0;
    if (st == FC_OK) {
        r->G = r->res->npoints;
        r->per_type = r->res->type_rho_free != NULL;
    }
    return st;
}

/* The predictions at every grid point: infinite and finite plane, the lognormal model,
 * and per type (eqs. 20 and 27). */
static fc_status predict_grid(sim_run *r, fc_error *err)
{
    size_t n = r->n, G = r->G;
    const fc_sim_result *res = r->res;
    r->pi = malloc(G * sizeof *r->pi);
    r->pf = malloc(G * sizeof *r->pf);
    r->pl = malloc(G * sizeof *r->pl);
    r->tf = r->per_type ? malloc(n * G * sizeof *r->tf) : NULL;
    r->tsk = r->per_type ? malloc(n * G * sizeof *r->tsk) : NULL;
    double *col = r->per_type ? malloc(2 * n * sizeof *col) : NULL;
    fc_status st = FC_OK;
    if (!r->pi || !r->pf || !r->pl || (r->per_type && (!r->tf || !r->tsk || !col)))
        st = fc_error_set(err, FC_ENOMEM, "out of memory");
    double aplane = res->plane_width * res->plane_height;
    for (size_t g = 0; g < G && st == FC_OK; g++) {
        st = fc_predict_at(r->feed, res->omega[g], &r->pi[g], err);
        if (st == FC_OK)
            st = fc_predict_finite(r->feed, aplane, (double)res->count[g], &r->pf[g], err);
        if (st == FC_OK && r->lnfeed)
            st = fc_predict_at(r->lnfeed, res->omega[g], &r->pl[g], err);
        if (st == FC_OK && r->per_type) {
            st = fc_predict_types_at(r->feed, res->omega[g], col, col + n, NULL, err);
            for (size_t t = 0; t < n && st == FC_OK; t++) {
                r->tf[t * G + g] = col[t];
                r->tsk[t * G + g] = col[n + t];
            }
        }
    }
    free(col);
    return st;
}

/* The largest |z| of simulation against the finite-plane prediction, the simulated
 * maximum on the grid, and the predicted optimum. */
static fc_status summarize(sim_run *r, fc_error *err)
{
    const fc_sim_result *res = r->res;
    for (size_t g = 0; g < r->G; g++) {
        double z1 = (res->rho_free[g] - r->pf[g].rho_free) / res->rho_free_se[g];
        double z2 = (res->rho_stick[g] - r->pf[g].rho_stick) / res->rho_stick_se[g];
        if (isfinite(z1))
            r->zmax = fmax(r->zmax, fabs(z1));
        if (isfinite(z2))
            r->zmax = fmax(r->zmax, fabs(z2));
        if (res->rho_free[g] > r->sim_max) {
            r->sim_max = res->rho_free[g];
            r->om_max = res->omega[g];
        }
    }
    return fc_predict(r->feed, NULL, &r->pr, err);
}

/* A separate small deposition for --png: png_particles on a plane sized for png_omega.
 * Returns an exit code. */
static int write_png(const sim_run *r)
{
    const sim_args *a = r->a;
    fc_simulate_options po = a->opt;
    po.drops = (size_t)a->png_particles;
    po.omega_max = a->png_omega;
    fc_sim_particle *pp = NULL;
    double w, h;
    fc_error err = {{0}};
    fc_status st = fc_simulate_patch(r->n, r->shapes, r->ts.k, &po, po.drops, &pp, &w, &h, &err);
    if (st != FC_OK)
        return fc_cli_fail(CMD, st, &err);
    int rc = write_patch_png(a->png, r->n, r->shapes, pp, po.drops, w, h, a->png_stick,
                             (unsigned)a->png_size);
    free(pp);
    return rc;
}

/* Type t's object of the JSON, with its own points when the result has them. */
static cJSON *type_json(const sim_run *r, size_t t)
{
    const fc_sim_result *res = r->res;
    cJSON *tj = cJSON_CreateObject();
    cJSON_AddStringToObject(tj, "shape", r->ts.desc[t]);
    cJSON_AddNumberToObject(tj, "k", r->ts.k[t]);
    cJSON_AddNumberToObject(tj, "area", r->area[t]);
    cJSON_AddNumberToObject(tj, "perimeter", fc_shape_perimeter(r->shapes[t]));
    cJSON_AddNumberToObject(tj, "hull_perimeter", r->hullp[t]);
    cJSON_AddNumberToObject(tj, "shape_factor", r->hullp[t] / sqrt(4.0 * M_PI * r->area[t]));
    cJSON_AddBoolToObject(tj, "convex", fc_shape_is_convex(r->shapes[t]));
    if (!r->per_type)
        return tj;
    cJSON *pts = cJSON_AddArrayToObject(tj, "points");
    for (size_t g = 0; g < r->G; g++) {
        size_t i = t * r->G + g;
        cJSON *p = cJSON_CreateObject();
        cJSON_AddNumberToObject(p, "omega", res->omega[g]);
        cJSON_AddNumberToObject(p, "rho_free", res->type_rho_free[i]);
        add_num(p, "rho_free_se", res->type_rho_free_se[i]);
        cJSON_AddNumberToObject(p, "rho_stick", res->type_rho_stick[i]);
        add_num(p, "rho_stick_se", res->type_rho_stick_se[i]);
        cJSON_AddNumberToObject(p, "pred_rho_free", r->tf[i]);
        cJSON_AddNumberToObject(p, "pred_rho_stick", r->tsk[i]);
        cJSON_AddItemToArray(pts, p);
    }
    return tj;
}

/* Grid point g's object of the JSON. */
static cJSON *point_json(const sim_run *r, size_t g)
{
    const fc_sim_result *res = r->res;
    const fc_point *pi = r->pi, *pf = r->pf, *pl = r->pl;
    cJSON *p = cJSON_CreateObject();
    cJSON_AddNumberToObject(p, "omega", res->omega[g]);
    cJSON_AddNumberToObject(p, "count", (double)res->count[g]);
    cJSON_AddNumberToObject(p, "rho_free", res->rho_free[g]);
    add_num(p, "rho_free_se", res->rho_free_se[g]);
    cJSON_AddNumberToObject(p, "rho_stick", res->rho_stick[g]);
    add_num(p, "rho_stick_se", res->rho_stick_se[g]);
    cJSON_AddNumberToObject(p, "pred_rho_free", pi[g].rho_free);
    cJSON_AddNumberToObject(p, "pred_rho_stick", pi[g].rho_stick);
    cJSON_AddNumberToObject(p, "pred_finite_rho_free", pf[g].rho_free);
    cJSON_AddNumberToObject(p, "pred_finite_rho_stick", pf[g].rho_stick);
    if (r->lnfeed) {
        cJSON_AddNumberToObject(p, "pred_lognormal_rho_free", pl[g].rho_free);
        cJSON_AddNumberToObject(p, "pred_lognormal_rho_stick", pl[g].rho_stick);
    }
    add_num(p, "z_free", (res->rho_free[g] - pf[g].rho_free) / res->rho_free_se[g]);
    add_num(p, "z_stick", (res->rho_stick[g] - pf[g].rho_stick) / res->rho_stick_se[g]);
    return p;
}

/* The JSON output to fp. Returns 1, or 0 when out of memory. */
static int write_json(const sim_run *r, FILE *fp)
{
    const fc_sim_result *res = r->res;
    cJSON *root = cJSON_CreateObject();
    cJSON *sj = cJSON_AddObjectToObject(root, "simulation");
    cJSON_AddNumberToObject(sj, "plane_width", res->plane_width);
    cJSON_AddNumberToObject(sj, "plane_height", res->plane_height);
    cJSON_AddNumberToObject(sj, "drops_per_replica", (double)res->drops);
    cJSON_AddNumberToObject(sj, "replicas", (double)res->replicas);
    cJSON_AddNumberToObject(sj, "seed", (double)r->a->opt.seed);
    cJSON_AddNumberToObject(sj, "pair_tests", (double)res->pair_tests);
    cJSON_AddStringToObject(sj, "boundary", "periodic");
    cJSON_AddBoolToObject(sj, "all_convex", r->all_convex);
    cJSON_AddNumberToObject(sj, "mean_area", res->mean_area);
    cJSON_AddNumberToObject(sj, "mean_perimeter", fc_feed_mean_perimeter(r->feed));
    cJSON *types = cJSON_AddArrayToObject(root, "types");
    for (size_t t = 0; t < r->n; t++)
        cJSON_AddItemToArray(types, type_json(r, t));
    cJSON *pts = cJSON_AddArrayToObject(root, "points");
    for (size_t g = 0; g < r->G; g++)
        cJSON_AddItemToArray(pts, point_json(r, g));
    cJSON *pj = cJSON_AddObjectToObject(root, "prediction");
    cJSON_AddNumberToObject(pj, "omega_opt", r->pr.omega_opt);
    cJSON_AddNumberToObject(pj, "rho_free_max", r->pr.rho_free_max);
    cJSON_AddNumberToObject(pj, "rho_stick_max", r->pr.rho_stick_max);
    cJSON_AddNumberToObject(root, "sim_rho_free_max_on_grid", r->sim_max);
    cJSON_AddNumberToObject(root, "sim_omega_of_max_on_grid", r->om_max);
    add_num(root, "max_abs_z", res->replicas > 1 ? r->zmax : NAN);
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    if (!text)
        return 0;
    fputs(text, fp);
    fputc('\n', fp);
    free(text);
    return 1;
}

/* The table's head: the run and the types. */
static void write_table_head(const sim_run *r, FILE *fp)
{
    const fc_sim_result *res = r->res;
    size_t n = r->n;
    fprintf(fp,
            "feedcov simulate: %zu type%s, %zu replicas of %zu drops on a %.6g x %.6g "
            "torus, seed %llu (%.2f s, %.3g drops/s)\n",
            n, n == 1 ? "" : "s", res->replicas, res->drops, res->plane_width, res->plane_height,
            (unsigned long long)r->a->opt.seed, r->elapsed,
            (double)res->drops * (double)res->replicas / r->elapsed);
    for (size_t t = 0; t < n && t < 20; t++)
        fprintf(fp, "  type %zu: %s, k %.4g, area %.6g, hull perimeter %.6g, s %.4f%s\n", t + 1,
                r->ts.desc[t], r->ts.k[t], r->area[t], r->hullp[t],
                r->hullp[t] / sqrt(4.0 * M_PI * r->area[t]),
                fc_shape_is_convex(r->shapes[t]) ? "" : ", non-convex");
    if (n > 20)
        fprintf(fp, "  ... %zu types in all\n", n);
    if (!r->all_convex)
        fprintf(fp, "  note: non-convex particles; the prediction is the convex theory with "
                    "hull perimeters\n");
}

/* The table of the whole feed: simulated, predicted, and the largest |z| per point. */
static void write_table_points(const sim_run *r, FILE *fp)
{
    const fc_sim_result *res = r->res;
    const fc_point *pi = r->pi, *pf = r->pf;
    fprintf(fp, "\n  %8s %10s %9s %10s %10s %10s %9s %10s %10s %7s\n", "omega", "rho_free", "se",
            "pred", "pred_fin", "rho_stick", "se", "pred", "pred_fin", "max|z|");
    for (size_t g = 0; g < r->G; g++) {
        /* z only where there is a standard error (as z_free, z_stick in the JSON) */
        double z1 = (res->rho_free[g] - pf[g].rho_free) / res->rho_free_se[g];
        double z2 = (res->rho_stick[g] - pf[g].rho_stick) / res->rho_stick_se[g];
        double zm = -1.0;
        if (isfinite(z1))
            zm = fabs(z1);
        if (isfinite(z2))
            zm = fmax(zm, fabs(z2));
        char zs[16] = "-";
        if (zm >= 0.0)
            snprintf(zs, sizeof zs, "%.2f", zm);
        fprintf(fp, "  %8.4f %10.6f %9.6f %10.6f %10.6f %10.6f %9.6f %10.6f %10.6f %7s\n",
                res->omega[g], res->rho_free[g], res->rho_free_se[g], pi[g].rho_free,
                pf[g].rho_free, res->rho_stick[g], res->rho_stick_se[g], pi[g].rho_stick,
                pf[g].rho_stick, zs);
    }
}

/* The text output to fp: head, the feed's table, per type (2 to 8 types), the lognormal
 * model, the maxima. */
static void write_table(const sim_run *r, FILE *fp)
{
    const fc_sim_result *res = r->res;
    size_t n = r->n, G = r->G;
    write_table_head(r, fp);
    write_table_points(r, fp);
    for (size_t t = 0; r->per_type && n > 1 && n <= 8 && t < n; t++) {
        fprintf(fp, "\n  type %zu (%s): eqs. 20 and 27\n  %8s %10s %9s %10s %10s %9s %10s\n", t + 1,
                r->ts.desc[t], "omega", "rho_free", "se", "pred", "rho_stick", "se", "pred");
        for (size_t g = 0; g < G; g++) {
            size_t i = t * G + g;
            fprintf(fp, "  %8.4f %10.6f %9.6f %10.6f %10.6f %9.6f %10.6f\n", res->omega[g],
                    res->type_rho_free[i], res->type_rho_free_se[i], r->tf[i],
                    res->type_rho_stick[i], res->type_rho_stick_se[i], r->tsk[i]);
        }
    }
    if (r->lnfeed) {
        fprintf(fp,
                "\n  lognormal model (the distribution the %zu particles were sampled "
                "from):\n  %8s %10s %10s\n",
                n, "omega", "rho_free", "rho_stick");
        for (size_t g = 0; g < G; g++)
            fprintf(fp, "  %8.4f %10.6f %10.6f\n", res->omega[g], r->pl[g].rho_free,
                    r->pl[g].rho_stick);
    }
    fprintf(fp,
            "\n  simulated rho_free max on the grid %.6f at omega %.4f; predicted %.6f at "
            "omega_opt %.4f; rho_stick_max (omega -> inf) %.6f\n",
            r->sim_max, r->om_max, r->pr.rho_free_max, r->pr.omega_opt, r->pr.rho_stick_max);
}

/* The results (JSON or table) to -o or standard output, whole or not at all. Returns an
 * exit code. */
static int write_results(const sim_run *r)
{
    fc_cli_out out;
    if (!fc_cli_out_open(&out, CMD, r->a->output))
        return FC_EXIT_WRITE;
    int ok = 1;
    if (r->a->json)
        ok = write_json(r, out.fp);
    else
        write_table(r, out.fp);
    if (!ok) {
        fc_cli_out_abort(&out);
        fc_cli_errorf(CMD, "out of memory formatting the output");
        return FC_EXIT_INTERNAL;
    }
    return fc_cli_out_commit(&out, CMD) ? FC_EXIT_OK : FC_EXIT_WRITE;
}

/* Simulation, predictions, picture and results of the types in r->ts. Returns an exit
 * code. */
static int run(sim_run *r)
{
    fc_error err = {{0}};
    r->n = r->ts.n;
    r->shapes = (const fc_shape *const *)r->ts.shape;
    fc_status st = build_feeds(r, &err);
    if (st == FC_OK)
        st = simulate(r, &err);
    if (st == FC_OK)
        st = predict_grid(r, &err);
    if (st == FC_OK)
        st = summarize(r, &err);
    if (st != FC_OK)
        return fc_cli_fail(CMD, st, &err);
    if (r->a->png) { /* before the results, so a failure leaves neither half-done */
        int rc = write_png(r);
        if (rc != FC_EXIT_OK)
            return rc;
    }
    return write_results(r);
}

int fc_cmd_simulate(int argc, char **argv)
{
    sim_args a;
    memset(&a, 0, sizeof a);
    a.specs = calloc((size_t)argc + 1, sizeof *a.specs);
    if (!a.specs) {
        fc_cli_errorf(CMD, "out of memory");
        return FC_EXIT_INTERNAL;
    }
    sim_run r;
    memset(&r, 0, sizeof r);
    r.a = &a;
    int rc = parse_and_check(argc, argv, &a);
    if (rc < 0)
        rc = build_types(&a, &r.ts);
    free(a.specs);
    a.specs = NULL;
    if (rc < 0)
        rc = run(&r);
    sim_run_free(&r);
    return rc;
}
