/* exper_cli.c -- `plc experiment NAME [--plant FILE] [--drive FILE]`: reads the drive table and
 * the true robot, runs one experiment on the twin and prints its JSON object. plc_main.c
 * dispatches here; the runtime core never includes twin/. */
#include <stdio.h>
#include <string.h>

#include "twin/experiments/exper.h"

#ifndef EXPER_DEFAULT_DRIVE_PARAMS
#define EXPER_DEFAULT_DRIVE_PARAMS "twin/acopos.params"
#endif

static void usage(FILE *f)
{
    fputs("usage: plc experiment NAME [--plant FILE] [--drive FILE]\n"
          "NAME: ", f);
    for (int i = 0; exper_names[i]; i++)
        fprintf(f, "%s%s", i ? ", " : "", exper_names[i]);
    fputs("\n--plant: the true robot (default MODEL.md's, plant_params_default)\n"
          "--drive: the drive table (default " EXPER_DEFAULT_DRIVE_PARAMS ")\n"
          "prints {\"experiment\", \"measured\", \"true\", \"figures\"}; exit 0, or 1 with a message\n",
          f);
}

int plc_experiment_main(int argc, char **argv)
{
    const char *name = NULL, *plant = NULL, *drive = EXPER_DEFAULT_DRIVE_PARAMS;
    for (int i = 1; i < argc; i++) {
        if ((strcmp(argv[i], "--plant") == 0 || strcmp(argv[i], "--drive") == 0)) {
            if (i + 1 >= argc) {
                fprintf(stderr, "plc: experiment: %s needs a FILE\n", argv[i]);
                return 1;
            }
            *(argv[i][2] == 'p' ? &plant : &drive) = argv[i + 1];
            i++;
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] == '-' || name) {
            fprintf(stderr, "plc: experiment: unexpected argument '%s'\n", argv[i]);
            usage(stderr);
            return 1;
        } else {
            name = argv[i];
        }
    }
    if (!name) {
        usage(stderr);
        return 1;
    }
    if (!exper_find(name)) {
        fprintf(stderr, "plc: experiment: unknown experiment '%s'\n", name);
        usage(stderr);
        return 1;
    }
    static ExperSetup s;
    ParseError err;
    char text[PARSE_ERROR_TEXT_MAX];
    if (drive_params_load(drive, &s.dp, &err) != 0) {
        fprintf(stderr, "plc: experiment: drive table: %s\n", parse_error_text(&err, text, sizeof text));
        return 1;
    }
    plant_params_default(&s.pp);
    if (plant && plant_params_load(plant, &s.pp, &err) != 0) {
        fprintf(stderr, "plc: experiment: plant: %s\n", parse_error_text(&err, text, sizeof text));
        return 1;
    }
    robot_param_default(&s.ctrl); /* the engineer's model: MODEL.md's set */
    static ExperResult r;
    if (exper_run(name, &s, &r) != 0) {
        fprintf(stderr, "plc: experiment %s: %s\n", name, r.why);
        return 1;
    }
    exper_print_json(stdout, &r);
    return 0;
}
