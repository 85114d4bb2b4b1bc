/* demo.h -- `plc demo`: the reference moves of MODEL.md (thesis 9.6) run headless with the
 * whole application (the task table's programs) on the twin (its I/O driver "twin", as `plc
 * run` runs it), commanded through Main1's handshake as an HMI would (plc_client.h
 * transactions), on the emulated X20CP1486 timeline. A tool acting from outside the PLC,
 * beside the twin's commissioning experiments. */
#ifndef TWIN_DEMO_H
#define TWIN_DEMO_H

#include <stdint.h>

#define DEMO_AXES 4
#define DEMO_SEGMENTS_MAX 8

/* One measured motion (a move or the circle jog): the figures of the JSON object. */
typedef struct DemoFigures {
    char move[24];                 /* thesis-80, ... */
    int ff;                        /* ModelFfSource of the move */
    int reached;                   /* Main1 back in STATE_WAIT, no error, actual TCP at the target */
    int in_workspace;              /* every actual TCP of the motion inside the workspace */
    double final_error_m;          /* |target - FK(actual)| after the settle time */
    double max_pos_error_m, rms_pos_error_m; /* FK(set angles at the drives) vs FK(actual angles) */
    double peak_torque_nm[DEMO_AXES];  /* |the plant's motor torque| */
    double peak_speed_rad_s[DEMO_AXES];/* |the plant's motor speed| */
    double rms_ff_error_nm[DEMO_AXES]; /* the drives' feed-forward (Fig. 6.4 torque_feed: the
                                        * torque_load sent + the drive's parameter terms) vs
                                        * the plant's inverse dynamics */
    double duration_s;             /* the motion window: from the command until the set
                                    * positions at the drives stop changing (12.2's delay
                                    * included); the error figures are over this window, the
                                    * peaks also over the 0.1 s at rest after it */
    long samples;                  /* bus cycles of the window */
    double wall_s;                 /* host seconds the motion window took (a figure of this
                                    * host, printed with --speed only: not deterministic) */
    double cpu_s;                  /* CPU seconds of this process in the window (--speed) */
} DemoFigures;

typedef struct DemoOptions {
    const char *move;              /* thesis-80 | thesis-100 | thesis-160 | thesis-circle | tour */
    int ff;                        /* ModelFfSource, or -1: the 9.6 choice of each move */
    const char *config;            /* the task table (default tasks/tasks.cfg) */
    const char *plant;             /* the true robot, or NULL (the table's, else MODEL.md's) */
    int profile;                   /* print the profile table (stdout, after the JSON) */
    int speed;                     /* add the host time and emulated / real speed to the JSON */
    const char *record;            /* an LCM event log of every class-#1 cycle ([service lcm],
                                    * services/lcm/README.md), or NULL */
} DemoOptions;

typedef struct DemoResult {
    DemoFigures seg[DEMO_SEGMENTS_MAX];
    int nseg;
    uint64_t overruns;             /* cycle-time violations of the run */
    double emulated_s;             /* the run's emulated time */
    double wall_s;                 /* host seconds of the run (plc_emulate_run) */
    char error[1024];              /* "" or why the sequence failed (a refusal, a timeout) */
} DemoResult;

/* The move names plc demo takes, NULL-terminated. */
extern const char *const demo_moves[];

/* Runs o->move; 0 with *r filled (r->error says when the sequence failed), or -1 with
 * r->error when the run could not start (a table or plant file refused, an unknown move). */
int demo_run(const DemoOptions *o, DemoResult *r);

#endif
