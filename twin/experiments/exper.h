/* exper.h -- the chapter-9 commissioning experiments on the digital twin (thesis 9.1-9.5):
 * each commands axis 1's drive over the bus frame (drive/drive_frame.h) as the thesis' NC
 * Test did, measures only through the drive (s_act, v_act, torque_act, lag_error) and reports
 * what it found beside the plant's own value. Commissioning code, not cyclic PLC code. */
#ifndef EXPER_H
#define EXPER_H

#include <stdio.h>

#include "twin/drive_params.h"
#include "twin/robot_plant.h"

#define EXPER_KEYS_MAX 12
#define EXPER_ERR_MAX 256

/* One experiment's outcome: keys with the measured value and the plant's truth (NAN: the
 * plant has no such value), plus figures that have no truth (lag errors, ratios). */
typedef struct ExperResult {
    const char *experiment;
    int n;
    const char *key[EXPER_KEYS_MAX];
    double measured[EXPER_KEYS_MAX];
    double truth[EXPER_KEYS_MAX];
    int nfig;
    const char *fig_key[EXPER_KEYS_MAX];
    double fig[EXPER_KEYS_MAX];
    char why[EXPER_ERR_MAX];   /* the reason when an experiment returns -1 */
} ExperResult;

/* What an experiment runs on: the drive table and the true robot (as read and validated);
 * ctrl is the controller's parameter set (MODEL.md's: the commissioning engineer's model). */
typedef struct ExperSetup {
    DriveParamSet dp;
    PlantParams pp;
    RobotParameter ctrl;
} ExperSetup;

typedef int (*ExperFn)(const ExperSetup *s, ExperResult *r);

/* The experiments by name (thesis numbering in exper.c). NULL for an unknown name. */
ExperFn exper_find(const char *name);
/* The names, NULL-terminated, for the usage text. */
extern const char *const exper_names[];
/* Runs NAME: 0, or -1 with r->why. */
int exper_run(const char *name, const ExperSetup *s, ExperResult *r);
/* One JSON object {"experiment": NAME, "measured": {...}, "true": {...}, "figures": {...}}. */
void exper_print_json(FILE *f, const ExperResult *r);
/* The value of KEY in r->measured / r->truth (NAN when absent): for tests. */
double exper_measured(const ExperResult *r, const char *key);
double exper_true(const ExperResult *r, const char *key);
double exper_figure(const ExperResult *r, const char *key);

/* The experiments (each fills r, returns 0 or -1 with r->why). */
int exper_torque_constant(const ExperSetup *s, ExperResult *r); /* 9.1 */
int exper_coulomb(const ExperSetup *s, ExperResult *r);         /* 9.2, eqs. 46-48 */
int exper_speed_friction(const ExperSetup *s, ExperResult *r);  /* 9.3, eq. 49 */
int exper_acceleration(const ExperSetup *s, ExperResult *r);    /* 9.4.1, eq. 50 */
int exper_varying_acceleration(const ExperSetup *s, ExperResult *r); /* 9.4.2 */
int exper_step(const ExperSetup *s, ExperResult *r);            /* 9.5 */
int exper_feedforward(const ExperSetup *s, ExperResult *r);     /* issue 8: the 80 m/s^2 move */
int exper_identify(const ExperSetup *s, ExperResult *r);        /* all fits at once */

/* `plc experiment NAME [--plant FILE] [--drive FILE]`: argv[0] = "experiment". Exit status
 * 0, or 1 with a message on stderr (bad name, bad option, bad file, failed experiment). */
int plc_experiment_main(int argc, char **argv);

#endif
