/* Main1.c -- Main1 (Main1.h): each cycle it reads the axes (actual TCP by FK), obeys
 * ErrorHandling's stop, runs the motor sequence and the state machines (tasks/main/), answers
 * one command of Main1.command, chooses the feed-forward source (7.1/7.2) and writes the set
 * values to Axis_0i.request and Main1.setpoint. No heap, bounded work per cycle. */
#include "tasks/Main1.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "robot/dynamics.h"
#include "robot/robot_param.h"
#include "tasks/app_params.h"
#include "tasks/axis_interface.h"
#include "tasks/delay_align.h"
#include "tasks/main/command_table.h"
#include "tasks/main/error_interface.h"
#include "tasks/main/main1_interface.h"
#include "tasks/main/model_choice.h"
#include "tasks/main/motors.h"
#include "tasks/main/param_ff.h"
#include "tasks/main/state_machine.h"
#include "tasks/model_interface.h"
#include "tasks/motion/mc_axis.h"
#include "tasks/motion/mc_error.h"

#define RESET_PULSE_CYCLES 3   /* MC_Reset.Execute held: the drive's FAULT_RESET round trip */
/* rad/s, motor side: an axis this slow stands for the home test: its stop at config.stop_decel
 * (3141.6 rad/s^2) ends within 1 / (2 x 3141.6) = 1.6e-4 rad of where it is, 0.07 % of the
 * 0.22 rad home tolerance; and above the twin resolver's speed quantum (one count of 65536 a
 * turn per 0.4 ms bus cycle: 0.24 rad/s), so a standing axis' dither does not count as
 * motion. The soak's "standing" (tests/soak/README.md) is the same 1 rad/s. */
#define MAIN1_STAND_SPEED 1.0

/* The exact model's last evaluation: at rest (STATE_WAIT, STATE_CHECK_WORKSPACE, ...) the
 * set values do not change, so the same torque is reused instead of ~3,800 instructions of
 * closed-form dynamics a cycle (tasks/README.md, Measured costs). Same inputs, same output:
 * bit for bit what a new evaluation would give. */
typedef struct ExactMemo {
    int valid;
    int at_sample;                 /* computed from the set sample (exact_model), else from theta */
    uint32_t generation;           /* of the parameter set it used */
    double theta[4], dtheta[4], ddtheta[4];
    double tau[4];                 /* N m, motor side */
    DynStatus status;
} ExactMemo;

typedef struct Main1 {
    MainCore core;
    Motors motors;
    double T;
    int first;                     /* first cycle: the late look-ups */
    int restored;                  /* a RETAIN restore of Main1.param passed its check: the
                                    * first cycle takes the set whatever its generation */
    /* process variables */
    int pv_command, pv_request;
    const MainCommand *cmd;
    MainReply *reply;
    MainStatus *status;
    AxisRequest *req[AXIS_COUNT];
    const AxisState *ax[AXIS_COUNT];
    const AxisConfigData *cfg[AXIS_COUNT];
    ModelParamSet *param;
    ModelSetpoint *sp;
    ModelInitialRequest *initial;
    const ModelOutput *dm[2];
    int dm_class[2];               /* the task class that declared it (the table's layout) */
    const ErrorStatus *eh;
    const AppParamRequest *prq;
    const AppParamVerdict *verdict;
    /* state */
    uint32_t generation;           /* of the set core uses */
    int32_t ff;                    /* ModelFfSource */
    double switchspeed;
    ParamFf pff;                   /* the parameter feed-forward of the set in force (9.5) */
    int pff_ok;                    /* pff computed (the model answers at home) */
    uint32_t pff_generation;       /* the parameter generation pff belongs to */
    ParamFf pff_next;              /* an applied set's values (ParamCheck's), in force with it */
    int pff_next_ok;
    uint32_t pff_next_generation;
    int pending_ff;                /* an FF_SOURCE waits for the drives' confirmation */
    uint32_t pending_ff_counter;
    double pending_ff_t;
    int32_t ff_before;             /* restored when the drives refuse the new values */
    double switchspeed_before;
    char ff_reason[MAIN1_TEXT_MAX];
    MainModel model;
    int pending_param;             /* a PARAM_SET waits for its verdict */
    uint32_t pending_counter, param_counter;
    double pending_t;
    int reset_pulse;
    uint32_t taken_client, taken_request; /* of the command taken last: echoed in its answer */
    MainReason reason;             /* the code of the last refusal (refuse) */
    int pending_reset;             /* a RESET waits for the axes' stop ramps to end */
    uint32_t pending_reset_counter;
    double pending_reset_t;
    int was_at_home;
    int refused_old;
    double theta_act[4];
    int fk_valid;                  /* status->p_act is FK(theta_act) of fk_generation */
    uint32_t fk_generation;
    int initial_due;               /* a new rest pose: ask Initial next cycle (at rest, cheap) */
    uint32_t initial_generation;   /* the parameter generation Initial was last asked under */
    DelayAlign align;
    uint64_t dm_seq_seen[2];
    DelayAlignOut out;             /* what goes to the axes this cycle */
    ExactMemo exact;               /* the exact model's last inputs and torque */
    uint64_t model_since_seq;      /* first setpoint seq of the model in force */
    MainModel dm_fallback;         /* the dynamic model that diverged and is replaced by the
                                    * exact model while the 7.1/7.2 table still wants it */
    uint64_t rest_since_seq;       /* first setpoint seq of the rest in force (0: moving) */
} Main1;

static Main1 m1;

static void follow_pff(Main1 *m);

static int declare(PlcContext *ctx, const char *name, const PlcType *t, unsigned flags,
                   const void *init, void **ptr)
{
    int h = plc_pv_declare_typed(ctx, name, t, "", flags, init);
    if (h < 0 || plc_pv_edit(ctx, h, t, ptr) != 0) {
        plc_log(ctx, PLC_LOG_ERROR, "Main1: cannot declare %s (%d)", name, h);
        return -1;
    }
    return 0;
}

static int view(PlcContext *ctx, const char *name, const PlcType *t, const void **ptr)
{
    int h = plc_pv_find(ctx, name);
    return h < 0 ? h : plc_pv_view(ctx, h, t, ptr);
}

