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
    unsigned long long u;
    while ((c = getopt_long(argc, argv, ":ho:", longopts, NULL)) != -1) {
        switch (c) {
        case 'h':
            usage(stdout);
            return FC_EXIT_OK;
        case 'o':
            a->output = optarg;
            break;
        case OPT_RECT:
        case OPT_ELLIPSE:
        case OPT_DISC:
        case OPT_POLYGON:
            a->specs[a->nspecs].kind = c;
            a->specs[a->nspecs].text = optarg;
            a->nspecs++;
            break;
        case OPT_PARTICLES:
            if (a->particles) {
                fc_cli_errorf(CMD, "--particles given twice");
                return FC_EXIT_USAGE;
            }
            a->particles = optarg;
            break;
        case OPT_HULL:
            a->hull = 1;
            break;
        case OPT_OMEGA_MAX:
            if (!fc_cli_parse_double(CMD, "--omega-max", optarg, &a->opt.omega_max))
                return FC_EXIT_USAGE;
            if (!(a->opt.omega_max > 0.0)) {
                fc_cli_errorf(CMD, "--omega-max: %g must be > 0 (the omega grid would be empty)",
                              a->opt.omega_max);
                return FC_EXIT_INVALID;
            }
            break;
        case OPT_POINTS:
            if (!fc_cli_parse_size(CMD, "--points", optarg, 1000000, &u))
                return FC_EXIT_USAGE;
            if (u < 1) {
                fc_cli_errorf(CMD, "--points: 0 gives an empty omega grid; give at least 1");
                return FC_EXIT_INVALID;
            }
            a->opt.npoints = (size_t)u;
            break;
        case OPT_DROPS:
            if (!fc_cli_parse_size(CMD, "--drops", optarg, 1000000000, &u))
                return FC_EXIT_USAGE;
            a->opt.drops = (size_t)u;
            break;
        case OPT_REPLICAS:
            if (!fc_cli_parse_size(CMD, "--replicas", optarg, 10000000, &u))
                return FC_EXIT_USAGE;
            a->opt.replicas = (size_t)u;
            break;
        case OPT_SEED:
            if (!fc_cli_parse_size(CMD, "--seed", optarg, UINT64_MAX, &u))
                return FC_EXIT_USAGE;
            a->opt.seed = u;
            break;
        case OPT_THREADS:
            if (!fc_cli_parse_size(CMD, "--threads", optarg, 1024, &u))
                return FC_EXIT_USAGE;
            a->opt.threads = (unsigned)u;
            break;
        case OPT_ELLIPSE_VERTICES:
            if (!fc_cli_parse_size(CMD, "--ellipse-vertices", optarg, 100000, &u))
                return FC_EXIT_USAGE;
            a->ellipse_vertices = u;
            break;
        case OPT_JSON:
            a->json = 1;
            break;
        case OPT_PNG:
            a->png = optarg;
            break;
        case OPT_PNG_MODE:
            if (strcmp(optarg, "free") == 0)
                a->png_stick = 0;
            else if (strcmp(optarg, "stick") == 0)
                a->png_stick = 1;
            else {
                fc_cli_errorf(CMD, "--png-mode: '%s' is not free or stick", optarg);
                return FC_EXIT_USAGE;
            }
            break;
        case OPT_PNG_PARTICLES:
            if (!fc_cli_parse_size(CMD, "--png-particles", optarg, 10000000, &a->png_particles))
                return FC_EXIT_USAGE;
            if (a->png_particles == 0) {
                fc_cli_errorf(CMD, "--png-particles: 0: give at least 1");
                return FC_EXIT_INVALID;
            }
            break;
        case OPT_PNG_OMEGA:
            if (!fc_cli_parse_double(CMD, "--png-omega", optarg, &a->png_omega))
                return FC_EXIT_USAGE;
            if (!(a->png_omega > 0.0)) {
                fc_cli_errorf(CMD, "--png-omega: %g must be > 0", a->png_omega);
                return FC_EXIT_INVALID;
            }
            break;
        case OPT_PNG_SIZE:
            if (!fc_cli_parse_size(CMD, "--png-size", optarg, 20000, &a->png_size))
                return FC_EXIT_USAGE;
            if (a->png_size < 16) {
                fc_cli_errorf(CMD, "--png-size: %llu pixels is too small; give 16 to 20000",
                              a->png_size);
                return FC_EXIT_INVALID;
            }
            break;
        case OPT_LOGNORMAL:
            if (!fc_cli_parse_doubles(CMD, "--lognormal", optarg, 4, a->ln))
                return FC_EXIT_USAGE;
            a->lognormal = 1;
            break;
        case OPT_SHAPE_FACTOR:
            if (!fc_cli_parse_double(CMD, "--shape-factor", optarg, &a->shape_factor))
                return FC_EXIT_USAGE;
            a->has_sf = 1;
            break;
        case OPT_MIXTURE:
            a->mixture = optarg;
            break;
        case OPT_SAMPLE:
            a->sample = optarg;
            break;
        case OPT_LOGNORMAL_TYPES:
            if (!fc_cli_parse_size(CMD, "--lognormal-types", optarg, 1000000, &a->ln_types))
                return FC_EXIT_USAGE;
            if (a->ln_types < 1) {
                fc_cli_errorf(CMD, "--lognormal-types: give at least 1 particle");
                return FC_EXIT_INVALID;
            }
            break;
        case ':':
            fc_cli_errorf(CMD, "option %s needs a value (see feedcov simulate --help)",
                          argv[optind - 1]);
            return FC_EXIT_USAGE;
        default:
            fc_cli_bad_option(CMD, longopts, argv[optind - 1]);
            return FC_EXIT_USAGE;
        }
    }
    if (optind < argc) {
        fc_cli_errorf(CMD, "unexpected argument '%s' (see feedcov simulate --help)", argv[optind]);
        return FC_EXIT_USAGE;
    }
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
    /* Each worker holds one replica of drops particles, about 50 bytes each (measured:
     * 0.5 GB for 10^7); refuse what cannot fit in this machine's memory before trying. */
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
        fc_csv_column want[3] = {
            {"weight", 0, 0.0, 0}, {"area", 1, 0.0, 1}, {"hull_perimeter", 1, 0.0, 1}};
        st = fc_csv_read(a->sample, 3, want, NULL, col, &n, &err);
        if (st != FC_OK)
            return fc_cli_fail(CMD, st, &err);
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

