/* feedcov predict: coverage of a random feed (eqs. 21-30). GPL-3.0-or-later. */
#define _GNU_SOURCE
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "cli.h"
#include "outputs.h"
#include "feedcov/feed.h"
#include "feedcov/io.h"
#include "feedcov/predict.h"

static const char *CMD = "predict";

static void usage(FILE *fp)
{
    fputs("Usage: feedcov predict FEED [OPTIONS]\n"
          "\n"
          "Predicts how much of a plane is covered by free particles (touched by no other)\n"
          "and by sticking particles (the bottom layer) when the feed is dropped uniformly\n"
          "at random (Wen, Lohlefink, Rem, Powder Technology 385 (2021), eqs. 21-30).\n"
          "omega, the deposition ratio, is the total area of the dropped particles divided\n"
          "by the plane area; all coverages are fractions of the plane area.\n"
          "\n"
          "FEED, exactly one of:\n"
          "  --shape-factor S          identical particles, S = P / sqrt(4 pi A) >= 1\n"
          "                            (1 circle, 1.128 square, 1.197 1:2 rectangle)\n"
          "  --mixture FILE.csv        types with columns k,area,perimeter (k: number\n"
          "                            fraction, summing to 1; area and perimeter in any\n"
          "                            consistent unit, e.g. mm^2 and mm)\n"
          "  --lognormal MU_A,SIGMA_A,MU_S,SIGMA_S\n"
          "                            ln(area) ~ N(MU_A, SIGMA_A^2) (area in any unit),\n"
          "                            ln(s - 1) ~ N(MU_S, SIGMA_S^2), independent\n"
          "  --particles FILE.csv      a measured sample: columns area,hull_perimeter and\n"
          "                            optional weight (e.g. edge-correction weights);\n"
          "                            other columns are ignored (feedcov measure output)\n"
          "  --feed FILE.json          a feed description (see the README), or the output\n"
          "                            of feedcov fit --json\n"
          "  A FILE of '-' is standard input.\n"
          "\n"
          "Options:\n"
          "  --omega W                 also report every output at deposition ratio W >= 0\n"
          "  --plane-area A --count M  also report the exact finite-plane values for M\n"
          "                            particles on a plane of area A (the feed's area unit;\n"
          "                            an identical feed has particles of area 1)\n"
          "  --curve N                 also report N points of rho_free, rho_stick for omega\n"
          "                            from 0 to --omega-max (default 4 omega_opt)\n"
          "  --omega-max W             end of the --curve grid\n"
          "  --per-type                per-type values at omega_opt (mixtures, <= 1000 types)\n"
          "  --exact                   sum over every type at every step (no compression)\n"
          "  --json                    one JSON object on standard output instead of a table\n"
          "  -o, --output FILE         write to FILE (whole or not at all) instead of stdout\n"
          "  -h, --help                this help\n"
          "\n"
          "Outputs: omega_opt (the deposition ratio that maximises free coverage),\n"
          "rho_free_max, rho_stick_at_opt, rho_stick_max (omega -> infinity), and the numbers\n"
          "of free and sticking particles per fed particle (n_free, n_stick).\n"
          "\n"
          "Exit codes: 0 success, 2 usage, 3 invalid value, 4 unreadable input,\n"
          "5 malformed input, 6 output not written, 7 numerical failure, 8 limit exceeded.\n",
          fp);
}

enum {
    OPT_SHAPE = 1000,
    OPT_MIXTURE,
    OPT_LOGNORMAL,
    OPT_PARTICLES,
    OPT_FEED,
    OPT_OMEGA,
    OPT_PLANE,
    OPT_COUNT,
    OPT_CURVE,
    OPT_OMEGA_MAX,
    OPT_PER_TYPE,
    OPT_EXACT,
    OPT_JSON
};

typedef struct predict_args {
    int feed_opt; /* which FEED option was given */
    const char *feed_arg;
    double omega;
    int has_omega;
    double plane_area, count;
    int has_plane, has_count;
    unsigned long long curve;
    double omega_max;
    int has_omega_max;
    int per_type, exact, json;
    const char *output;
} predict_args;

static const char *feed_opt_name(int o)
{
    switch (o) {
    case OPT_SHAPE:
        return "--shape-factor";
    case OPT_MIXTURE:
        return "--mixture";
    case OPT_LOGNORMAL:
        return "--lognormal";
    case OPT_PARTICLES:
        return "--particles";
    default:
        return "--feed";
    }
}