static int bind_axes(PlcContext *ctx, Main1 *m)
{
    char name[PLC_PV_NAME_MAX];
    for (int i = 0; i < AXIS_COUNT; i++) {
        const void *v;
        void *w;
        snprintf(name, sizeof name, "Axis_0%d.request", i % 10);
        int h = plc_pv_find(ctx, name);
        if (h < 0 || plc_pv_edit(ctx, h, &axis_request_type, &w) != 0)
            goto missing;
        m->req[i] = w;
        snprintf(name, sizeof name, "Axis_0%d.state", i % 10);
        if (view(ctx, name, &axis_state_type, &v) != 0)
            goto missing;
        m->ax[i] = v;
        snprintf(name, sizeof name, "Axis_0%d.config", i % 10);
        if (view(ctx, name, &axis_config_type, &v) != 0)
            goto missing;
        m->cfg[i] = v;
    }
    return 0;
missing:
    plc_log(ctx, PLC_LOG_ERROR, "Main1: %s missing: AxisConfig must run before Main1 in class #1", name);
    return -1;
}

/* The RETAIN restore of Main1.param is a load: the set passes the validator every loaded or
 * edited set passes (non-cyclic: called once at the start), and a generation 0 is no set.
 * Accepted, Main1 takes it on its first cycle whatever its generation (its init computed the
 * defaults' core under generation 1, which a restored set may carry too). */
static int check_restored(const void *value, char *why, size_t len, void *user)
{
    const ModelParamSet *S = value;
    Main1 *m = user;
    if (S->generation == 0) {
        snprintf(why, len, "generation 0 (no parameter set)");
        return -1;
    }
    if (app_params_validate(&S->P, why, len) != 0)
        return -1;
    m->restored = 1;
    return 0;
}

static int main1_init(PlcContext *ctx, void *user)
{
    Main1 *m = user;
    memset(m, 0, sizeof *m);
    m->T = (double)plc_cycle_time_ns(ctx) * 1e-9;
    m->first = 1;
    if (bind_axes(ctx, m) != 0)
        return -1;
    ModelParamSet init_set;
    memset(&init_set, 0, sizeof init_set);
    init_set.generation = 1;
    robot_param_default(&init_set.P);
    void *w;
    if (declare(ctx, MAIN1_REPLY_PV, &main_reply_type, 0, NULL, &w) != 0)
        return -1;
    m->reply = w;
    if (declare(ctx, MAIN1_STATUS_PV, &main_status_type, 0, NULL, &w) != 0)
        return -1;
    m->status = w;
    if (declare(ctx, MODEL_PV_PARAM, &model_type_param_set, PLC_PV_RETAIN, &init_set, &w) != 0)
        return -1;
    m->param = w;
    if (plc_pv_restore_check(ctx, plc_pv_find(ctx, MODEL_PV_PARAM), check_restored, m) != 0) {
        plc_log(ctx, PLC_LOG_ERROR, "Main1: cannot check the restore of %s", MODEL_PV_PARAM);
        return -1;
    }
    if (declare(ctx, MODEL_PV_SETPOINT, &model_type_setpoint, 0, NULL, &w) != 0)
        return -1;
    m->sp = w;
    if (declare(ctx, MODEL_PV_INITIAL_REQUEST, &model_type_initial_request, 0, NULL, &w) != 0)
        return -1;
    m->initial = w;
    const void *v;
    if (view(ctx, MAIN1_COMMAND_PV, &main_command_type, &v) == 0)
        m->cmd = v;
    else
        plc_log(ctx, PLC_LOG_INFO, "Main1: no %s (no client declared it): no commands are taken",
                MAIN1_COMMAND_PV);
    if (view(ctx, APP_PARAM_REQUEST_PV, &app_param_request_type, &v) == 0)
        m->prq = v;
    m->ff = MODEL_FF_EXACT;   /* this project's default: the closed form needs no state */
    m->switchspeed = 0.5;     /* m/s: the HMI sets it (8.3); the 9.6 circle (16 rad/s) is above */
    if (main_core_init(&m->core, &m->param->P, m->T) != 0) {
        plc_log(ctx, PLC_LOG_ERROR, "Main1: the parameter set has no home pose");
        return -1;
    }
    m->generation = m->param->generation;
    m->pff_ok = param_ff_compute(&m->param->P, &m->pff) == 0;
    m->pff_generation = m->generation;
    delay_align_init(&m->align, 0);
    return 0;
}

/* Look-ups of variables that programs declare after Main1's init (later in class #1, or in
 * the later classes #3, #5, #8): once, on the first cycle, when every init has run. */
static void late_lookups(PlcContext *ctx, Main1 *m)
{
    static const char *const dm_names[2] = {MODEL_PV_DM1, MODEL_PV_DM2};
    const void *v;
    for (int k = 0; k < 2; k++) {
        PlcPvInfo info;
        int h = plc_pv_find(ctx, dm_names[k]);
        if (h >= 0 && plc_pv_view(ctx, h, &model_type_output, &v) == 0 &&
            plc_pv_info(ctx, h, &info) == 0) {
            m->dm[k] = v;
            m->dm_class[k] = info.owner_class;
        }
    }
    if (view(ctx, ERROR_STATUS_PV, &error_status_type, &v) == 0)
        m->eh = v;
    if (view(ctx, APP_PARAM_VERDICT_PV, &app_param_verdict_type, &v) == 0)
        m->verdict = v;
    m->first = 0;
}

/* --- inputs -------------------------------------------------------------------------- */

/* The actual TCP by FK (~1,000 instructions): again only when an actual angle or the
 * parameter set changed (at rest the resolvers stand still: the same angles, the same TCP). */
static void read_actual(Main1 *m)
{
    double theta[4];
    for (int i = 0; i < AXIS_COUNT; i++) {
        double g = m->cfg[i]->gear_ratio;
        theta[i] = g > 0.0 ? m->ax[i]->s_act / g : 0.0;
    }
    if (m->fk_valid && m->fk_generation == m->generation &&
        memcmp(theta, m->theta_act, sizeof theta) == 0)
        return;
    memcpy(m->theta_act, theta, sizeof theta);
    double p[3];
    m->fk_valid = setpoint_tcp(m->core.P, m->theta_act, p) == KIN_OK;
    m->fk_generation = m->generation;
    if (m->fk_valid)
        memcpy(m->status->p_act, p, sizeof p);
}

