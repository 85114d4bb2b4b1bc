/* twin.c -- the digital twin's composition (twin.h): the bus with one cycle of delay each way,
 * four ACOPOS drives and the robot plant, 8 current-loop samples per bus cycle, plant faults
 * as drive faults; and its registration as the I/O driver "twin". */
#include "twin/twin.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "drive/drive_frame_types.h"
#include "plc_runtime/plc_iodriver.h"

/* The source tree's drive table: twin.mk passes its absolute path (make install: the installed one). */
#ifndef TWIN_DEFAULT_DRIVE_PARAMS
#define TWIN_DEFAULT_DRIVE_PARAMS "twin/acopos.params"
#endif

/* --- the composition -------------------------------------------------------------------- */

/* One current-loop sample of every drive, then 50 us of the plant with those currents. */
static void sample(Twin *tw)
{
    double theta_m[DRIVE_AXES], omega_m[DRIVE_AXES], current[DRIVE_AXES];
    int brake[DRIVE_AXES], axis = -1;
    plant_motor_state(tw->plant, theta_m, omega_m);
    for (int i = 0; i < DRIVE_AXES; i++)
        current[i] = acopos_sample(&tw->drive[i], &tw->cmd_drive[i],
                                   tw->encoder_fault[i] ? NAN : theta_m[i], omega_m[i], &brake[i]);
    PlantStatus ps = plant_step(tw->plant, current, brake, ACOPOS_CURRENT_SAMPLE_NS * 1e-9, &axis);
    if (ps == PLANT_END_STOP && axis >= 0 && axis < DRIVE_AXES) {
        acopos_fault(&tw->drive[axis], DRIVE_ERR_END_STOP);
        tw->stats.end_stops++;
    } else if (ps != PLANT_OK) {
        /* The robot stands at its pose before the call: every drive is told, every sample it
         * lasts (so a reset clears it only once the plant moves again). */
        for (int i = 0; i < DRIVE_AXES; i++)
            acopos_fault(&tw->drive[i], DRIVE_ERR_PLANT);
        tw->stats.plant_failures++;
    }
}

/* The world over one bus cycle [t, t + T) on the commands the drives have; the statuses
 * measured at its end into st_now. */
static void simulate(Twin *tw)
{
    for (int j = 0; j < TWIN_SAMPLES_PER_BUS; j++)
        sample(tw);
    for (int i = 0; i < DRIVE_AXES; i++)
        acopos_status(&tw->drive[i], &tw->st_now[i]);
    tw->t_ns += TWIN_BUS_CYCLE_NS;
}

int twin_init(Twin *tw, const DriveParamSet *dp, const PlantParams *pp, const double theta0[4],
              ParseError *err)
{
    memset(tw, 0, sizeof *tw);
    tw->dp = *dp;
    tw->pp = *pp;
    tw->plant = plant_create(&tw->pp, theta0, err);
    if (!tw->plant)
        return -1;
    for (int i = 0; i < DRIVE_AXES; i++) {
        acopos_init(&tw->drive[i], &tw->dp.axis[i]);
        tw->h_cmd[i] = tw->h_st[i] = -1;
    }
    /* Power on one bus cycle before the PLC's time 0, drives off (command all zero). */
    tw->t_ns = -TWIN_BUS_CYCLE_NS;
    simulate(tw);
    memcpy(tw->st_bus, tw->st_now, sizeof tw->st_bus);
    memset(&tw->stats, 0, sizeof tw->stats);
    return 0;
}

void twin_bus_cycle(Twin *tw, const DriveCommand cmd[DRIVE_AXES], DriveStatus st[DRIVE_AXES])
{
    memcpy(st, tw->st_bus, sizeof tw->st_bus);             /* measured one cycle ago */
    memcpy(tw->st_bus, tw->st_now, sizeof tw->st_bus);     /* measured now: next cycle's */
    memcpy(tw->cmd_drive, tw->cmd_bus, sizeof tw->cmd_drive); /* taken one cycle ago: arrives */
    memcpy(tw->cmd_bus, cmd, sizeof tw->cmd_bus);          /* taken now: in flight */
    simulate(tw);
    tw->stats.bus_cycles++;
}

void twin_set_encoder_fault(Twin *tw, int axis, int on)
{
    if (axis >= 0 && axis < DRIVE_AXES)
        tw->encoder_fault[axis] = on != 0;
}

void twin_free(Twin *tw)
{
    plant_destroy(tw->plant);
    tw->plant = NULL;
}

/* --- the I/O driver "twin" ------------------------------------------------------------------ */

