/* feedcov: the command-line program. GPL-3.0-or-later. */
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "cli.h"
#ifdef FC_HAVE_IMAGE
#include "feedcov/image.h"
#endif
#include "feedcov/version.h"

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} command;

static const command COMMANDS[] = {
    {"predict", fc_cmd_predict, "free and sticking coverage of a feed (from a model or sample)"},
    {"fit", fc_cmd_fit, "lognormal fits of a particle sample, their uncertainty, bootstrap"},
    {"simulate", fc_cmd_simulate, "Monte Carlo random deposition, checked against the predictor"},
#ifdef FC_HAVE_IMAGE
    {"measure", fc_cmd_measure, "particles' area and hull perimeter from photos (CSV)"},
    {"analyze", fc_cmd_analyze, "from sample photos to a feeder-capacity report (HTML, JSON)"},
    {"compare", fc_cmd_compare, "batches analysed by feedcov analyze, side by side, with tests"},
    {"belt", fc_cmd_belt, "what a running belt carries, from camera frames, against its feed"},
    {"calibrate", fc_cmd_calibrate, "a camera's lens distortion from chessboard photos (JSON)"},
#endif
};

static void usage(FILE *fp)
{
    fputs("Usage: feedcov COMMAND [OPTIONS]\n"
          "\n"
          "How much of a randomly fed material can a sensor-based sorter see one particle\n"
          "at a time? (Wen, Lohlefink, Rem, Powder Technology 385 (2021) 50-59)\n"
          "\n"
          "Commands:\n",
          fp);
    for (size_t i = 0; i < sizeof COMMANDS / sizeof COMMANDS[0]; i++)
        fprintf(fp, "  %-10s %s\n", COMMANDS[i].name, COMMANDS[i].summary);
    fputs("\n"
          "  feedcov COMMAND --help   options of a command\n"
          "  feedcov --version        version\n"
          "\n"
          "Data go to standard output, messages to standard error.\n"
          "Exit codes: 0 success, 1 internal error, 2 usage, 3 invalid value,\n"
          "4 unreadable input, 5 malformed input, 6 output not written, 7 numerical\n"
          "failure, 8 limit exceeded, 9 not in this build, 10 no particles found (measure,\n"
          "belt), 11 no background (measure, belt), 130 interrupted.\n",
          fp);
}

int main(int argc, char **argv)
{
    /* The library checks every GSL status; GSL must never abort the program. */
    gsl_set_error_handler_off();
#ifdef FC_HAVE_IMAGE
    /* the program owns the process: OpenCV quiet, large images on huge pages */
    (void)fc_image_setup(FC_IMAGE_SETUP_QUIET | FC_IMAGE_SETUP_HUGE_PAGES, 0, NULL);
#endif
    if (argc < 2) {
        usage(stderr);
        return FC_EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "-h") == 0 || strcmp(cmd, "--help") == 0 || strcmp(cmd, "help") == 0) {
        usage(stdout);
        return FC_EXIT_OK;
    }
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "-V") == 0) {
        printf("feedcov %s\n", fc_version());
        return FC_EXIT_OK;
    }
    for (size_t i = 0; i < sizeof COMMANDS / sizeof COMMANDS[0]; i++) {
        if (strcmp(cmd, COMMANDS[i].name) != 0)
            continue;
        /* Interrupted, a command removes its unfinished outputs and exits with 130. */
        fc_cli_signals_install(COMMANDS[i].name);
        int rc = COMMANDS[i].run(argc - 1, argv + 1);
        fc_cli_signals_done();
        return rc;
    }
    fprintf(stderr, "feedcov: unknown command '%s' (see feedcov --help)\n", cmd);
    return FC_EXIT_USAGE;
}