/* --- commands ------------------------------------------------------------------------ */

/* A refusal: its code kept beside the text returned (answer takes both). */
static const char *refuse(Main1 *m, MainReason code, const char *text)
{
    m->reason = code;
    return text;
}

/* The answer to the command taken last (m->taken: one at a time, a later answer holds the
 * next back), with its code; reason NULL: accepted. */
static void answer(Main1 *m, uint32_t counter, MainReason code, const char *reason)
{
    MainReply *r = m->reply;
    r->ack_counter = counter;
    r->accepted = reason == NULL;
    r->code = reason ? (int32_t)code : REASON_NONE;
    r->client = m->taken_client;
    r->request = m->taken_request;
    size_t n = 0;   /* a plain bounded copy: snprintf costs ~700 instructions a command */
    for (; reason && reason[n] && n + 1 < sizeof r->reason; n++)
        r->reason[n] = reason[n];
    r->reason[n] = '\0';
    r->answered++;
}

/* The drive's Fig. 6.4 parameters axis i should have: the 9.5 values while ff = param, else 0
 * (6.2: the models' torque_load carries the whole feed-forward). */
static void ff_wanted(const Main1 *m, int i, double want[4])
{
    int on = m->ff == MODEL_FF_PARAM && m->pff_ok;
    want[0] = on ? m->pff.kv_torque[i] : 0.0;
    want[1] = on ? m->pff.inertia[i] : 0.0;
    want[2] = on ? m->pff.torque_pos[i] : 0.0;
    want[3] = on ? m->pff.torque_neg[i] : 0.0;
}

/* 1: every axis with a drive has the wanted parameters in force, 0: still writing (a drive
 * that did not answer is retried: m->ff_reason names it), -1: a drive refused them
 * (m->ff_reason says which axis). Axis_0i.state is one cycle old: the values it confirms are
 * compared with this cycle's request, not its ff_synced alone. */
static int drives_ff_state(Main1 *m)
{
    int state = 1;
    m->ff_reason[0] = '\0';
    for (int i = 0; i < AXIS_COUNT; i++) {
        const AxisState *a = m->ax[i];
        double want[4];
        if (!a->bound)
            continue;
        ff_wanted(m, i, want);
        if (a->ff_error_id) {
            snprintf(m->ff_reason, sizeof m->ff_reason, "ff source: axis %d: %s", i + 1,
                     mc_error_text(a->ff_error_id));
            if (a->ff_error_id != MC_ERR_PARID_TIMEOUT)
                return -1;
            state = 0;
            continue;
        }
        if (!a->ff_synced || a->ff_kv_torque != want[0] || a->ff_inertia != want[1] ||
            a->ff_torque_pos != want[2] || a->ff_torque_neg != want[3])
            state = 0;
    }
    return state;
}

static const char *cmd_ff(Main1 *m, const MainCommand *c, int *later)
{
    if (c->ff < MODEL_FF_NONE || c->ff > MODEL_FF_EXACT)
        return refuse(m, REASON_BAD_ARGUMENT, "ff source: must be 0 none, 1 param, 2 dm or 3 exact");
    if (!isfinite(c->switchspeed) || c->switchspeed < 0.0)
        return refuse(m, REASON_BAD_ARGUMENT, "ff source: switchspeed must be finite and >= 0");
    if (!main_core_at_rest(&m->core))
        return refuse(m, REASON_NOT_AT_REST, "ff source: change it at rest only");
    if (c->ff == MODEL_FF_DM && (!m->dm[0] || !m->dm[1]))
        return refuse(m, REASON_FEED_FORWARD, "ff source: the dynamic models (NeWmoving, NewDynamic) do not run");
    follow_pff(m);
    if (c->ff == MODEL_FF_PARAM && !m->pff_ok)
        return refuse(m, REASON_FEED_FORWARD, "ff source: param: the model has no static torque at home for this parameter set");
    m->ff_before = m->ff;
    m->switchspeed_before = m->switchspeed;
    m->ff = c->ff;
    m->switchspeed = c->switchspeed;
    if (drives_ff_state(m) != 1) {   /* the Fig. 6.4 parameters change: answered when written */
        m->pending_ff = 1;
        m->pending_ff_counter = c->counter;
        m->pending_ff_t = 0.0;
        *later = 1;
    }
    return NULL;
}

/* An FF_SOURCE waiting for the drives: accepted once they confirm; refused (the old source and
 * its parameters back in force) when a drive refuses or does not answer in time. */
static void ff_pending(Main1 *m)
{
    int r = drives_ff_state(m);
    MainReason code = REASON_FEED_FORWARD;
    m->pending_ff_t += m->T;
    if (r == 0 && m->pending_ff_t > MAIN1_FF_WRITE_TIMEOUT_S) {
        code = REASON_TIMEOUT;
        if (!m->ff_reason[0])
            snprintf(m->ff_reason, sizeof m->ff_reason,
                     "ff source: the drives did not confirm the feed-forward parameters");
        r = -1;
    }
    if (r == 0)
        return;
    m->pending_ff = 0;
    if (r < 0) {
        m->ff = m->ff_before;
        m->switchspeed = m->switchspeed_before;
    }
    answer(m, m->pending_ff_counter, code, r > 0 ? NULL : m->ff_reason);
}

static void request_initial(Main1 *m)
{
    m->initial_generation = m->generation;
    m->initial->count++;
    memcpy(m->initial->theta, m->core.js.theta, sizeof m->initial->theta);
}

/* At rest (commanding, motors on) at a pose or under a parameter set Initial has not been
 * asked for: the end of a move or jog, a reset, the motors switched on, a parameter set
 * applied. A dynamic model started there with no hand-over from the other one (8.2: the
 * other has not run since the switch, e.g. a motion commanded within DynModel2's first
 * class-#5 cycle at rest) starts from Initial's state, which must be of this pose, not of
 * the last home or parameter change (or none at all: the first move after power-on). Only
 * with ff = dm: nothing else reads Initial.output (~10,500 instructions spent for nothing);
 * an FF_SOURCE dm makes the pose new to it if it was not asked there. */