int fc_cmd_simulate(int argc, char **argv)
{
    sim_args a;
    memset(&a, 0, sizeof a);
    a.specs = calloc((size_t)argc + 1, sizeof *a.specs);
    if (!a.specs) {
        fc_cli_errorf(CMD, "out of memory");
        return FC_EXIT_INTERNAL;
    }
    int rc = parse_args(argc, argv, &a);
    if (rc < 0) {
        fc_cli_paths ps = {0}; /* no output over another or over an input */
        fc_cli_paths_add(&ps, a.output ? "-o" : "the results", a.output ? a.output : "-", 0, 0);
        fc_cli_paths_add(&ps, "--png", a.png, 0, 0);
        fc_cli_paths_add(&ps, "--particles", a.particles, 0, 1);
        fc_cli_paths_add(&ps, "--mixture", a.mixture, 0, 1);
        fc_cli_paths_add(&ps, "--sample", a.sample, 0, 1);
        if ((rc = fc_cli_paths_check(CMD, &ps)) == 0)
            rc = -1;
    }
    if (rc >= 0) {
        free(a.specs);
        return rc;
    }
    typeset ts = {0};
    if (a.particles)
        rc = read_outlines(&a, &ts);
    else if (a.lognormal)
        rc = build_lognormal(&a, &ts);
    else if (a.has_sf || a.mixture || a.sample)
        rc = build_matched(&a, &ts);
    else
        rc = build_shapes(&a, &ts);
    free(a.specs);
    a.specs = NULL;
    if (rc >= 0) {
        typeset_free(&ts);
        return rc;
    }
    size_t n = ts.n;
    const fc_shape *const *shapes = (const fc_shape *const *)ts.shape;
    double *area = malloc(n * sizeof *area), *hullp = malloc(n * sizeof *hullp);
    if (!area || !hullp) {
        free(area);
        free(hullp);
        typeset_free(&ts);
        fc_cli_errorf(CMD, "out of memory");
        return FC_EXIT_INTERNAL;
    }
    int all_convex = 1;
    for (size_t i = 0; i < n; i++) {
        area[i] = fc_shape_area(shapes[i]);
        hullp[i] = fc_shape_hull_perimeter(shapes[i]);
        all_convex &= fc_shape_is_convex(shapes[i]);
    }
    fc_error err = {{0}};
    fc_feed *feed = NULL;
    fc_status st = fc_feed_mixture(n, ts.k, area, hullp, NULL, &feed, &err);
    fc_feed *lnfeed = NULL; /* the lognormal model itself, for --lognormal */
    if (st == FC_OK && a.lognormal)
        st = fc_feed_lognormal(a.ln[0], a.ln[1], a.ln[2], a.ln[3], NULL, &lnfeed, &err);
    fc_sim_result *res = NULL;
    double t0 = now_seconds(), elapsed = 0.0;
    if (st == FC_OK)
        st = fc_simulate(n, shapes, ts.k, &a.opt, &res, &err);
    elapsed = now_seconds() - t0;
    fc_point *pi = NULL, *pf = NULL, *pl = NULL;
    double *tf = NULL, *tsk = NULL;
    size_t G = res ? res->npoints : 0;
    int per_type = res && res->type_rho_free;
    if (st == FC_OK) {
        pi = malloc(G * sizeof *pi);
        pf = malloc(G * sizeof *pf);
        pl = malloc(G * sizeof *pl);
        tf = per_type ? malloc(n * G * sizeof *tf) : NULL;
        tsk = per_type ? malloc(n * G * sizeof *tsk) : NULL;
        if (!pi || !pf || !pl || (per_type && (!tf || !tsk)))
            st = fc_error_set(&err, FC_ENOMEM, "out of memory");
    }
    double aplane = res ? res->plane_width * res->plane_height : 0.0;
    double *col = per_type ? malloc(2 * n * sizeof *col) : NULL;
    if (per_type && !col && st == FC_OK)
        st = fc_error_set(&err, FC_ENOMEM, "out of memory");
    for (size_t g = 0; g < G && st == FC_OK; g++) {
        st = fc_predict_at(feed, res->omega[g], &pi[g], &err);
        if (st == FC_OK)
            st = fc_predict_finite(feed, aplane, (double)res->count[g], &pf[g], &err);
        if (st == FC_OK && lnfeed)
            st = fc_predict_at(lnfeed, res->omega[g], &pl[g], &err);
        if (st == FC_OK && per_type) {
            st = fc_predict_types_at(feed, res->omega[g], col, col + n, NULL, &err);
            for (size_t t = 0; t < n && st == FC_OK; t++) {
                tf[t * G + g] = col[t];
                tsk[t * G + g] = col[n + t];
            }
        }
    }
    free(col);
    if (st != FC_OK) {
        rc = fc_cli_fail(CMD, st, &err);
        goto done;
    }

    double zmax = 0.0, sim_max = 0.0, om_max = 0.0;
    for (size_t g = 0; g < G; g++) {
        double z1 = (res->rho_free[g] - pf[g].rho_free) / res->rho_free_se[g];
        double z2 = (res->rho_stick[g] - pf[g].rho_stick) / res->rho_stick_se[g];
        if (isfinite(z1))
            zmax = fmax(zmax, fabs(z1));
        if (isfinite(z2))
            zmax = fmax(zmax, fabs(z2));
        if (res->rho_free[g] > sim_max) {
            sim_max = res->rho_free[g];
            om_max = res->omega[g];
        }
    }
    fc_prediction pr;
    st = fc_predict(feed, NULL, &pr, &err);
    if (st != FC_OK) {
        rc = fc_cli_fail(CMD, st, &err);
        goto done;
    }

    if (a.png) {
        /* A separate small deposition: png_particles on a plane sized for png_omega. The
         * picture is written before the table, so a failure leaves neither half-done. */
        fc_simulate_options po = a.opt;
        po.drops = (size_t)a.png_particles;
        po.omega_max = a.png_omega;
        fc_sim_particle *pp = NULL;
        double w, h;
        st = fc_simulate_patch(n, shapes, ts.k, &po, po.drops, &pp, &w, &h, &err);
        if (st != FC_OK) {
            rc = fc_cli_fail(CMD, st, &err);
            goto done;
        }
        rc = write_patch_png(a.png, n, shapes, pp, po.drops, w, h, a.png_stick,
                             (unsigned)a.png_size);
        free(pp);
        if (rc != FC_EXIT_OK)
            goto done;
    }

    fc_cli_out out;
    if (!fc_cli_out_open(&out, CMD, a.output)) {
        rc = FC_EXIT_WRITE;
        goto done;
    }
    int ok = 1;
    if (a.json) {
        cJSON *root = cJSON_CreateObject();
        cJSON *sj = cJSON_AddObjectToObject(root, "simulation");
        cJSON_AddNumberToObject(sj, "plane_width", res->plane_width);
        cJSON_AddNumberToObject(sj, "plane_height", res->plane_height);
        cJSON_AddNumberToObject(sj, "drops_per_replica", (double)res->drops);
        cJSON_AddNumberToObject(sj, "replicas", (double)res->replicas);
        cJSON_AddNumberToObject(sj, "seed", (double)a.opt.seed);
        cJSON_AddNumberToObject(sj, "pair_tests", (double)res->pair_tests);
        cJSON_AddStringToObject(sj, "boundary", "periodic");
        cJSON_AddBoolToObject(sj, "all_convex", all_convex);
        cJSON_AddNumberToObject(sj, "mean_area", res->mean_area);
        cJSON_AddNumberToObject(sj, "mean_perimeter", fc_feed_mean_perimeter(feed));
        cJSON *types = cJSON_AddArrayToObject(root, "types");
        for (size_t t = 0; t < n; t++) {
            cJSON *tj = cJSON_CreateObject();
            cJSON_AddStringToObject(tj, "shape", ts.desc[t]);
            cJSON_AddNumberToObject(tj, "k", ts.k[t]);
            cJSON_AddNumberToObject(tj, "area", area[t]);
            cJSON_AddNumberToObject(tj, "perimeter", fc_shape_perimeter(shapes[t]));
            cJSON_AddNumberToObject(tj, "hull_perimeter", hullp[t]);
            cJSON_AddNumberToObject(tj, "shape_factor", hullp[t] / sqrt(4.0 * M_PI * area[t]));
            cJSON_AddBoolToObject(tj, "convex", fc_shape_is_convex(shapes[t]));
            if (per_type) {
                cJSON *pts = cJSON_AddArrayToObject(tj, "points");
                for (size_t g = 0; g < G; g++) {
                    size_t i = t * G + g;
                    cJSON *p = cJSON_CreateObject();
                    cJSON_AddNumberToObject(p, "omega", res->omega[g]);
                    cJSON_AddNumberToObject(p, "rho_free", res->type_rho_free[i]);
                    add_num(p, "rho_free_se", res->type_rho_free_se[i]);
                    cJSON_AddNumberToObject(p, "rho_stick", res->type_rho_stick[i]);
                    add_num(p, "rho_stick_se", res->type_rho_stick_se[i]);
                    cJSON_AddNumberToObject(p, "pred_rho_free", tf[i]);
                    cJSON_AddNumberToObject(p, "pred_rho_stick", tsk[i]);
                    cJSON_AddItemToArray(pts, p);
                }
            }
            cJSON_AddItemToArray(types, tj);
        }
        cJSON *pts = cJSON_AddArrayToObject(root, "points");
        for (size_t g = 0; g < G; g++) {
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
            if (lnfeed) {
                cJSON_AddNumberToObject(p, "pred_lognormal_rho_free", pl[g].rho_free);
                cJSON_AddNumberToObject(p, "pred_lognormal_rho_stick", pl[g].rho_stick);
            }
            add_num(p, "z_free", (res->rho_free[g] - pf[g].rho_free) / res->rho_free_se[g]);
            add_num(p, "z_stick", (res->rho_stick[g] - pf[g].rho_stick) / res->rho_stick_se[g]);
            cJSON_AddItemToArray(pts, p);
        }
        cJSON *pj = cJSON_AddObjectToObject(root, "prediction");
        cJSON_AddNumberToObject(pj, "omega_opt", pr.omega_opt);
        cJSON_AddNumberToObject(pj, "rho_free_max", pr.rho_free_max);
        cJSON_AddNumberToObject(pj, "rho_stick_max", pr.rho_stick_max);
        cJSON_AddNumberToObject(root, "sim_rho_free_max_on_grid", sim_max);
        cJSON_AddNumberToObject(root, "sim_omega_of_max_on_grid", om_max);
        add_num(root, "max_abs_z", res->replicas > 1 ? zmax : NAN);
        char *text = cJSON_Print(root);
        cJSON_Delete(root);
        if (!text)
            ok = 0;
        else {
            fputs(text, out.fp);
            fputc('\n', out.fp);
            free(text);
        }
    } else {
        FILE *fp = out.fp;
        fprintf(fp,
                "feedcov simulate: %zu type%s, %zu replicas of %zu drops on a %.6g x %.6g "
                "torus, seed %llu (%.2f s, %.3g drops/s)\n",
                n, n == 1 ? "" : "s", res->replicas, res->drops, res->plane_width,
                res->plane_height, (unsigned long long)a.opt.seed, elapsed,
                (double)res->drops * (double)res->replicas / elapsed);
        for (size_t t = 0; t < n && t < 20; t++)
            fprintf(fp, "  type %zu: %s, k %.4g, area %.6g, hull perimeter %.6g, s %.4f%s\n", t + 1,
                    ts.desc[t], ts.k[t], area[t], hullp[t], hullp[t] / sqrt(4.0 * M_PI * area[t]),
                    fc_shape_is_convex(shapes[t]) ? "" : ", non-convex");
        if (n > 20)
            fprintf(fp, "  ... %zu types in all\n", n);
        if (!all_convex)
            fprintf(fp, "  note: non-convex particles; the prediction is the convex theory with "
                        "hull perimeters\n");
        fprintf(fp, "\n  %8s %10s %9s %10s %10s %10s %9s %10s %10s %7s\n", "omega", "rho_free",
                "se", "pred", "pred_fin", "rho_stick", "se", "pred", "pred_fin", "max|z|");
        for (size_t g = 0; g < G; g++) {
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
        for (size_t t = 0; per_type && n > 1 && n <= 8 && t < n; t++) {
            fprintf(fp, "\n  type %zu (%s): eqs. 20 and 27\n  %8s %10s %9s %10s %10s %9s %10s\n",
                    t + 1, ts.desc[t], "omega", "rho_free", "se", "pred", "rho_stick", "se",
                    "pred");
            for (size_t g = 0; g < G; g++) {
                size_t i = t * G + g;
                fprintf(fp, "  %8.4f %10.6f %9.6f %10.6f %10.6f %9.6f %10.6f\n", res->omega[g],
                        res->type_rho_free[i], res->type_rho_free_se[i], tf[i],
                        res->type_rho_stick[i], res->type_rho_stick_se[i], tsk[i]);
            }
        }
        if (lnfeed) {
            fprintf(fp,
                    "\n  lognormal model (the distribution the %zu particles were sampled "
                    "from):\n  %8s %10s %10s\n",
                    n, "omega", "rho_free", "rho_stick");
            for (size_t g = 0; g < G; g++)
                fprintf(fp, "  %8.4f %10.6f %10.6f\n", res->omega[g], pl[g].rho_free,
                        pl[g].rho_stick);
        }
        fprintf(fp,
                "\n  simulated rho_free max on the grid %.6f at omega %.4f; predicted %.6f at "
                "omega_opt %.4f; rho_stick_max (omega -> inf) %.6f\n",
                sim_max, om_max, pr.rho_free_max, pr.omega_opt, pr.rho_stick_max);
    }
    if (!ok) {
        fc_cli_out_abort(&out);
        fc_cli_errorf(CMD, "out of memory formatting the output");
        rc = FC_EXIT_INTERNAL;
        goto done;
    }
    rc = fc_cli_out_commit(&out, CMD) ? FC_EXIT_OK : FC_EXIT_WRITE;

done:
    free(pi);
    free(pf);
    free(pl);
    fc_feed_free(lnfeed);
    free(tf);
    free(tsk);
    free(area);
    free(hullp);
    fc_sim_result_free(res);
    fc_feed_free(feed);
    typeset_free(&ts);
    return rc;
}