static int check_args(const predict_args *a);

/* Returns -1 to go on, else an exit code. */
static int parse_args(int argc, char **argv, predict_args *a)
{
    static const struct option longopts[] = {{"shape-factor", required_argument, NULL, OPT_SHAPE},
                                             {"mixture", required_argument, NULL, OPT_MIXTURE},
                                             {"lognormal", required_argument, NULL, OPT_LOGNORMAL},
                                             {"particles", required_argument, NULL, OPT_PARTICLES},
                                             {"feed", required_argument, NULL, OPT_FEED},
                                             {"omega", required_argument, NULL, OPT_OMEGA},
                                             {"plane-area", required_argument, NULL, OPT_PLANE},
                                             {"count", required_argument, NULL, OPT_COUNT},
                                             {"curve", required_argument, NULL, OPT_CURVE},
                                             {"omega-max", required_argument, NULL, OPT_OMEGA_MAX},
                                             {"per-type", no_argument, NULL, OPT_PER_TYPE},
                                             {"exact", no_argument, NULL, OPT_EXACT},
                                             {"json", no_argument, NULL, OPT_JSON},
                                             {"output", required_argument, NULL, 'o'},
                                             {"help", no_argument, NULL, 'h'},
                                             {NULL, 0, NULL, 0}};
    memset(a, 0, sizeof *a);
    opterr = 0;
    optind = 1;
    int c;
    while ((c = getopt_long(argc, argv, ":ho:", longopts, NULL)) != -1) {
        switch (c) {
        case 'h':
            usage(stdout);
            return FC_EXIT_OK;
        case 'o':
            a->output = optarg;
            break;
        case OPT_SHAPE:
        case OPT_MIXTURE:
        case OPT_LOGNORMAL:
        case OPT_PARTICLES:
        case OPT_FEED:
            if (a->feed_opt) {
                fc_cli_errorf(CMD, "%s and %s: give exactly one feed", feed_opt_name(a->feed_opt),
                              feed_opt_name(c));
                return FC_EXIT_USAGE;
            }
            a->feed_opt = c;
            a->feed_arg = optarg;
            break;
        case OPT_OMEGA:
            if (!fc_cli_parse_double(CMD, "--omega", optarg, &a->omega))
                return FC_EXIT_USAGE;
            a->has_omega = 1;
            break;
        case OPT_PLANE:
            if (!fc_cli_parse_double(CMD, "--plane-area", optarg, &a->plane_area))
                return FC_EXIT_USAGE;
            a->has_plane = 1;
            break;
        case OPT_COUNT:
            if (!fc_cli_parse_double(CMD, "--count", optarg, &a->count))
                return FC_EXIT_USAGE;
            a->has_count = 1;
            break;
        case OPT_CURVE:
            if (!fc_cli_parse_size(CMD, "--curve", optarg, 1000000, &a->curve))
                return FC_EXIT_USAGE;
            if (a->curve < 2) {
                fc_cli_errorf(CMD, "--curve: %llu points: give at least 2", a->curve);
                return FC_EXIT_INVALID;
            }
            break;
        case OPT_OMEGA_MAX:
            if (!fc_cli_parse_double(CMD, "--omega-max", optarg, &a->omega_max))
                return FC_EXIT_USAGE;
            a->has_omega_max = 1;
            break;
        case OPT_PER_TYPE:
            a->per_type = 1;
            break;
        case OPT_EXACT:
            a->exact = 1;
            break;
        case OPT_JSON:
            a->json = 1;
            break;
        case ':':
            fc_cli_errorf(CMD, "option %s needs a value (see feedcov predict --help)",
                          argv[optind - 1]);
            return FC_EXIT_USAGE;
        default:
            fc_cli_bad_option(CMD, longopts, argv[optind - 1]);
            return FC_EXIT_USAGE;
        }
    }
    if (optind < argc) {
        fc_cli_errorf(CMD, "unexpected argument '%s' (see feedcov predict --help)", argv[optind]);
        return FC_EXIT_USAGE;
    }
    return check_args(a);
}

/* One feed, the finite plane's two values together, omegas in their domain. Returns -1 to
 * go on, else an exit code. */