static int rest_pose_new(const Main1 *m)
{
    return m->ff == MODEL_FF_DM && m->core.state == STATE_WAIT && m->motors.phase == MOTORS_ON &&
           !m->initial_due &&
           (m->initial->count == 0 ||   /* power-on at home: never asked */
            m->initial_generation != m->generation ||
            memcmp(m->initial->theta, m->core.js.theta, sizeof m->initial->theta) != 0);
}

static const char *cmd_reset(Main1 *m)
{
    if (m->core.state == STATE_ERROR) {
        m->reset_pulse = RESET_PULSE_CYCLES;
        main_core_reset_error(&m->core, m->theta_act);
        m->status->reset_count++;
        if (m->motors.phase != MOTORS_OFF)
            motors_restart(&m->motors);   /* the axes come back from the actual position */
    }
    if (m->motors.phase == MOTORS_FAILED)
        motors_off(&m->motors);
    const char *why = main_core_command(&m->core, &(MainCommand){.code = CMD_RESET});
    return why ? refuse(m, m->core.reason, why) : NULL;
}

/* An axis still stopping: its set ramp runs (MC_Stop not yet Done, the cyclic move's end
 * ramp, an ErrorStop with the drive on) or its drive is still switching off (AxisState
 * .stopping), or it is powered and the drive still follows (|v_act| over MAIN1_STAND_SPEED).
 * A reset then would release MC_Stop mid-ramp, the restart would meet the refusals of a
 * stopping axis (1005: soak seed 3, 63.3868 s), or a brake still closing would stop the
 * axes it holds after the reset (axis 1's: 1105 on axes 2-3). */
static int axes_stopping(const Main1 *m)
{
    for (int i = 0; i < AXIS_COUNT; i++) {
        const AxisState *a = m->ax[i];
        if (!a->bound)
            continue;
        if (a->stopping || (a->state == MC_STATE_STOPPING && !a->done) ||
            (a->power_on && !(fabs(a->v_act) <= MAIN1_STAND_SPEED)))
            return 1;
    }
    return 0;
}

/* A RESET taken while the axes stopped: carried out and answered when they stand, refused
 * after MAIN1_RESET_WAIT_S (STATE_ERROR stays, a later RESET is a new try). */
static void reset_pending(Main1 *m)
{
    m->pending_reset_t += m->T;
    if (!axes_stopping(m)) {
        m->pending_reset = 0;
        const char *why = cmd_reset(m);
        answer(m, m->pending_reset_counter, m->reason, why);
    } else if (m->pending_reset_t > MAIN1_RESET_WAIT_S) {
        m->pending_reset = 0;
        answer(m, m->pending_reset_counter, REASON_TIMEOUT, "reset: axes still stopping");
    }
}

/* The safe stop's deceleration is the drives' own (Axis_0i.state.quickstop_decel, read from
 * the drive table over the parameter channel): the workspace rule predicts the bus master's
 * common ramp from it (robot/path_workspace.h), which takes one deceleration for the three
 * arms. Taken at rest only, so a path is run with the value it was checked with; 0 (no motion
 * starts, stop_decel_refusal says why) until the three arm drives have answered alike. */
static void follow_stop_decel(Main1 *m)
{
    double a = m->ax[0]->quickstop_decel;
    for (int i = 1; i < 3; i++)
        if (m->ax[i]->quickstop_decel != a)
            a = 0.0;
    if (!(a > 0.0))
        a = 0.0;
    if (a != m->core.stop_decel && main_core_at_rest(&m->core))
        m->core.stop_decel = a;
}

static const char *stop_decel_refusal(const Main1 *m)
{
    for (int i = 0; i < 3; i++)
        if (m->ax[i]->quickstop_error_id)
            return "safe stop: a drive did not report its quick-stop deceleration "
                   "(MC_BR_ReadParID failed): no motion";
    for (int i = 0; i < 3; i++)
        if (!(m->ax[i]->quickstop_decel > 0.0))
            return "safe stop: the drives' quick-stop deceleration is not read yet";
    return "safe stop: the arm drives' quick-stop decelerations differ (one common ramp)";
}

/* AXIS_POWER: the Start motors page's switch of one axis, in 8.3's order. */
static const char *axis_power(Main1 *m, int32_t axis)
{
    if (axis < 1 || axis > AXIS_COUNT)
        return refuse(m, REASON_BAD_ARGUMENT, "axis power: axis must be 1..4");
    if (m->core.state != STATE_WAIT)
        return refuse(m, REASON_NOT_IN_WAIT, "axis power: robot not in STATE_WAIT (reset first)");
    if (m->motors.phase == MOTORS_ON || m->motors.phase == MOTORS_CYCLIC)
        return NULL;   /* on already */
    if (m->motors.phase != MOTORS_OFF && m->motors.phase != MOTORS_BY_AXIS &&
        m->motors.phase != MOTORS_FAILED)
        return refuse(m, REASON_BUSY, "axis power: MOTORS_ON is starting the axes");
    if (!motors_axis_order(m->ax, axis - 1))
        return refuse(m, REASON_AXIS_ORDER, "axis power: axis 1 first, powered and homed (its "
                      "brake releases axes 1-3)");
    motors_axis_on(&m->motors, axis - 1);
    return NULL;
}

