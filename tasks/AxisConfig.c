/* AxisConfig.c -- the configuration task of Figure 8.1: in its init part it binds each of
 * the four axes to its drive's bus variables (gAxis01..04.command / .status, declared by the
 * I/O driver; drive/drive_frame_types.h names them), declares the axis interface (Axis_0i.request / .state / .config) and converts
 * the parameter set (robot_param_default) to each axis' motor-side limits. */
#include "tasks/AxisConfig.h"

#include <math.h>
#include <string.h>

#include "drive/drive_frame_types.h"
#include "robot/robot_param.h"

static AxisBinding binding[AXIS_COUNT];

const AxisBinding *axis_config_binding(int i)
{
    return (i >= 0 && i < AXIS_COUNT) ? &binding[i] : NULL;
}

static void axis_name(char *dst, const char *prefix, int n, const char *suffix)
{
    size_t k = 0;
    for (; *prefix; prefix++)
        dst[k++] = *prefix;
    dst[k++] = (char)('0' + n);
    for (; *suffix; suffix++)
        dst[k++] = *suffix;
    dst[k] = '\0';
}

/* Axis i's parameters from the robot's parameter set, motor side. */
static void axis_params(const RobotParameter *rp, int i, double cycle_s, MC_AxisParams *par,
                        AxisConfigData *cfg)
{
    double gear = i < 3 ? rp->GearRatio : rp->GearRatioAxis4;
    memset(par, 0, sizeof *par);
    par->cycle_s = cycle_s;
    par->home_position = 0.0 * gear;        /* home: every theta = 0 (MODEL.md) */
    par->home_tolerance = AXIS_HOME_TOLERANCE_ARM * gear;
    par->s_min = i < 3 ? rp->ThetaMin * gear : -INFINITY;   /* axis 4: no arm limit */
    par->s_max = i < 3 ? rp->ThetaMax * gear : INFINITY;
    par->speed_max = rp->MotorSpeedMax;
    par->jump_max = rp->MotorSpeedMax * cycle_s;
    par->stop_decel = AXIS_STOP_DECEL_MOTOR;
    par->power_timeout_s = AXIS_POWER_TIMEOUT_S;
    par->home_timeout_s = AXIS_HOME_TIMEOUT_S;
    *cfg = (AxisConfigData){gear, par->home_position, par->home_tolerance, par->s_min,
                            par->s_max, par->speed_max, par->jump_max, par->stop_decel,
                            i == 1 || i == 2 ? 0 : -1, 0};
}

static int declare(PlcContext *ctx, const char *name, const PlcType *t, const void *init)
{
    int h = plc_pv_declare_typed(ctx, name, t, "", 0, init);
    if (h < 0)
        plc_log(ctx, PLC_LOG_ERROR, "AxisConfig: cannot declare %s (error %d)", name, h);
    return h;
}

static int axis_config_init(PlcContext *ctx, void *user)
{
    (void)user;
    RobotParameter rp;
    robot_param_default(&rp);
    double cycle_s = (double)plc_cycle_time_ns(ctx) * 1e-9;
    if (plc_task_class(ctx) != 1 || !(cycle_s > 0)) {
        plc_log(ctx, PLC_LOG_ERROR, "AxisConfig: must run in task class #1 (the bus cycle)");
        return -1;
    }
    for (int i = 0; i < AXIS_COUNT; i++) {
        AxisBinding *b = &binding[i];
        AxisConfigData cfg;
        char name[PLC_PV_NAME_MAX];
        memset(b, 0, sizeof *b);
        axis_params(&rp, i, cycle_s, &b->par, &cfg);
        b->brake_master = cfg.brake_master;
        b->pv_command = plc_pv_find(ctx, drive_command_pv[i]);
        b->pv_status = plc_pv_find(ctx, drive_status_pv[i]);
        const void *probe;
        PlcPvInfo info;
        b->bound = b->pv_command >= 0 && b->pv_status >= 0 &&
                   plc_pv_view(ctx, b->pv_command, &drive_command_type, &probe) == 0 &&
                   plc_pv_view(ctx, b->pv_status, &drive_status_type, &probe) == 0 &&
                   plc_pv_info(ctx, b->pv_command, &info) == 0 && info.owner_class == 1;
        if (!b->bound)
            plc_log(ctx, PLC_LOG_WARN, "AxisConfig: axis %d has no drive: %s (DriveCommand, "
                    "class #1) / %s (DriveStatus) not declared by an I/O driver; its blocks "
                    "report ErrorID %d", i + 1, drive_command_pv[i], drive_status_pv[i],
                    MC_ERR_AXIS_INVALID);
        cfg.bound = (uint8_t)b->bound;
        AxisRequest req = {0};
        AxisState st = {0};
        st.bound = cfg.bound;
        axis_name(name, "Axis_0", i, ".request");
        b->pv_request = declare(ctx, name, &axis_request_type, &req);
        axis_name(name, "Axis_0", i, ".state");
        b->pv_state = declare(ctx, name, &axis_state_type, &st);
        axis_name(name, "Axis_0", i, ".config");
        b->pv_config = declare(ctx, name, &axis_config_type, &cfg);
        if (b->pv_request < 0 || b->pv_state < 0 || b->pv_config < 0)
            return -1;
        b->configured = 1;
    }
    return 0;
}

const PlcProgram axis_config_program = {"AxisConfig", axis_config_init, NULL, NULL, NULL};