/* "A, B, C, D" -> four finite numbers; 0 or -1. */
static int parse_theta0(const char *s, double th[4])
{
    const char *p = s;
    for (int i = 0; i < 4; i++) {
        char *end;
        errno = 0;
        th[i] = strtod(p, &end);
        if (end == p || errno || !isfinite(th[i]))
            return -1;
        p = end;
        while (*p == ' ' || *p == '\t')
            p++;
        if (i < 3) {
            if (*p != ',')
                return -1;
            p++;
        }
    }
    return *p == '\0' ? 0 : -1;
}

static int twin_driver_init(PlcIoSetup *io, const char *const *options, void *user)
{
    Twin **slot = user;
    char text[PARSE_ERROR_TEXT_MAX];
    ParseError perr;
    DriveParamSet dp;
    PlantParams pp;
    double theta0[4] = {0, 0, 0, 0};
    for (int i = 0; options[i]; i++)
        if (strncmp(options[i], "drive_params=", 13) != 0 && strncmp(options[i], "plant=", 6) != 0 &&
            strncmp(options[i], "theta0=", 7) != 0 && strncmp(options[i], "safe_stop=", 10) != 0) {
            plc_io_fail(io, "unknown option '%.*s' (drive_params, plant, theta0, safe_stop)",
                        (int)strcspn(options[i], "="), options[i]);
            return -1;
        }
    if (plc_io_cycle_ns(io) != TWIN_BUS_CYCLE_NS) {
        plc_io_fail(io, "the bus cycle (task class #1's cycle) is %lld ns; the twin runs %d "
                    "current-loop samples of %d ns: it needs %d ns", (long long)plc_io_cycle_ns(io),
                    TWIN_SAMPLES_PER_BUS, ACOPOS_CURRENT_SAMPLE_NS, TWIN_BUS_CYCLE_NS);
        return -1;
    }
    const char *dpath = plc_io_option(options, "drive_params"), *ppath = plc_io_option(options, "plant");
    const char *th = plc_io_option(options, "theta0"), *ss = plc_io_option(options, "safe_stop");
    TwinSafeStop stop = TWIN_STOP_PATH;
    if (ss && strcmp(ss, "path") != 0 && strcmp(ss, "drive") != 0) {
        plc_io_fail(io, "safe_stop: '%s' is neither path (the bus master's common ramp) nor drive "
                    "(each drive's own quick stop)", ss);
        return -1;
    }
    if (ss && strcmp(ss, "drive") == 0)
        stop = TWIN_STOP_DRIVE;
    if (th && parse_theta0(th, theta0) != 0) {
        plc_io_fail(io, "theta0: '%s' is not four numbers A, B, C, D (rad)", th);
        return -1;
    }
    if (drive_params_load(dpath ? dpath : TWIN_DEFAULT_DRIVE_PARAMS, &dp, &perr) != 0) {
        plc_io_fail(io, "drive_params: %s", parse_error_text(&perr, text, sizeof text));
        return -1;
    }
#ifdef TWIN_DEFAULT_PLANT /* the installed plc: the installed plant file (make install) */
    if (!ppath)
        ppath = TWIN_DEFAULT_PLANT;
#endif
    plant_params_default(&pp);
    if (ppath && plant_params_load(ppath, &pp, &perr) != 0) {
        plc_io_fail(io, "plant: %s", parse_error_text(&perr, text, sizeof text));
        return -1;
    }
    Twin *tw = calloc(1, sizeof *tw);
    if (!tw) {
        plc_io_fail(io, "out of memory");
        return -1;
    }
    if (twin_init(tw, &dp, &pp, theta0, &perr) != 0) {
        plc_io_fail(io, "plant: %s", parse_error_text(&perr, text, sizeof text));
        free(tw);
        return -1;
    }
    tw->safe_stop = stop;
    *slot = tw;
    for (int i = 0; i < DRIVE_AXES; i++) {
        tw->h_cmd[i] = plc_io_declare_output(io, drive_command_pv[i], &drive_command_type, NULL);
        tw->h_st[i] = plc_io_declare_input(io, drive_status_pv[i], &drive_status_type, NULL);
        if (tw->h_cmd[i] < 0 || tw->h_st[i] < 0) {
            plc_io_fail(io, "cannot declare %s / %s (status %d / %d)", drive_command_pv[i],
                        drive_status_pv[i], tw->h_cmd[i], tw->h_st[i]);
            return -1; /* exit frees */
        }
    }
    return 0;
}

/* The ramp can run only on drives that follow set positions: each one enabled in position
 * mode, in its frame and in its status, with no fault and no quick stop of its own. */
static int drives_follow(const Twin *tw, const DriveCommand cmd[DRIVE_AXES])
{
    for (int i = 0; i < DRIVE_AXES; i++) {
        uint32_t st = tw->st_seen[i].status;
        if (!(cmd[i].control & DRIVE_CTRL_ENABLE) || (cmd[i].control & DRIVE_CTRL_QUICKSTOP) ||
            cmd[i].mode != DRIVE_MODE_POSITION || !(st & DRIVE_ST_ENABLED) ||
            (st & (DRIVE_ST_FAULT | DRIVE_ST_QUICKSTOP)))
            return 0;
    }
    return 1;
}