/* NULL: accepted and answered now; the parameter set may answer later. */
static const char *command(Main1 *m, const MainCommand *c, int *later)
{
    *later = 0;
    if (!command_spec(c->code))   /* the command table is the list Main1 takes */
        return refuse(m, REASON_UNKNOWN_COMMAND, "unknown command");
    switch (c->code) {
    case CMD_RESET:
        if (m->core.state == STATE_ERROR && axes_stopping(m)) {
            m->pending_reset = 1;
            m->pending_reset_counter = c->counter;
            m->pending_reset_t = 0.0;
            *later = 1;
            return NULL;
        }
        return cmd_reset(m);
    case CMD_MOTORS_ON:
        if (m->core.state != STATE_WAIT)
            return refuse(m, REASON_NOT_IN_WAIT, "motors on: robot not in STATE_WAIT (reset an error first)");
        motors_on(&m->motors);
        return NULL;
    case CMD_AXIS_POWER:
        return axis_power(m, c->axis);
    case CMD_MOTORS_OFF:
        if (!main_core_at_rest(&m->core))
            return refuse(m, REASON_NOT_AT_REST, "motors off: robot moving: stop first");
        /* 12.2: the axes get the set values D cycles late (157 with DynModel2): until the
         * rest pose itself reaches them they still move, and the motors-off set value (the
         * actual position) would be a step over the speed limit (soak seed 1, 64.35 s) */
        if (m->motors.phase == MOTORS_ON && m->core.state == STATE_WAIT &&
            memcmp(m->out.theta, m->core.js.theta, sizeof m->out.theta) != 0)
            return refuse(m, REASON_NOT_AT_REST, "motors off: the axes are still reaching the rest pose (delay compensation)");
        motors_off(&m->motors);
        return NULL;
    case CMD_FF_SOURCE:
        return cmd_ff(m, c, later);
    case CMD_PARAM_SET:
        if (!main_core_at_rest(&m->core) || m->core.state == STATE_ERROR)
            return refuse(m, REASON_NOT_AT_REST, "parameter set: only at rest in STATE_WAIT");
        if (!m->prq || !m->verdict)
            return refuse(m, REASON_PARAM_REFUSED, "parameter set: no Main1.param_request or ParamCheck is not running");
        m->pending_param = 1;
        m->pending_counter = c->counter;
        m->param_counter = m->prq->counter;
        m->pending_t = 0.0;
        *later = 1;
        return NULL;
    default:
        break;
    }
    if (m->core.state == STATE_ERROR)
        return refuse(m, REASON_RESET_FIRST, "error: the axes were stopped: reset first");
    if (m->motors.phase != MOTORS_ON && c->code != CMD_STOP)
        return refuse(m, REASON_MOTORS_OFF, "motors off: MOTORS_ON first");
    for (int i = 0; i < AXIS_COUNT; i++)
        if (m->ax[i]->bound && m->ax[i]->error && c->code != CMD_STOP)
            return refuse(m, REASON_RESET_FIRST, "an axis reports an error: reset first");
    if (c->code != CMD_STOP && c->code != CMD_JOG_SPEED && drives_ff_state(m) != 1)
        return refuse(m, REASON_FEED_FORWARD, "feed-forward: the drives' Fig. 6.4 parameters are not in force (FF_SOURCE)");
    if (command_starts_motion(c->code) && !(m->core.stop_decel > 0.0))
        return refuse(m, REASON_SAFE_STOP, stop_decel_refusal(m));
    const char *why = main_core_command(&m->core, c);
    return why ? refuse(m, m->core.reason, why) : NULL;
}

static void param_pending(Main1 *m)
{
    char reason[APP_PARAM_TEXT_MAX];
    MainReason code = REASON_PARAM_REFUSED;
    m->pending_t += m->T;
    AppParamResult r = APP_PARAM_REFUSED;
    if (!main_core_at_rest(&m->core) || m->core.state == STATE_ERROR) {
        snprintf(reason, sizeof reason, "parameter set: the robot left the rest");
        code = REASON_NOT_AT_REST;
    } else {
        r = app_params_apply(m->prq, m->verdict, m->param_counter, m->param, reason);
    }
    if (r == APP_PARAM_WAITING && m->pending_t > APP_PARAM_CHECK_TIMEOUT_S) {
        snprintf(reason, sizeof reason, "parameter set: ParamCheck did not answer");
        code = REASON_TIMEOUT;
        r = APP_PARAM_REFUSED;
    }
    if (r == APP_PARAM_WAITING)
        return;
    m->pending_param = 0;
    if (r == APP_PARAM_APPLIED) {   /* its Fig. 6.4 values, computed by ParamCheck with it */
        m->pff_next = m->verdict->ff;
        m->pff_next_ok = m->verdict->ff_ok;
        m->pff_next_generation = m->param->generation;
    }
    answer(m, m->pending_counter, code, r == APP_PARAM_APPLIED ? NULL : reason);
}

static void handshake(Main1 *m)
{
    if (m->pending_param) {
        param_pending(m);
        return;
    }
    if (m->pending_ff) {
        ff_pending(m);
        return;
    }
    if (m->pending_reset) {
        reset_pending(m);
        return;
    }
    if (!m->cmd || m->cmd->counter == m->reply->ack_counter)
        return;
    MainCommand c = *m->cmd;
    int later;
    m->taken_client = c.client;
    m->taken_request = c.request;
    m->reason = REASON_NONE;
    const char *why = command(m, &c, &later);
    if (!later)
        answer(m, c.counter, m->reason, why);
}

/* A new parameter set (applied, or restored by RETAIN): the path and the models use it
 * from this cycle. Its Fig. 6.4 values came with ParamCheck's verdict (computed here only
 * for a set that did not come that way); Initial is asked the next cycle (rest_pose_new: a
 * new generation, ff = dm), so its answer does not land in this cycle with the exact model's
 * and the FK's recomputation for the new set. */
static void follow_params(PlcContext *ctx, Main1 *m)
{
    if (m->param->generation == m->generation)
        return;
    if (main_core_set_params(&m->core, &m->param->P) != 0) {
        plc_fail(ctx, PLC_FAIL_ERROR, 1, "Main1: the parameter set in force has no home pose");
        return;
    }
    m->generation = m->param->generation;
    if (m->pff_next_generation == m->generation) {   /* in force with the set, not before */
        m->pff = m->pff_next;
        m->pff_ok = m->pff_next_ok;
        m->pff_generation = m->generation;
    }
}

/* The Fig. 6.4 values of a set that did not come with ParamCheck's verdict (restored by
 * RETAIN: Main1's first cycle, which also does the late look-ups): computed a cycle after the
 * set came into force, ff being exact then (Main1's start), or at once for an FF_SOURCE. */
