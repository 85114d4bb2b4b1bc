/* Axis.c -- Axis_00 .. Axis_03 of Figure 8.1 ("handling of a single axis"): one
 * implementation, four registered instances (the axis index in user). Every cycle it runs
 * the axis' PLCopen blocks from Axis_0i.request, enforces the start rules of 8.3 on a power
 * request, and publishes Axis_0i.state (tasks/README.md: the interface for Main1). */
#include <string.h>

#include "tasks/Axis.h"

#include "drive/drive_frame_types.h"
#include "plc_runtime/plc_api.h"
#include "tasks/AxisConfig.h"
#include "tasks/axis_ff.h"
#include "tasks/axis_interface.h"
#include "tasks/axis_quickstop.h"
#include "tasks/axis_start.h"
#include "tasks/motion/mc_blocks.h"

typedef struct AxisProgram {
    int index;
    MC_Axis axis;
    const AxisRequest *req;
    AxisState *state;
    const DriveStatus *bus[AXIS_COUNT];   /* every drive's status: start rules, brake */
    MC_AxisParams par[AXIS_COUNT];
    uint8_t power_old;
    uint16_t refused;                     /* start refusal shown (until reset or power falls) */
    uint8_t blocked;                      /* power held off until the request falls */
    uint16_t last_error;
    MC_Power_typ power;
    MC_Home_typ home;
    MC_Stop_typ stop;
    MC_Reset_typ reset;
    MC_BR_MoveCyclicPosition_typ move;
    MC_BR_CyclicWrite_typ write;
    MC_ReadStatus_typ read_status;
    MC_ReadAxisError_typ read_error;
    MC_ReadActualPosition_typ read_position;
    MC_ReadActualTorque_typ read_torque;
    MC_BR_ReadCyclicPosition_typ read_cyclic;
    AxisFf ff;                            /* the drive's Fig. 6.4 parameters */
    AxisQuickStop qs;                     /* the drive's quick-stop deceleration */
} AxisProgram;

static AxisProgram axes[AXIS_COUNT] = {{.index = 0}, {.index = 1}, {.index = 2}, {.index = 3}};

static int axis_init(PlcContext *ctx, void *user)
{
    AxisProgram *p = user;
    int i = p->index;
    const AxisBinding *b = axis_config_binding(i);
    memset(&p->axis, 0, sizeof p->axis);
    if (!b || !b->configured) {
        plc_log(ctx, PLC_LOG_ERROR, "Axis_0%d: AxisConfig must run before it in class #1", i);
        return -1;
    }
    const void *rq;
    void *stp;
    if (plc_pv_view(ctx, b->pv_request, &axis_request_type, &rq) != 0 ||
        plc_pv_edit(ctx, b->pv_state, &axis_state_type, &stp) != 0) {
        plc_log(ctx, PLC_LOG_ERROR, "Axis_0%d: must run in task class #1 with AxisConfig", i);
        return -1;
    }
    p->req = rq;
    p->state = stp;
    for (int j = 0; j < AXIS_COUNT; j++) {
        const AxisBinding *bj = axis_config_binding(j);
        const void *sp = NULL;
        p->bus[j] = NULL;
        p->par[j] = bj->par;
        if (bj->bound && plc_pv_view(ctx, bj->pv_status, &drive_status_type, &sp) == 0)
            p->bus[j] = sp;
    }
    if (b->bound) {
        void *cmd;
        if (plc_pv_edit(ctx, b->pv_command, &drive_command_type, &cmd) != 0) {
            plc_log(ctx, PLC_LOG_ERROR, "Axis_0%d: cannot write %s", i, drive_command_pv[i]);
            return -1;
        }
        const DriveStatus *master = b->brake_master >= 0 ? p->bus[b->brake_master] : NULL;
        if (mc_axis_bind(&p->axis, cmd, p->bus[i], master, &b->par) != 0) {
            plc_log(ctx, PLC_LOG_ERROR, "Axis_0%d: invalid axis parameters", i);
            return -1;
        }
    }
    MC_Axis *ax = &p->axis;
    p->power = (MC_Power_typ){.Axis = ax};
    p->home = (MC_Home_typ){.Axis = ax, .HomingMode = mcHOME_DEFAULT}; /* restore after a lost reference */
    p->stop = (MC_Stop_typ){.Axis = ax};
    p->reset = (MC_Reset_typ){.Axis = ax};
    p->move = (MC_BR_MoveCyclicPosition_typ){.Axis = ax};
    p->write = (MC_BR_CyclicWrite_typ){.Axis = ax};
    p->read_status = (MC_ReadStatus_typ){.Axis = ax, .Enable = 1};
    p->read_error = (MC_ReadAxisError_typ){.Axis = ax, .Enable = 1};
    p->read_position = (MC_ReadActualPosition_typ){.Axis = ax, .Enable = 1};
    p->read_torque = (MC_ReadActualTorque_typ){.Axis = ax, .Enable = 1};
    p->read_cyclic = (MC_BR_ReadCyclicPosition_typ){.Axis = ax, .Enable = 1};
    axis_ff_init(&p->ff, ax);
    axis_quickstop_init(&p->qs, ax);
    p->power_old = 0;
    p->refused = 0;
    p->blocked = 0;
    p->last_error = 0;
    return 0;
}

/* Thesis 8.3 on the rising edge of the power request: a refusal keeps the drive off (and
 * is reported once) until the request falls; a reset clears the message only, so a start
 * is always a new power edge that the rules see. */
