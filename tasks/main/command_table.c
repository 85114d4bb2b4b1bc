/* command_table.c -- Main1's command table (command_table.h) and the text form's reader.
 * Not cyclic code: clients parse, Main1 takes the binary MainCommand. */
#include "tasks/main/command_table.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define HOME_ACC_DEFAULT 80.0   /* m/s^2: the 9.6 moves' slowest acceleration */

const CommandSpec command_table[] = {
    {CMD_MOTORS_ON, "motors on", "", 0, 0, "",
     "STATE_WAIT (8.3: axis 1 powered and homed first, then axes 2-4)", "now"},
    {CMD_MOTORS_OFF, "motors off", "", 0, 0, "", "at rest", "now"},
    {CMD_AXIS_POWER, "axis on", "AXIS", 1, 1, "1..4",
     "STATE_WAIT, motors off (8.3: axis 1 powered and homed before axes 2-4)", "now"},
    {CMD_HOME, "home", "[ACC]", 0, 1, "m/s^2", "STATE_WAIT, motors on, no refusal waiting", "now"},
    {CMD_MOVE, "move", "X Y Z ACC", 4, 4, "m m m m/s^2",
     "STATE_WAIT, motors on, no refusal waiting (then STATE_CHECK_WORKSPACE)", "now"},
    {CMD_JOG_LINE, "jog line", "DX DY DZ SPEED ACC [PROFILE]", 5, 6, "- - - m/s m/s^2 -",
     "STATE_WAIT, motors on", "now"},
    {CMD_JOG_CIRCLE, "jog circle", "CX CZ SPEED ACC [PROFILE]", 4, 5, "m m rad/s rad/s^2 -",
     "STATE_WAIT, motors on (then STATE_CHECK_WORKSPACE)", "now"},
    {CMD_JOG_SPEED, "jog speed", "SPEED ACC", 2, 2, "m/s|rad/s m/s^2|rad/s^2",
     "STATE_JOGGING", "now"},
    {CMD_STOP, "stop", "", 0, 0, "", "any", "now"},
    {CMD_RESET, "reset", "", 0, 0, "", "any",
     "later while axes still stop (MAIN1_RESET_WAIT_S)"},
    {CMD_FF_SOURCE, "ff", "none|param|dm|exact [SWITCHSPEED]", 0, 1, "m/s|rad/s", "at rest",
     "later when the drives' Fig. 6.4 parameters change (MAIN1_FF_WRITE_TIMEOUT_S)"},
    {CMD_PARAM_SET, "param set", "", 0, 0, "", "at rest in STATE_WAIT",
     "later: ParamCheck's verdict (APP_PARAM_CHECK_TIMEOUT_S)"},
};
const int command_table_count = (int)(sizeof command_table / sizeof command_table[0]);

const CommandSpec *command_spec(int32_t code)
{
    for (int i = 0; i < command_table_count; i++)
        if (command_table[i].code == code)
            return &command_table[i];
    return NULL;
}

int command_starts_motion(int32_t code)
{
    return code == CMD_MOVE || code == CMD_HOME || code == CMD_JOG_LINE || code == CMD_JOG_CIRCLE;
}

/* The spec whose words start line (longest first: "jog line" before "jog"); *rest after. */
static const CommandSpec *match(const char *line, const char **rest)
{
    const CommandSpec *best = NULL;
    size_t best_len = 0;
    for (int i = 0; i < command_table_count; i++) {
        const char *w = command_table[i].words, *p = line;
        while (*w && *p) {   /* words separated by any run of blanks in the line */
            if (*w == ' ') {
                if (*p != ' ' && *p != '\t')
                    break;
                while (*p == ' ' || *p == '\t')
                    p++;
                w++;
            } else if (*w++ != *p++) {
                w = "x";   /* mismatch */
                break;
            }
        }
        if (*w == '\0' && (*p == '\0' || *p == ' ' || *p == '\t') && strlen(command_table[i].words) > best_len) {
            best = &command_table[i];
            best_len = strlen(best->words);
            *rest = p;
        }
    }
    return best;
}

static int ff_source(const char *word, int32_t *ff)
{
    static const char *const names[] = {"none", "param", "dm", "exact"};
    for (int i = 0; i < 4; i++)
        if (strcmp(word, names[i]) == 0) {
            *ff = i;
            return 0;
        }
    return -1;
}

/* The numbers after the words (at most COMMAND_ARGS_MAX + 1 to tell too many). */
static int numbers(const char *rest, const CommandSpec *s, double *v, char *why, size_t len)
{
    int n = 0;
    char *end;
    for (;;) {
        while (*rest == ' ' || *rest == '\t')
            rest++;
        if (*rest == '\0')
            break;
        if (n >= s->nmax) {
            snprintf(why, len, "%s takes %s%s", s->words, s->args[0] ? s->args : "no arguments",
                     s->args[0] ? " (too many)" : "");
            return -1;
        }
        v[n] = strtod(rest, &end);
        if (end == rest || (*end && *end != ' ' && *end != '\t') || !isfinite(v[n])) {
            snprintf(why, len, "%s: '%.20s' is not a finite number (%s)", s->words, rest, s->args);
            return -1;
        }
        rest = end;
        n++;
    }
    if (n < s->nmin) {
        snprintf(why, len, "%s needs %s [%s]", s->words, s->args, s->units);
        return -1;
    }
    return n;
}

int command_parse(const char *line, MainCommand *out, char *why, size_t whylen)
{
    const char *rest = NULL;
    double v[COMMAND_ARGS_MAX] = {0};
    memset(out, 0, sizeof *out);
    while (*line == ' ' || *line == '\t')
        line++;
    const CommandSpec *s = match(line, &rest);
    if (!s) {
        snprintf(why, whylen, "unknown command '%.32s' (help lists them)", line);
        return -1;
    }
    out->code = s->code;
    if (s->code == CMD_FF_SOURCE) {   /* a word, then a number */
        char word[16] = "";
        while (*rest == ' ' || *rest == '\t')
            rest++;
        size_t k = 0;
        for (; rest[k] && rest[k] != ' ' && rest[k] != '\t' && k + 1 < sizeof word; k++)
            word[k] = rest[k];
        if (ff_source(word, &out->ff) != 0) {
            snprintf(why, whylen, "ff: '%s' is not none, param, dm or exact", word);
            return -1;
        }
        rest += k;
    }
    int n = numbers(rest, s, v, why, whylen);
    if (n < 0)
        return -1;
    switch (s->code) {
    case CMD_HOME:
        out->acc = n ? v[0] : HOME_ACC_DEFAULT;
        break;
    case CMD_MOVE:
        memcpy(out->target, v, sizeof out->target);
        out->acc = v[3];
        break;
    case CMD_JOG_LINE:
        memcpy(out->dir, v, sizeof out->dir);
        out->speed = v[3];
        out->acc = v[4];
        out->profile = (int32_t)v[5];
        break;
    case CMD_JOG_CIRCLE:
        out->centre[0] = v[0];
        out->centre[2] = v[1];
        out->speed = v[2];
        out->acc = v[3];
        out->profile = (int32_t)v[4];
        break;
    case CMD_AXIS_POWER:
        out->axis = (int32_t)v[0];
        if ((double)out->axis != v[0]) {
            snprintf(why, whylen, "axis on: '%g' is not an axis number 1..4", v[0]);
            return -1;
        }
        break;
    case CMD_JOG_SPEED:
        out->speed = v[0];
        out->acc = v[1];
        break;
    case CMD_FF_SOURCE:
        out->switchspeed = v[0];
        break;
    default:
        break;
    }
    return 0;
}