static void follow_pff(Main1 *m)
{
    if (m->pff_generation == m->generation || m->generation != m->param->generation)
        return;   /* the values came with the set, or the set is not followed yet */
    m->pff_ok = param_ff_compute(&m->param->P, &m->pff) == 0;   /* written by Axis_0i */
    m->pff_generation = m->generation;
}

/* --- feed-forward -------------------------------------------------------------------- */

/* The run of `want` now in force diverged: its output is flagged and belongs to the epoch
 * Main1 published for it. An idle model keeps its last output (the hand-over state), so a
 * flag of an earlier run (an older epoch) is stale: that run ended, the next one restarts
 * from a consistent state (8.2) and clears it. */
static int dm_diverged(const Main1 *m, MainModel want)
{
    const ModelOutput *o = want == MODEL_DM1 ? m->dm[0] : want == MODEL_DM2 ? m->dm[1] : NULL;
    return o && m->model == want && o->diverged && o->model_epoch == m->sp->model_epoch;
}

/* 7.1/7.2, then issue 9 item 4: a diverged model is replaced by the exact model (no stop,
 * ErrorHandling lists it) for as long as the table wants that model; when the table's
 * choice changes (the motion ends, the jog speed crosses switchspeed, a new motion) the
 * model may be selected again and restarts with a new epoch. */
static void choose_model(Main1 *m)
{
    ModelChoiceIn in = {m->ff, m->core.state, main_core_at_home(&m->core),
                        main_core_jog_speed(&m->core), m->switchspeed, 1};
    MainModel want = model_choice(&in);
    if (want == MODEL_DM1 || want == MODEL_DM2) {
        const ModelOutput *o = m->dm[want == MODEL_DM1 ? 0 : 1];
        if (m->dm_fallback != want)
            m->dm_fallback = MODEL_NONE;
        if (!o || dm_diverged(m, want))
            m->dm_fallback = want;
        in.dm_ok = m->dm_fallback != want;
        want = model_choice(&in);
    } else {
        m->dm_fallback = MODEL_NONE;
    }
    /* 8.2: a model started with no hand-over (none, the exact or the parameter model in
     * force before it) starts from Initial, which must be of this rest pose: while Initial
     * is due, the switch waits the one cycle Initial takes (it answers in that cycle) */
    if (m->initial_due && (want == MODEL_DM1 || want == MODEL_DM2) && m->model != MODEL_DM1 &&
        m->model != MODEL_DM2)
        want = m->model;
    if (want != m->model)   /* the seq publish_setpoint gives this cycle's set values */
        m->model_since_seq = m->sp->seq + 1;
    m->model = want;
}

static void clamp(const Main1 *m, double tau[4])
{
    double lim = m->core.P->MotorTorqueMax;
    for (int i = 0; i < 4; i++)
        tau[i] = tau[i] > lim ? lim : tau[i] < -lim ? -lim : tau[i];
}

static int exact_memo_hit(const ExactMemo *x, const Main1 *m, const JointSet *js, int at_sample)
{
    return x->valid && x->at_sample == at_sample && x->generation == m->generation &&
           memcmp(x->theta, js->theta, sizeof x->theta) == 0 &&
           memcmp(x->dtheta, js->dtheta, sizeof x->dtheta) == 0 &&
           memcmp(x->ddtheta, js->ddtheta, sizeof x->ddtheta) == 0;
}

static void exact_memo_keep(ExactMemo *x, const Main1 *m, const JointSet *js, int at_sample)
{
    memcpy(x->theta, js->theta, sizeof x->theta);
    memcpy(x->dtheta, js->dtheta, sizeof x->dtheta);
    memcpy(x->ddtheta, js->ddtheta, sizeof x->ddtheta);
    x->at_sample = at_sample;
    x->generation = m->generation;
    x->valid = 1;
}

/* The exact model at the angles of js alone (forward kinematics inside): a rest pose. */
static DynStatus exact_at(Main1 *m, const JointSet *js, double tau[4])
{
    ExactMemo *x = &m->exact;
    if (!exact_memo_hit(x, m, js, 0)) {
        x->status = dyn_inverse_dynamics(m->core.P, js->theta, js->dtheta, js->ddtheta, 1, x->tau);
        exact_memo_keep(x, m, js, 0);
    }
    memcpy(tau, x->tau, sizeof x->tau);
    return x->status;
}

/* The exact model at this cycle's set values: the plate state is the path sample they came
 * from and the arms' cos/sin are the inverse kinematics' own, so no trig, no forward
 * kinematics and no plate-rate solve (dyn_inverse_dynamics_at: ~2,600 instructions, where
 * dyn_inverse_dynamics takes ~3,900; the same torques to ~4e-15, tests/dynamics). */
static DynStatus exact_model(Main1 *m, double tau[4])
{
    const MainCore *c = &m->core;
    const JointSet *js = &c->js;
    ExactMemo *x = &m->exact;
    if (!exact_memo_hit(x, m, js, 1)) {
        double cs[4], sn[4];
        for (int i = 0; i < 3; i++) {
            cs[i] = js->cs[i];
            sn[i] = js->sn[i];
        }
        cs[3] = cos(js->theta[3]);
        sn[3] = sin(js->theta[3]);
        x->status = dyn_inverse_dynamics_at(c->P, cs, sn, js->dtheta, js->ddtheta, c->smp.p,
                                            c->smp.v, c->smp.a, 1, x->tau);
        exact_memo_keep(x, m, js, 1);
    }
    memcpy(tau, x->tau, sizeof x->tau);
    return x->status;
}

/* DynModel2 is chosen when the robot comes to rest, and its first torque reaches the axes up
 * to a class-#5 cycle plus D = 157 cycles later (~125 ms). Until then the aligner would hold
 * the newest older torque: DynModel1's from the last samples of the braking ramp, inertia
 * included, pressing on the arms at rest (on the 9.6 circle up to 1e-4 m after 0.1 s,
 * depending on where the stop falls in class #5's cycle). While the set position sent is a
 * rest pose and its torque predates DynModel2's selection, the static torque at that pose
 * (the exact model, zero rates: what DynModel2 computes there, tests/models: 1.6e-8 N m)
 * bridges the gap. */