static void start_rules(PlcContext *ctx, AxisProgram *p)
{
    uint8_t power = p->req->power;
    if (power && !p->power_old && p->axis.bound && !p->axis.power) {
        p->refused = axis_start_check(p->index, p->bus, p->par);
        p->blocked = p->refused != 0;
        if (p->refused)
            plc_fail(ctx, PLC_FAIL_WARNING, p->refused, "axis %d not started: %s", p->index + 1,
                     mc_error_text(p->refused));
    }
    if (!power)
        p->refused = p->blocked = 0;
    if (p->req->reset)
        p->refused = 0;
    p->power_old = power;
}

static void ff_wanted(const AxisRequest *rq, double want[AXIS_FF_PARAMS])
{
    want[0] = rq->ff_kv_torque;
    want[1] = rq->ff_inertia;
    want[2] = rq->ff_torque_pos;
    want[3] = rq->ff_torque_neg;
}

static void run_blocks(AxisProgram *p)
{
    const AxisRequest *rq = p->req;
    p->power.Enable = rq->power && !p->blocked;
    MC_Power(&p->power);
    p->reset.Execute = rq->reset;
    MC_Reset(&p->reset);
    p->home.Execute = rq->home;
    p->home.Position = p->axis.par.home_position;
    MC_Home(&p->home);
    p->stop.Execute = rq->stop;
    p->stop.Deceleration = rq->stop_decel;
    MC_Stop(&p->stop);
    p->move.Enable = rq->cyclic && !rq->stop;
    p->move.CyclicPosition = rq->s_set;
    MC_BR_MoveCyclicPosition(&p->move);
    p->write.Enable = rq->cyclic;
    p->write.Value = rq->torque_load;
    MC_BR_CyclicWrite(&p->write);
    MC_ReadStatus(&p->read_status);
    MC_ReadAxisError(&p->read_error);
    MC_ReadActualPosition(&p->read_position);
    MC_ReadActualTorque(&p->read_torque);
    MC_BR_ReadCyclicPosition(&p->read_cyclic);
    /* an axis without a drive has no parameters; the quick-stop read goes first, and the
     * channel is its own while it is in flight */
    if (p->axis.bound && (p->qs.decel > 0.0 || !axis_quickstop_step(&p->qs))) {
        double want[AXIS_FF_PARAMS];
        ff_wanted(rq, want);
        axis_ff_step(&p->ff, want);
    }
}

/* The error to show: the axis error, else a start refusal, else a block's refusal. */
static uint16_t current_error(const AxisProgram *p)
{
    if (p->axis.error_id)
        return p->axis.error_id;
    if (p->refused)
        return p->refused;
    const uint16_t ids[] = {p->power.Error ? p->power.ErrorID : 0,
                            p->home.Error ? p->home.ErrorID : 0,
                            p->stop.Error ? p->stop.ErrorID : 0,
                            p->reset.Error ? p->reset.ErrorID : 0,
                            p->move.Error ? p->move.ErrorID : 0,
                            p->write.Error ? p->write.ErrorID : 0,
                            p->read_status.Error ? p->read_status.ErrorID : 0};
    for (size_t k = 0; k < PLC_COUNT(ids); k++)
        if (ids[k])
            return ids[k];
    return 0;
}

static void copy_text(char *dst, const char *src)
{
    size_t n = 0;
    for (; src[n] && n + 1 < AXIS_TEXT_MAX; n++)
        dst[n] = src[n];
    dst[n] = '\0';
}

static void publish(AxisProgram *p)
{
    AxisState *s = p->state;
    const MC_Axis *ax = &p->axis;
    uint16_t id = current_error(p);
    s->state = ax->state;
    s->bound = (uint8_t)ax->bound;
    s->power_on = p->power.Status;
    s->homed = ax->bound && mc_axis_homed(ax);
    if (p->home.Busy)
        s->restored = 0;
    else if (p->home.Done)
        s->restored = p->home.Restored;
    s->cyclic_active = p->move.Active;
    s->busy = p->power.Busy || p->home.Busy || p->stop.Busy || p->reset.Busy;
    s->done = p->home.Done || p->stop.Done || p->reset.Done;
    s->stopping = (uint8_t)mc_axis_stopping(ax);
    s->error = id != 0;
    s->warning = p->read_error.Warning;
    s->error_id = id;
    s->drive_error = ax->drive_error;
    if (id && id != p->last_error)
        s->error_count++;
    p->last_error = id;
    copy_text(s->error_text, id == 0 ? "" : ax->error_id ? ax->error_text : mc_error_text(id));
    s->s_act = p->read_position.Position;
    s->v_act = ax->bound ? ax->st->v_act : 0.0;
    s->torque_act = p->read_torque.Torque;
    s->lag_error = ax->bound ? ax->st->lag_error : 0.0;
    s->s_set = ax->bound ? ax->cmd->s_set : 0.0;
    double want[AXIS_FF_PARAMS];
    ff_wanted(p->req, want);
    s->ff_synced = (uint8_t)(ax->bound && axis_ff_synced(&p->ff, want));
    s->ff_error_id = p->ff.error_id;
    s->ff_kv_torque = p->ff.have[0];
    s->ff_inertia = p->ff.have[1];
    s->ff_torque_pos = p->ff.have[2];
    s->ff_torque_neg = p->ff.have[3];
    s->quickstop_decel = p->qs.decel;
    s->quickstop_error_id = p->qs.error_id;
}

static void axis_cyclic(PlcContext *ctx, void *user)
{
    AxisProgram *p = user;
    mc_axis_update(&p->axis);
    start_rules(ctx, p);
    run_blocks(p);
    publish(p);
}

#define AXIS_PROGRAM(i_) {"Axis_0" #i_, axis_init, axis_cyclic, NULL, &axes[i_]}
const PlcProgram axis_programs[AXIS_COUNT] = {AXIS_PROGRAM(0), AXIS_PROGRAM(1), AXIS_PROGRAM(2),
                                              AXIS_PROGRAM(3)};
