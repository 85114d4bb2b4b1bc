/* app_params.h -- the application's parameter set in the process image: Main1.param (the
 * set in force, RETAIN, tasks/model_interface.h), a new set written by a client as one
 * transaction into Main1.param_request (with a new counter), checked by robot_param_validate
 * in the low-priority program ParamCheck (class #8: the validator takes ~7 ms, never in
 * class #1), and applied whole by Main1 at rest on a PARAM_SET command (app_params_apply). */
#ifndef APP_PARAMS_H
#define APP_PARAMS_H

#include <stddef.h>
#include <stdint.h>

#include "plc_runtime/plc_api.h"
#include "robot/robot_param.h"
#include "tasks/main/param_ff.h"
#include "tasks/model_interface.h"

#define APP_PARAM_REQUEST_PV "Main1.param_request"   /* external: declared by the client */
#define APP_PARAM_VERDICT_PV "ParamCheck.verdict"
#define APP_PARAM_TEXT_MAX 80
#define APP_PARAM_CHECK_TIMEOUT_S 2.0   /* s: ParamCheck answers within 4 of its 500 ms cycles */

typedef struct AppParamRequest {
    uint32_t counter;          /* UDINT: a new value is a new set */
    uint32_t reserved;
    RobotParameter P;
} AppParamRequest;

typedef struct AppParamVerdict {
    uint32_t counter;          /* the request counter this verdict is for */
    uint8_t ok;                /* BOOL: robot_param_validate accepted it */
    char reason[APP_PARAM_TEXT_MAX]; /* STRING[79]: "section.key: reason" */
    uint8_t ff_ok;             /* BOOL: ff holds the set's Fig. 6.4 values (param_ff_compute) */
    ParamFf ff;                /* computed with the check, in class #8: Main1 takes them with
                                * the set instead of computing them in its class-#1 cycle */
} AppParamVerdict;

extern const PlcType app_param_request_type, app_param_verdict_type;

/* The validator ParamCheck runs: by default robot_param_validate (params/param_validate.h),
 * why = "section.key: reason"; a test may put another in (set before the runtime starts,
 * NULL restores the default). 0 accepts; else why names the field. */
typedef int (*AppParamValidator)(const RobotParameter *P, char *why, size_t len);
void app_params_set_validator(AppParamValidator fn);
/* The validator in force (the one ParamCheck runs), for a set that came another way: the
 * RETAIN restore of Main1.param. 0 accepts; else why names the field. */
int app_params_validate(const RobotParameter *P, char *why, size_t len);
extern const PlcProgram param_check_program;   /* "ParamCheck" */

/* Main1's part, class #1: where a PARAM_SET command stands. */
typedef enum AppParamResult {
    APP_PARAM_WAITING = 0,     /* the verdict for this counter has not come yet */
    APP_PARAM_APPLIED = 1,
    APP_PARAM_REFUSED = 2      /* *reason says why; nothing changed */
} AppParamResult;

/* Copies the checked set whole into *param (generation + 1) when the verdict for the
 * request's current counter is OK (its Fig. 6.4 values are then v->ff, v->ff_ok); refuses when it is not, or when the request is gone or
 * changed. Constant work (one struct copy). reason: APP_PARAM_TEXT_MAX bytes. */
AppParamResult app_params_apply(const AppParamRequest *rq, const AppParamVerdict *v,
                                uint32_t counter, ModelParamSet *param, char *reason);

#endif