static void bridge_dm2(PlcContext *ctx, Main1 *m)
{
    if (m->model != MODEL_DM2 || m->out.tau_seq >= m->model_since_seq ||
        m->out.seq < m->rest_since_seq || !main_core_at_rest(&m->core))
        return;
    JointSet rest;
    setpoint_at_rest(m->out.theta, &rest);
    double tau[4];
    if (exact_at(m, &rest, tau) != DYN_OK) {
        plc_log(ctx, PLC_LOG_WARN, "Main1: static torque at rest: exact model failed");
        return;
    }
    clamp(m, tau);
    memcpy(m->out.tau, tau, sizeof tau);
}

/* 12.2's delay D of dynamic model k's torque, from where the task table put the model: in
 * Main1's own class (tasks-class1.cfg) it runs after Main1 in the same cycle, so the torque
 * of seq s is seen in the next cycle, D = 1; in another class D = delay_align_delay(that
 * class' cycle, Main1's), 9 for class #3 at 3.2 ms, 157 for class #5 at 62.4 ms. -1 while
 * the model has not published its cycle yet (the delay in force stays). */
static int model_delay(PlcContext *ctx, const Main1 *m, int k)
{
    if (m->dm_class[k] == plc_task_class(ctx))
        return 1;
    int64_t ns = m->dm[k]->cycle_ns;
    return ns > 0 ? delay_align_delay(ns, plc_cycle_time_ns(ctx)) : -1;
}

/* The torque of the source in force, aligned with the set position it belongs to (12.2):
 * the exact model from this cycle's set values (delay 0), a dynamic model's output by the
 * seq it was computed from, delayed by its class' latency (delay_align.h). */
static void feed_forward(PlcContext *ctx, Main1 *m)
{
    const JointSet *js = &m->core.js;
    double tau[4] = {0.0, 0.0, 0.0, 0.0};
    int delay = 0;
    uint64_t seq = m->sp->seq;
    int on = m->motors.phase == MOTORS_ON && m->core.state != STATE_ERROR;
    if (on && m->model == MODEL_PARAM) {   /* 9.5: the gravity torque at angle 0, constant */
        memcpy(tau, m->pff.torque_load, sizeof tau);
    } else if (on && m->model == MODEL_EXACT) {
        DynStatus st = exact_model(m, tau);
        if (st != DYN_OK) {
            for (int i = 0; i < 4; i++)
                tau[i] = 0.0;
            plc_log(ctx, PLC_LOG_WARN, "Main1: exact model: %s", dyn_status_str(st));
        }
    } else if (on && (m->model == MODEL_DM1 || m->model == MODEL_DM2)) {
        int k = m->model == MODEL_DM1 ? 0 : 1;
        const ModelOutput *o = m->dm[k];
        delay = model_delay(ctx, m, k);
        seq = 0;
        if (o->valid && o->seq != m->dm_seq_seen[k]) {
            memcpy(tau, o->tau, sizeof tau);
            seq = o->seq;
            m->dm_seq_seen[k] = o->seq;
        }
    }
    clamp(m, tau);
    if (delay >= 0)
        delay_align_set_delay(&m->align, delay);
    /* not commanding (motors off or starting, STATE_ERROR): the set values follow the axes,
     * and the restart must begin at the pose they stand at, not replay the last D cycles
     * (a stop's ramp, a count a homing moved: soak finding 9, a jump to the torque limit) */
    if (!on)
        delay_align_restart(&m->align);
    delay_align_push_set(&m->align, m->sp->seq, js->theta);
    if (seq)
        delay_align_push_torque(&m->align, seq, tau);
    else if (!on || m->model == MODEL_NONE || m->model == MODEL_PARAM)
        delay_align_push_torque(&m->align, m->sp->seq, tau);   /* zero, from now on */
    if (delay_align_output(&m->align, &m->out) != 0) {
        memcpy(m->out.theta, js->theta, sizeof m->out.theta);
        memset(m->out.tau, 0, sizeof m->out.tau);
    }
    if (!on)   /* not commanding: nothing to align, the set value follows the axis */
        memcpy(m->out.theta, js->theta, sizeof m->out.theta);
    else
        bridge_dm2(ctx, m);
}

/* --- outputs ------------------------------------------------------------------------- */

static void write_requests(Main1 *m)
{
    int stop = m->core.state == STATE_ERROR;
    for (int i = 0; i < AXIS_COUNT; i++) {
        AxisRequest *rq = m->req[i];
        rq->stop = (uint8_t)stop;
        rq->reset = m->reset_pulse > 0;
        rq->stop_decel = 0.0;   /* the axis' configured deceleration */
        rq->s_set = m->cfg[i]->gear_ratio * m->out.theta[i];
        rq->torque_load = m->out.tau[i];
        double want[4];
        ff_wanted(m, i, want);
        rq->ff_kv_torque = want[0];
        rq->ff_inertia = want[1];
        rq->ff_torque_pos = want[2];
        rq->ff_torque_neg = want[3];
    }
    if (m->reset_pulse > 0)
        m->reset_pulse--;
}

static void publish_setpoint(PlcContext *ctx, Main1 *m)
{
    ModelSetpoint *s = m->sp;
    const JointSet *js = &m->core.js;
    int32_t sel = m->ff != MODEL_FF_DM ? MODEL_SEL_NONE
                  : m->model == MODEL_DM1 ? MODEL_SEL_DM1
                  : m->model == MODEL_DM2 ? MODEL_SEL_DM2 : MODEL_SEL_NONE;
    if (sel != s->model)
        s->model_epoch++;
    s->seq++;
    s->t_ns = plc_cycle_start_ns(ctx);
    memcpy(s->theta, js->theta, sizeof s->theta);
    memcpy(s->dtheta, js->dtheta, sizeof s->dtheta);
    memcpy(s->ddtheta, js->ddtheta, sizeof s->ddtheta);
    memcpy(s->p, m->core.smp.p, sizeof s->p);
    memcpy(s->dp, m->core.smp.v, sizeof s->dp);
    memcpy(s->ddp, m->core.smp.a, sizeof s->ddp);
    s->ff_source = m->ff;
    s->model = sel;
    s->param_generation = m->generation;
    s->at_rest = (uint8_t)main_core_at_rest(&m->core);
    if (!s->at_rest)
        m->rest_since_seq = 0;
    else if (m->rest_since_seq == 0)
        m->rest_since_seq = s->seq;
    s->rates_valid = 1;
}