/* Service mode: the PLC stopped cycling, its outputs are frozen. The bus master stops the
 * axes in its own bus cycle (twin.h TwinSafeStop): the common ramp of sync_stop.h from the
 * last fresh frame, then DRIVE_CTRL_QUICKSTOP (the drives' own stop's end: hold, brake, off);
 * when it cannot plan (no measured set speed, no fresh frame in the last SYNC_STOP_STALE_MAX
 * bus cycles, a drive not following set positions) or a drive fails during the ramp, every
 * drive gets QUICKSTOP at once (each one's own ramp from the speed it has, acopos_drive.h). */
static void safe_stop(Twin *tw, DriveCommand cmd[DRIVE_AXES])
{
    if (tw->stop_phase == 0) { /* the first service-mode bus cycle */
        double a_q[DRIVE_AXES];
        for (int i = 0; i < DRIVE_AXES; i++)
            a_q[i] = tw->dp.axis[i].quickstop_decel; /* the drives' own ramp's deceleration */
        int ok = tw->safe_stop == TWIN_STOP_PATH && drives_follow(tw, cmd) &&
                 sync_stop_plan(&tw->sync, a_q) == 0;
        tw->stop_phase = ok ? 1 : 2;
        if (ok)
            tw->stats.syncstop_stops++;
        else
            tw->stats.syncstop_fallbacks++;
    } else if (tw->stop_phase == 1 && !drives_follow(tw, cmd)) {
        tw->stop_phase = 2; /* a drive faulted or went off: the others stop on their own */
        tw->stats.syncstop_fallbacks++;
    }
    int quickstop = tw->stop_phase >= 2;
    if (tw->stop_phase == 1 || tw->stop_phase == 3) {
        double s_set[DRIVE_AXES];
        int ended = sync_stop_next(&tw->sync, s_set);
        for (int i = 0; i < DRIVE_AXES; i++) {
            cmd[i].s_set = s_set[i];
            cmd[i].torque_load = 0.0; /* the frozen one was for the path's acceleration */
        }
        tw->stats.syncstop_cycles += !ended;
        if (ended)
            tw->stop_phase = 3; /* the ramp's end sent: the drives' quick-stop end from now on */
        quickstop = ended;
    }
    for (int i = 0; i < DRIVE_AXES; i++)
        cmd[i].control |= quickstop ? DRIVE_CTRL_QUICKSTOP : 0u;
    tw->stats.quickstop_cycles += quickstop != 0;
}

static void twin_driver_cycle(PlcIoBus *bus, int64_t t_ns, void *user)
{
    Twin *tw = *(Twin **)user;
    DriveCommand cmd[DRIVE_AXES];
    DriveStatus st[DRIVE_AXES];
    /* The twin keeps its own time, one bus cycle per call: in real time a skipped slot (the
     * runtime counts it) is time the simulated world does not advance. */
    if (t_ns > tw->t_ns) {
        tw->stats.time_slips += (uint64_t)((t_ns - tw->t_ns) / TWIN_BUS_CYCLE_NS);
        tw->t_ns = t_ns; /* the world stood still meanwhile */
    }
    for (int i = 0; i < DRIVE_AXES; i++)
        memcpy(&cmd[i], plc_io_output(bus, tw->h_cmd[i]), sizeof cmd[i]);
    if (plc_io_service_mode(bus)) {
        safe_stop(tw, cmd);
    } else {
        double s_set[DRIVE_AXES];
        if (tw->stop_phase != 0) { /* service mode was left: a new history */
            tw->stop_phase = 0;
            sync_stop_reset(&tw->sync);
        }
        for (int i = 0; i < DRIVE_AXES; i++)
            s_set[i] = cmd[i].s_set;
        sync_stop_observe(&tw->sync, s_set, TWIN_BUS_CYCLE_NS * 1e-9);
    }
    twin_bus_cycle(tw, cmd, st);
    for (int i = 0; i < DRIVE_AXES; i++)
        memcpy(plc_io_input(bus, tw->h_st[i]), &st[i], sizeof st[i]);
    memcpy(tw->st_seen, st, sizeof tw->st_seen);
}

static void twin_driver_exit(void *user)
{
    Twin **slot = user;
    if (*slot) {
        twin_free(*slot);
        free(*slot);
        *slot = NULL;
    }
}

static Twin *the_twin; /* one twin per process: the driver's instance */

Twin *twin_driver_instance(void)
{
    return the_twin;
}

int twin_register(void)
{
    PlcIoDriver d = {"twin", twin_driver_init, twin_driver_cycle, twin_driver_exit, &the_twin};
    return plc_io_register_driver(&d);
}
