/* command_table.h -- the command table of Main1 (tasks/README.md, "Commands"): each command's
 * code, its words in the text form, its fields with units, and the states that take it. The
 * one list the console, plcctl, the HMI and the documentation use; Main1 (Main1.c) enforces
 * the states and answers with a MainReason. */
#ifndef COMMAND_TABLE_H
#define COMMAND_TABLE_H

#include <stddef.h>

#include "tasks/main/main1_interface.h"

#define COMMAND_ARGS_MAX 6

typedef struct CommandSpec {
    int32_t code;                   /* MainCommandCode */
    const char *words;              /* "move", "jog line": the text form's leading words */
    const char *args;               /* "X Y Z ACC": fields in order, [optional] at the end */
    int nmin, nmax;                 /* numbers taken */
    const char *units;              /* "m m m m/s^2" */
    const char *accepted_in;        /* the states (and conditions) Main1 takes it in */
    const char *answered;           /* "now", or when it is answered later */
} CommandSpec;

extern const CommandSpec command_table[];
extern const int command_table_count;

/* The spec of code, or NULL. */
const CommandSpec *command_spec(int32_t code);
/* 1 for the commands that start a motion (MOVE, HOME, JOG_LINE, JOG_CIRCLE): Main1 checks
 * their safe stop, STATE_CHECK_WORKSPACE or REF_CHANGE follows their acceptance. */
int command_starts_motion(int32_t code);
/* A text command ("move -0.1 -0.75 0.3 80") into *out (counter, client, request 0): 0, or
 * -1 with why naming what was wrong (unknown words, a missing or non-finite number, an
 * unknown feed-forward source). Only the form and finiteness are checked here; ranges and
 * states are Main1's, answered with their code. */
int command_parse(const char *line, MainCommand *out, char *why, size_t whylen);

#endif
