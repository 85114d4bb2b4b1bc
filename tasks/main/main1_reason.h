/* main1_reason.h -- why Main1 refused a command or stopped: the code in Main1.reply.code
 * (beside the text in .reason) and Main1.status.message_code (beside .message). Clients and
 * tests compare codes, never sentences; the text adds the numbers. One list for Main1, the
 * command queue and every client (tasks/main/command_table.c names them). */
#ifndef MAIN1_REASON_H
#define MAIN1_REASON_H

#include "plc_runtime/plc_types.h"

typedef enum MainReason {
    REASON_NONE = 0,            /* accepted (or no message) */
    REASON_UNKNOWN_COMMAND = 1, /* the code is no MainCommandCode */
    REASON_BAD_ARGUMENT = 2,    /* a field not finite or outside its range (command table) */
    REASON_BUSY = 3,            /* another motion runs: stop it first */
    REASON_NOT_IN_WAIT = 4,     /* the command is taken in STATE_WAIT only */
    REASON_MOTORS_OFF = 5,      /* MOTORS_ON first */
    REASON_RESET_FIRST = 6,     /* STATE_ERROR, an axis error or a workspace refusal waits */
    REASON_WORKSPACE = 7,       /* the path, or a safe stop from it, leaves the workspace */
    REASON_PATH = 8,            /* the path cannot be planned or sampled (too close, 0 radius) */
    REASON_FEED_FORWARD = 9,    /* the drives' Fig. 6.4 parameters are not in force / refused */
    REASON_SAFE_STOP = 10,      /* the drives' quick-stop decelerations are unknown or differ */
    REASON_NOT_AT_REST = 11,    /* the command is taken at rest only */
    REASON_PARAM_REFUSED = 12,  /* ParamCheck refused the parameter set (its reason in text) */
    REASON_TIMEOUT = 13,        /* an answer given later did not come in its time */
    REASON_AXIS_ORDER = 14,     /* 8.3: axis 1 first (its brake releases axes 1-3), then 2-4 */
    REASON_NOT_JOGGING = 15,    /* JOG_SPEED without a jog, or while it stops */
    REASON_ERROR = 16,          /* status only: ErrorHandling stopped the axes (text says why) */
    REASON_MOTORS_FAILED = 17,  /* status only: a motor start step failed (the axis' message) */
    REASON_QUEUE_FULL = 18,     /* the command queue (runtime side) holds its maximum */
    REASON_NO_ANSWER = 19,      /* client side: no answer within the client's time-out */
    REASON_COUNT = 20
} MainReason;

extern const PlcType main_reason_type;
/* "WORKSPACE" for REASON_WORKSPACE; "?" outside the list. */
const char *main_reason_name(int code);

#endif