static int check_args(const predict_args *a)
{
    if (!a->feed_opt) {
        fc_cli_errorf(CMD, "no feed given: use one of --shape-factor, --mixture, --lognormal, "
                           "--particles, --feed (see feedcov predict --help)");
        return FC_EXIT_USAGE;
    }
    if (a->has_plane != a->has_count) {
        fc_cli_errorf(CMD, "--plane-area and --count go together");
        return FC_EXIT_USAGE;
    }
    if (a->has_omega && a->omega < 0.0) {
        fc_cli_errorf(CMD, "--omega: %g is negative: the deposition ratio must be >= 0", a->omega);
        return FC_EXIT_INVALID;
    }
    if (a->has_omega_max && !(a->omega_max > 0.0)) {
        fc_cli_errorf(CMD, "--omega-max: %g must be > 0", a->omega_max);
        return FC_EXIT_INVALID;
    }
    if (a->has_omega_max && !a->curve) {
        fc_cli_errorf(CMD, "--omega-max needs --curve N");
        return FC_EXIT_USAGE;
    }
    return -1;
}

/* Prefixes err's message with `prefix: ` (the message is copied first: never format a
 * buffer into itself). Returns st. */
static fc_status prefix_error(fc_error *err, fc_status st, const char *prefix)
{
    char inner[FC_ERROR_MAX];
    snprintf(inner, sizeof inner, "%s", err->msg);
    return fc_error_set(err, st, "%s: %s", prefix, inner);
}

/* Builds the feed named on the command line; describes it in desc. */
static fc_status load_feed(const predict_args *a, fc_feed **feed, char *desc, size_t desc_len,
                           fc_error *err)
{
    fc_status st;
    /* the file's name in messages and in the feed's description */
    const char *shown = strcmp(a->feed_arg, "-") == 0 ? "standard input" : a->feed_arg;
    switch (a->feed_opt) {
    case OPT_SHAPE: {
        double s;
        if (!fc_cli_number(a->feed_arg, &s))
            return fc_error_set(err, FC_EINVAL, "--shape-factor: '%s' is not a finite number",
                                a->feed_arg);
        st = fc_feed_identical(s, feed, err);
        if (st != FC_OK)
            return prefix_error(err, st, "--shape-factor");
        snprintf(desc, desc_len, "identical particles, shape factor %g", s);
        return FC_OK;
    }
    case OPT_LOGNORMAL: {
        double p[4];
        const char *s = a->feed_arg;
        for (int i = 0; i < 4; i++) {
            char field[64];
            size_t len = strcspn(s, ",");
            int ok = len < sizeof field && (s[len] == '\0') == (i == 3);
            if (ok) {
                memcpy(field, s, len);
                field[len] = '\0';
                ok = fc_cli_number(field, &p[i]);
            }
            if (!ok)
                return fc_error_set(err, FC_EINVAL,
                                    "--lognormal: '%s' is not four comma-separated finite "
                                    "numbers MU_A,SIGMA_A,MU_S,SIGMA_S",
                                    a->feed_arg);
            s += len + 1;
        }
        st = fc_feed_lognormal(p[0], p[1], p[2], p[3], NULL, feed, err);
        if (st != FC_OK)
            return prefix_error(err, st, "--lognormal");
        snprintf(desc, desc_len, "lognormal: ln A ~ N(%g, %g^2), ln(s-1) ~ N(%g, %g^2)", p[0], p[1],
                 p[2], p[3]);
        return FC_OK;
    }
    case OPT_MIXTURE: {
        fc_csv_column spec[3] = {{"k", 1, 0.0, 0}, {"area", 1, 0.0, 1}, {"perimeter", 1, 0.0, 1}};
        double *col[3];
        size_t n;
        st = fc_csv_read(a->feed_arg, 3, spec, NULL, col, &n, err);
        if (st != FC_OK)
            return st;
        st = fc_feed_mixture(n, col[0], col[1], col[2], NULL, feed, err);
        for (int i = 0; i < 3; i++)
            free(col[i]);
        if (st != FC_OK)
            return prefix_error(err, st, shown);
        snprintf(desc, desc_len, "mixture of %zu types from %s", n, shown);
        return FC_OK;
    }
    case OPT_PARTICLES: {
        double *col[3];
        size_t n;
        st = fc_particles_read(a->feed_arg, NULL, col, &n, err);
        if (st != FC_OK)
            return st;
        st = fc_feed_empirical(n, col[0], col[1], col[2], NULL, feed, err);
        for (int i = 0; i < 3; i++)
            free(col[i]);
        if (st != FC_OK)
            return prefix_error(err, st, shown);
        snprintf(desc, desc_len, "%zu measured particles from %s%s", n, shown,
                 col[2] ? ", weighted" : "");
        return FC_OK;
    }
    default: {
        char name[200];
        st = fc_feed_read_json(a->feed_arg, NULL, feed, name, sizeof name, err);
        if (st != FC_OK)
            return st;
        snprintf(desc, desc_len, "%s feed \"%s\" from %s",
                 fc_feed_kind_name(fc_feed_get_kind(*feed)), name, shown);
        return FC_OK;
    }
    }
}

