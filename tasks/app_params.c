/* app_params.c -- the parameter set's check (ParamCheck, class #8) and apply (Main1, class
 * #1); app_params.h. */
#include "tasks/app_params.h"
#include "params/param_validate.h"

#include <stdio.h>
#include <string.h>


static const PlcType values = PLC_ARRAY_TYPE(&plc_type_lreal, DELTA_PARAM_COUNT);
static const PlcType text = PLC_STRING_TYPE(APP_PARAM_TEXT_MAX - 1);

static const PlcMember request_members[] = {
    PLC_MEMBER(AppParamRequest, counter, &plc_type_udint, ""),
    PLC_MEMBER(AppParamRequest, reserved, &plc_type_udint, ""),
    PLC_MEMBER(AppParamRequest, P, &values, ""),
};
const PlcType app_param_request_type = PLC_STRUCT_TYPE(AppParamRequest, request_members, PLC_COUNT(request_members));

static const PlcType axes = PLC_ARRAY_TYPE(&plc_type_lreal, 4);
static const PlcMember ff_members[] = {
    PLC_MEMBER(ParamFf, torque_load, &axes, "N m"),
    PLC_MEMBER(ParamFf, kv_torque, &axes, "N m s/rad"),
    PLC_MEMBER(ParamFf, inertia, &axes, "kg m^2"),
    PLC_MEMBER(ParamFf, torque_pos, &axes, "N m"),
    PLC_MEMBER(ParamFf, torque_neg, &axes, "N m"),
};
static const PlcType ff_type = PLC_STRUCT_TYPE(ParamFf, ff_members, PLC_COUNT(ff_members));

static const PlcMember verdict_members[] = {
    PLC_MEMBER(AppParamVerdict, counter, &plc_type_udint, ""),
    PLC_MEMBER(AppParamVerdict, ok, &plc_type_bool, ""),
    PLC_MEMBER(AppParamVerdict, reason, &text, ""),
    PLC_MEMBER(AppParamVerdict, ff_ok, &plc_type_bool, ""),
    PLC_MEMBER(AppParamVerdict, ff, &ff_type, ""),
};
const PlcType app_param_verdict_type = PLC_STRUCT_TYPE(AppParamVerdict, verdict_members, PLC_COUNT(verdict_members));

AppParamResult app_params_apply(const AppParamRequest *rq, const AppParamVerdict *v,
                                uint32_t counter, ModelParamSet *param, char *reason)
{
    if (!rq || !v) {
        snprintf(reason, APP_PARAM_TEXT_MAX, "parameter set: no request variable or no ParamCheck");
        return APP_PARAM_REFUSED;
    }
    if (rq->counter != counter) {
        snprintf(reason, APP_PARAM_TEXT_MAX, "parameter set: the request changed before it was applied");
        return APP_PARAM_REFUSED;
    }
    if (v->counter != counter)
        return APP_PARAM_WAITING;
    if (!v->ok) {
        snprintf(reason, APP_PARAM_TEXT_MAX, "parameter set refused: %.56s", v->reason);
        return APP_PARAM_REFUSED;
    }
    param->P = rq->P;
    param->generation++;
    reason[0] = '\0';
    return APP_PARAM_APPLIED;
}

/* robot_param_validate with its error as one line naming the field. */
static int validate_default(const RobotParameter *P, char *why, size_t len)
{
    ParseError err;
    if (robot_param_validate(P, &err) == 0)
        return 0;
    if (err.key[0])
        snprintf(why, len, "%s.%s: %s", err.section, err.key, err.reason);
    else
        snprintf(why, len, "%s", err.reason);
    return -1;
}

static AppParamValidator validator = validate_default;

void app_params_set_validator(AppParamValidator fn)
{
    validator = fn ? fn : validate_default;
}

int app_params_validate(const RobotParameter *P, char *why, size_t len)
{
    return validator(P, why, len);
}

/* --- ParamCheck: class #8 ---------------------------------------------------------- */

typedef struct ParamCheck {
    int pv_request;
    AppParamVerdict *verdict;
} ParamCheck;

static ParamCheck check = {-1, NULL};

static int check_init(PlcContext *ctx, void *user)
{
    ParamCheck *c = user;
    void *w;
    int h = plc_pv_declare_typed(ctx, APP_PARAM_VERDICT_PV, &app_param_verdict_type, "", 0, NULL);
    if (h < 0 || plc_pv_edit(ctx, h, &app_param_verdict_type, &w) != 0)
        return -1;
    c->verdict = w;
    c->pv_request = plc_pv_find(ctx, APP_PARAM_REQUEST_PV);
    if (c->pv_request < 0)
        plc_log(ctx, PLC_LOG_INFO, "ParamCheck: no %s (no client declared it): no parameter "
                "sets are taken", APP_PARAM_REQUEST_PV);
    return 0;
}

/* Not real-time work: one validation (~7 ms) when a new request arrived, in class #8, and
 * for an accepted set its Fig. 6.4 values (~11,000 instructions that were Main1's once). */
static void check_cyclic(PlcContext *ctx, void *user)
{
    ParamCheck *c = user;
    const void *v;
    if (c->pv_request < 0 || plc_pv_view(ctx, c->pv_request, &app_param_request_type, &v) != 0)
        return;
    const AppParamRequest *rq = v;
    if (rq->counter == c->verdict->counter)
        return;
    char why[APP_PARAM_TEXT_MAX] = "";
    c->verdict->ok = validator(&rq->P, why, sizeof why) == 0;
    memcpy(c->verdict->reason, c->verdict->ok ? "" : why, c->verdict->ok ? 1 : sizeof why);
    c->verdict->reason[sizeof c->verdict->reason - 1] = '\0';
    c->verdict->ff_ok = c->verdict->ok && param_ff_compute(&rq->P, &c->verdict->ff) == 0;
    if (!c->verdict->ok)
        memset(&c->verdict->ff, 0, sizeof c->verdict->ff);
    c->verdict->counter = rq->counter;
}

const PlcProgram param_check_program = {"ParamCheck", check_init, check_cyclic, NULL, &check};