/* Main1.status.at_home: the robot itself stands in the home position of 8.3, from the axes'
 * actual positions: at rest, the rest pose has reached the axes (12.2: they get the set
 * values D cycles late, 157 with DynModel2) and every axis with a drive stands
 * (|v_act| <= MAIN1_STAND_SPEED) within config.home_tolerance of config.home_position, the
 * rule by which an unhomed axis may start (axis_start.c; "homed" does not make an axis
 * anywhere be at home). Not main_core_at_home, the set pose at home: that arrives before the
 * arms (soak seed 4: a resolver fault injected on it left arm 2 outside the tolerance, every
 * MOTORS_ON after it refused), and misses a homing a STOP cut short within the tolerance. */
static int robot_at_home(const Main1 *m)
{
    int axes = 0;
    if (!main_core_at_rest(&m->core))
        return 0;
    if (m->motors.phase == MOTORS_ON && m->core.state == STATE_WAIT &&
        memcmp(m->out.theta, m->core.js.theta, sizeof m->out.theta) != 0)
        return 0;
    for (int i = 0; i < AXIS_COUNT; i++) {
        const AxisState *a = m->ax[i];
        const AxisConfigData *c = m->cfg[i];
        if (!a->bound)
            continue;   /* no drive: no actual position (and nothing to start) */
        if (!(fabs(a->s_act - c->home_position) <= c->home_tolerance) ||
            !(fabs(a->v_act) <= MAIN1_STAND_SPEED))
            return 0;
        axes++;
    }
    return axes > 0;
}

static void publish_status(Main1 *m)
{
    MainStatus *st = m->status;
    const MainCore *c = &m->core;
    st->state = c->state;
    st->ff = m->ff;
    st->model = m->model;
    st->motors_on = m->motors.phase == MOTORS_ON;
    st->axes_ready = 0;
    for (int i = 0; i < AXIS_COUNT; i++)
        if (m->ax[i]->power_on && m->ax[i]->homed)
            st->axes_ready |= 1u << i;
    st->at_home = (uint8_t)robot_at_home(m);
    st->refused = (uint8_t)c->refused;
    st->error = c->state == STATE_ERROR;
    st->t_path = c->t;
    double e2 = 0.0;
    for (int i = 0; i < 3; i++) {
        st->p_set[i] = c->smp.p[i];
        st->v_set[i] = c->smp.v[i];
        e2 += (st->p_set[i] - st->p_act[i]) * (st->p_set[i] - st->p_act[i]);
    }
    st->pos_error = sqrt(e2);
    memcpy(st->theta, c->js.theta, sizeof st->theta);
    memcpy(st->dtheta, c->js.dtheta, sizeof st->dtheta);
    memcpy(st->ddtheta, c->js.ddtheta, sizeof st->ddtheta);
    memcpy(st->torque_ff, m->out.tau, sizeof st->torque_ff);
    st->phi_done = c->phi_done;
    st->switchspeed = m->switchspeed;
    const char *msg = c->message[0] ? c->message : m->motors.message;
    st->message_code = c->message[0] ? c->message_code
                       : msg[0]    ? REASON_MOTORS_FAILED : REASON_NONE;
    size_t n = 0;   /* both are STRING[79] like the status: a plain bounded copy each cycle */
    for (; msg[n] && n + 1 < sizeof st->message; n++)
        st->message[n] = msg[n];
    st->message[n] = '\0';
}

static void main1_cyclic(PlcContext *ctx, void *user)
{
    Main1 *m = user;
    if (m->first && m->restored) {
        m->generation = 0;       /* not followed yet: follow_params takes the restored set */
        m->pff_generation = 0;   /* and follow_pff its Fig. 6.4 values, the next cycle */
    }
    if (m->first)
        late_lookups(ctx, m);
    follow_pff(m);   /* before follow_params: a cycle after the set it belongs to */
    follow_params(ctx, m);
    read_actual(m);
    follow_stop_decel(m);
    if (m->eh && m->eh->stop && m->core.state != STATE_ERROR)
        main_core_error(&m->core, m->eh->text);
    if (motors_step(&m->motors, m->req, m->ax, m->T) || m->motors.phase != MOTORS_ON) {
        if (m->core.state == STATE_WAIT)   /* not commanding: the set values follow the axes */
            main_core_take_actual(&m->core, m->theta_act);
    }
    /* Initial's answer (~10,000 instructions, in this cycle) is asked for the cycle after the
     * home arrival, not with the last moving sample; a path accepted with that sample waits
     * one cycle at rest (tasks/README.md, Measured costs). */
    int hold = 0;
    if (m->initial_due) {
        m->initial_due = 0;
        request_initial(m);
        hold = m->core.state == STATE_CHECK_WORKSPACE || m->core.state == STATE_REF_CHANGE;
    }
    if (m->core.state == STATE_ERROR)      /* MC_Stop moves the axes: follow them */
        main_core_take_actual(&m->core, m->theta_act);
    else if (m->motors.phase == MOTORS_ON && !hold)
        main_core_step(&m->core);
    handshake(m);
    if (m->core.refused && !m->refused_old)   /* 7.1: the refusal is a message; reset clears it */
        plc_fail(ctx, PLC_FAIL_WARNING, 1, "%s", m->core.message);
    m->refused_old = m->core.refused;
    int home = main_core_at_home(&m->core);
    if (home && !m->was_at_home && m->motors.phase == MOTORS_ON && m->ff == MODEL_FF_DM)
        m->initial_due = 1;                /* 7.1: initialised when returning home */
    m->was_at_home = home;
    if (rest_pose_new(m))
        m->initial_due = 1;   /* 8.2: every rest pose, for a model started there */
    choose_model(m);
    publish_setpoint(ctx, m);
    feed_forward(ctx, m);
    write_requests(m);
    publish_status(m);
}

const PlcProgram main1_program = {"Main1", main1_init, main1_cyclic, NULL, &m1};