static cJSON *point_json(const fc_point *p)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "omega", p->omega);
    cJSON_AddNumberToObject(o, "rho_free", p->rho_free);
    cJSON_AddNumberToObject(o, "rho_stick", p->rho_stick);
    cJSON_AddNumberToObject(o, "n_free", p->n_free);
    cJSON_AddNumberToObject(o, "n_stick", p->n_stick);
    return o;
}

static void print_point_rows(FILE *fp, const fc_point *p)
{
    fprintf(fp, "    rho_free            %10.4f %%   of the plane covered by free particles\n",
            100.0 * p->rho_free);
    fprintf(fp, "    rho_stick           %10.4f %%   covered by the bottom layer (sticking)\n",
            100.0 * p->rho_stick);
    fprintf(fp, "    n_free              %10.4f %%   of fed particles come out free\n",
            100.0 * p->n_free);
    fprintf(fp, "    n_stick             %10.4f %%   of fed particles stick (bottom layer)\n",
            100.0 * p->n_stick);
}

/* One prediction in the making: the feed and every figure asked for. */
typedef struct predict_run {
    const predict_args *a;
    fc_feed *feed;
    char desc[512];
    size_t ntypes;
    fc_prediction pr;
    fc_point at, fin; /* at --omega, on the finite plane */
    fc_point *curve;
    double *per_free, *per_stick, *per_nfree; /* --per-type, at omega_opt */
} predict_run;

static void predict_run_free(predict_run *r)
{
    fc_feed_free(r->feed);
    free(r->curve);
    free(r->per_free);
    free(r->per_stick);
    free(r->per_nfree);
}

/* The curve of a.curve points from 0 to --omega-max (default 4 omega_opt). */
static fc_status predict_curve(predict_run *r, fc_error *err)
{
    const predict_args *a = r->a;
    double wmax = a->has_omega_max ? a->omega_max : 4.0 * r->pr.omega_opt;
    double *om = malloc(a->curve * sizeof *om);
    r->curve = malloc(a->curve * sizeof *r->curve);
    fc_status st;
    if (!om || !r->curve) {
        st = fc_error_set(err, FC_ENOMEM, "out of memory for the curve");
    } else {
        for (size_t i = 0; i < a->curve; i++) {
            /* wmax i / (N - 1), without overflow when wmax is near DBL_MAX */
            double x = wmax * (double)i;
            om[i] = isfinite(x) ? x / (double)(a->curve - 1)
                                : wmax * ((double)i / (double)(a->curve - 1));
        }
        st = fc_predict_curve(r->feed, a->curve, om, r->curve, err);
    }
    free(om);
    return st;
}

/* Every type's values at omega_opt (discrete feeds of at most 1000 types). */
static fc_status predict_per_type(predict_run *r, fc_error *err)
{
    fc_feed_kind kind = fc_feed_get_kind(r->feed);
    size_t n = r->ntypes;
    if (kind == FC_FEED_LOGNORMAL || n > 1000)
        return fc_error_set(err, FC_EINVAL,
                            "--per-type needs a feed of at most 1000 discrete types (this one "
                            "is %s with %zu)",
                            fc_feed_kind_name(kind), n);
    r->per_free = malloc(n * sizeof(double));
    r->per_stick = malloc(n * sizeof(double));
    r->per_nfree = malloc(n * sizeof(double));
    if (!r->per_free || !r->per_stick || !r->per_nfree)
        return fc_error_set(err, FC_ENOMEM, "out of memory");
    return fc_predict_types_at(r->feed, r->pr.omega_opt, r->per_free, r->per_stick, r->per_nfree,
                               err);
}

/* The feed and every figure asked for. */
static fc_status predict_all(predict_run *r, fc_error *err)
{
    const predict_args *a = r->a;
    fc_status st = load_feed(a, &r->feed, r->desc, sizeof r->desc, err);
    if (st != FC_OK)
        return st;
    r->ntypes = fc_feed_ntypes(r->feed);
    fc_predict_options popt;
    fc_predict_options_default(&popt);
    popt.exact = a->exact;
    st = fc_predict(r->feed, &popt, &r->pr, err);
    if (st == FC_OK && a->has_omega)
        st = fc_predict_at(r->feed, a->omega, &r->at, err);
    if (st == FC_OK && a->has_plane)
        st = fc_predict_finite(r->feed, a->plane_area, a->count, &r->fin, err);
    if (st == FC_OK && a->curve)
        st = predict_curve(r, err);
    if (st == FC_OK && a->per_type)
        st = predict_per_type(r, err);
    return st;
}

/* The JSON output to fp. Returns 1, or 0 when out of memory. */
static int write_json(const predict_run *r, FILE *fp)
{
    const predict_args *a = r->a;
    const fc_prediction *pr = &r->pr;
    cJSON *root = cJSON_CreateObject();
    cJSON *fj = cJSON_AddObjectToObject(root, "feed");
    cJSON_AddStringToObject(fj, "kind", fc_feed_kind_name(fc_feed_get_kind(r->feed)));
    cJSON_AddStringToObject(fj, "description", r->desc);
    cJSON_AddNumberToObject(fj, "ntypes", (double)r->ntypes);
    cJSON_AddNumberToObject(fj, "mean_area", fc_feed_mean_area(r->feed));
    cJSON_AddNumberToObject(fj, "mean_perimeter", fc_feed_mean_perimeter(r->feed));
    cJSON_AddNumberToObject(fj, "mean_shape_factor", fc_feed_mean_shape_factor(r->feed));
    cJSON_AddNumberToObject(root, "omega_opt", pr->omega_opt);
    cJSON_AddNumberToObject(root, "rho_free_max", pr->rho_free_max);
    cJSON_AddNumberToObject(root, "rho_stick_max", pr->rho_stick_max);
    cJSON_AddNumberToObject(root, "rho_stick_at_opt", pr->at_opt.rho_stick);
    cJSON_AddNumberToObject(root, "n_free_at_opt", pr->at_opt.n_free);
    cJSON_AddNumberToObject(root, "n_stick_at_opt", pr->at_opt.n_stick);
    cJSON_AddNumberToObject(root, "n_local_maxima", pr->n_local_maxima);
    if (a->has_omega) {
        cJSON_AddNumberToObject(root, "omega", r->at.omega);
        cJSON_AddNumberToObject(root, "rho_free", r->at.rho_free);
        cJSON_AddNumberToObject(root, "rho_stick", r->at.rho_stick);
        cJSON_AddNumberToObject(root, "n_free", r->at.n_free);
        cJSON_AddNumberToObject(root, "n_stick", r->at.n_stick);
    }
    if (a->has_plane) {
        cJSON *pj = point_json(&r->fin);
        cJSON_AddNumberToObject(pj, "plane_area", a->plane_area);
        cJSON_AddNumberToObject(pj, "count", a->count);
        cJSON_AddItemToObject(root, "finite_plane", pj);
    }
    if (r->curve) {
        cJSON *arr = cJSON_AddArrayToObject(root, "curve");
        for (size_t i = 0; i < a->curve; i++)
            cJSON_AddItemToArray(arr, point_json(&r->curve[i]));
    }
    if (r->per_free) {
        cJSON *arr = cJSON_AddArrayToObject(root, "types");
        for (size_t i = 0; i < r->ntypes; i++) {
            cJSON *t = cJSON_CreateObject();
            cJSON_AddNumberToObject(t, "rho_free_at_opt", r->per_free[i]);
            cJSON_AddNumberToObject(t, "rho_stick_at_opt", r->per_stick[i]);
            cJSON_AddNumberToObject(t, "n_free_at_opt", r->per_nfree[i]);
            cJSON_AddItemToArray(arr, t);
        }
    }
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    if (!text)
        return 0;
    fputs(text, fp);
    fputc('\n', fp);
    free(text);
    return 1;
}

/* The feed and its optimum, as a plant engineer reads them. */
static void write_table_optimum(const predict_run *r, FILE *fp)
{
    const fc_prediction *pr = &r->pr;
    fprintf(fp, "feed: %s\n", r->desc);
    fprintf(fp, "  mean area %.6g, mean perimeter %.6g, area-weighted mean shape factor %.6g\n\n",
            fc_feed_mean_area(r->feed), fc_feed_mean_perimeter(r->feed),
            fc_feed_mean_shape_factor(r->feed));
    fprintf(fp, "  at the optimum feed rate (most free particles)\n");
    fprintf(fp, "    omega_opt           %10.4f %%   particle area fed per plane area\n",
            100.0 * pr->omega_opt);
    fprintf(fp, "    rho_free_max        %10.4f %%   of the plane covered by free particles\n",
            100.0 * pr->rho_free_max);
    fprintf(fp, "    rho_stick_at_opt    %10.4f %%   covered by the bottom layer\n",
            100.0 * pr->at_opt.rho_stick);
    fprintf(fp, "    n_free_at_opt       %10.4f %%   of fed particles come out free\n",
            100.0 * pr->at_opt.n_free);
    fprintf(fp, "  bottom layer at any feed rate (top layers removed)\n");
    fprintf(fp, "    rho_stick_max       %10.4f %%   limit for omega -> infinity\n",
            100.0 * pr->rho_stick_max);
    if (pr->n_local_maxima > 1)
        fprintf(fp, "  note: rho_free has %d local maxima; the highest is shown\n",
                pr->n_local_maxima);
}

/* The text output to fp. */
static void write_table(const predict_run *r, FILE *fp)
{
    const predict_args *a = r->a;
    write_table_optimum(r, fp);
    if (a->has_omega) {
        fprintf(fp, "  at omega = %.6g\n", r->at.omega);
        print_point_rows(fp, &r->at);
    }
    if (a->has_plane) {
        fprintf(fp, "  finite plane: %.17g particles on area %.6g (omega = %.6g)\n", a->count,
                a->plane_area, r->fin.omega);
        print_point_rows(fp, &r->fin);
    }
    if (r->per_free) {
        fprintf(fp, "\n  per type at omega_opt\n    %-6s %12s %12s %12s\n", "type", "rho_free %",
                "rho_stick %", "n_free %");
        for (size_t i = 0; i < r->ntypes; i++)
            fprintf(fp, "    %-6zu %12.4f %12.4f %12.4f\n", i + 1, 100.0 * r->per_free[i],
                    100.0 * r->per_stick[i], 100.0 * r->per_nfree[i]);
    }
    if (r->curve) {
        fprintf(fp, "\n  %12s %12s %12s\n", "omega", "rho_free", "rho_stick");
        for (size_t i = 0; i < a->curve; i++)
            fprintf(fp, "  %12.6g %12.6g %12.6g\n", r->curve[i].omega, r->curve[i].rho_free,
                    r->curve[i].rho_stick);
    }
}

/* The results (JSON or table) to -o or standard output, whole or not at all. Returns an
 * exit code. */
static int write_results(const predict_run *r)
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

int fc_cmd_predict(int argc, char **argv)
{
    predict_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0)
        return rc;
    fc_cli_paths ps = {0}; /* the output must not replace the feed's file */
    fc_cli_paths_add(&ps, "-o", a.output, 0, 0);
    if (a.feed_opt == OPT_MIXTURE || a.feed_opt == OPT_PARTICLES || a.feed_opt == OPT_FEED)
        fc_cli_paths_add(&ps, feed_opt_name(a.feed_opt), a.feed_arg, 0, 1);
    if ((rc = fc_cli_paths_check(CMD, &ps)) != 0)
        return rc;
    predict_run r;
    memset(&r, 0, sizeof r);
    r.a = &a;
    fc_error err = {{0}};
    fc_status st = predict_all(&r, &err);
    rc = st == FC_OK ? write_results(&r) : fc_cli_fail(CMD, st, &err);
    predict_run_free(&r);
    return rc;
}
