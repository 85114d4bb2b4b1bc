/* test_acopos_mc_power.c -- MC_Power (tasks/motion/) against the simulated ACOPOS on the twin's
 * bus timing: a power-off followed by a power-on at any instant of the drive's switch-off
 * sequence (ENABLE low: the brake closes, brake_delay later the controller goes off) ends with
 * the axis powered and never in ErrorStop (soak finding 10: "drive switched off without command"
 * when the new ENABLE reached the drive just after its switch-off had ended). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>
#include "twin/drive_params.h"
#include "tasks/motion/mc_blocks.h"
#include "tests/twin/acopos_axis.h"

#define T 0.0004            /* s: the bus cycle = class #1's cycle (8 current samples) */
#define SAMPLES_PER_BUS 8
#define POWER_TIMEOUT_S 0.5 /* AXIS_POWER_TIMEOUT_S (tasks/AxisConfig.h) */

static AcoposParams P;
static AxisPlant PL0;

/* One drive on the bus as twin/twin.c's twin_bus_cycle has it: the PLC's command
 * is in flight for one bus cycle and acts in the next; the status the PLC reads was measured
 * at the end of the bus cycle before (a command of PLC cycle k is seen in cycle k + 2). */
typedef struct Bus {
    AcoposDrive drive;
    AxisPlant plant;
    DriveCommand cmd_bus, cmd_drive;   /* in flight; what the drive has */
    DriveStatus st_bus, st_now;        /* measured one cycle ago; measured now */
} Bus;

typedef struct Rig {
    Bus bus;
    DriveCommand cmd;   /* the PLC's output */
    DriveStatus st;     /* the PLC's input */
    MC_Axis ax;
    MC_Power_typ power;
    int errorstop_cycles;   /* cycles the axis spent in ErrorStop */
    uint16_t first_error;
} Rig;

static const MC_AxisParams AXIS_PAR = {
    .cycle_s = T, .home_position = 0.0, .home_tolerance = 0.22,
    .s_min = -0.70 * 22.0, .s_max = 1.60 * 22.0,       /* MODEL.md arm limits x GearRatio 22 */
    .speed_max = 628.0, .jump_max = 628.0 * T, .stop_decel = 3141.6,
    .power_timeout_s = POWER_TIMEOUT_S, .home_timeout_s = 0.1};

static void simulate(Bus *b)
{
    for (int j = 0; j < SAMPLES_PER_BUS; j++)
        axis_sample(&b->drive, &b->plant, &b->cmd_drive);
    acopos_status(&b->drive, &b->st_now);
}

static void bus_cycle(Bus *b, const DriveCommand *cmd, DriveStatus *st)
{
    *st = b->st_bus;
    b->st_bus = b->st_now;
    b->cmd_drive = b->cmd_bus;
    b->cmd_bus = *cmd;
    simulate(b);
}

static int setup(void **state)
{
    (void)state;
    if (acopos_axis1_load(&P, &PL0) != 0)
        return -1;
    return PL0.J > 0 && P.brake_delay > 0 ? 0 : -1;
}

static void rig_init(Rig *r)
{
    memset(r, 0, sizeof *r);
    acopos_init(&r->bus.drive, &P);
    r->bus.plant = PL0;
    simulate(&r->bus);   /* power on one bus cycle before the PLC's first (twin_init) */
    r->bus.st_bus = r->bus.st_now;
    bus_cycle(&r->bus, &r->cmd, &r->st);
    assert_int_equal(mc_axis_bind(&r->ax, &r->cmd, &r->st, NULL, &AXIS_PAR), 0);
    r->power.Axis = &r->ax;
}

/* One PLC cycle: the bus, the NC manager's part, MC_Power with Enable. */
static void plc_cycle(Rig *r, int enable)
{
    bus_cycle(&r->bus, &r->cmd, &r->st);
    mc_axis_update(&r->ax);
    r->power.Enable = (uint8_t)enable;
    MC_Power(&r->power);
    if (r->ax.state == MC_STATE_ERRORSTOP) {
        if (!r->errorstop_cycles)
            r->first_error = r->ax.error_id;
        r->errorstop_cycles++;
    }
}

static int cycles_of(double s) { return (int)ceil(s / T - 1e-9); }

/* Enable until Status (within the power timeout), then n cycles on. */
static void power_up(Rig *r, int n)
{
    int k;
    for (k = 0; k <= cycles_of(POWER_TIMEOUT_S) && !r->power.Status; k++)
        plc_cycle(r, 1);
    assert_true(r->power.Status);
    for (k = 0; k < n; k++)
        plc_cycle(r, 1);
}

/* Enable for `on` cycles (power_up: until Status, then `on`; or just `on` cycles), low for
 * `off` cycles, then high until Status or the power timeout and 10 cycles more. 1 when the axis
 * is powered at the end (the drive enabled, its brake open, Standstill) and was never in
 * ErrorStop; else 0 with what happened on stderr. */
static int cycle_power(int on, int wait_status, int off)
{
    Rig r;
    int k;
    rig_init(&r);
    if (wait_status)
        power_up(&r, on);
    else
        for (k = 0; k < on; k++)
            plc_cycle(&r, 1);
    for (k = 0; k < off; k++)
        plc_cycle(&r, 0);
    for (k = 0; k <= cycles_of(POWER_TIMEOUT_S) && !r.power.Status && !r.power.Error; k++)
        plc_cycle(&r, 1);
    for (k = 0; k < 10; k++)   /* powered stays powered */
        plc_cycle(&r, 1);
    int ok = !r.errorstop_cycles && !r.power.Error && r.power.Status &&
             (r.st.status & DRIVE_ST_ENABLED) && (r.st.status & DRIVE_ST_BRAKE_OPEN) &&
             r.ax.state == MC_STATE_STANDSTILL;
    if (!ok)
        fprintf(stderr, "on %d cycles%s, off %d: ErrorStop for %d cycles (first error %u: %s), "
                "MC_Power Error %d ErrorID %u Status %d, drive status 0x%x\n", on,
                wait_status ? " after Status" : "", off, r.errorstop_cycles, r.first_error,
                mc_error_text(r.first_error), r.power.Error, r.power.ErrorID, r.power.Status,
                r.st.status);
    return ok;
}

/* Powered, then off and Enable high again after `off` cycles, at every instant from the next
 * cycle to past the drive's switch-off (brake_delay = 25 ms = 62.5 cycles, + the 2-cycle round
 * trip and a margin): each time the axis is powered again within the power timeout and was
 * never in ErrorStop. Before the fix off = 63 and 64 failed with 1102: the new ENABLE reached
 * the drive just after its switch-off had ended, and MC_Power took the status of the moment
 * before ("enabled, brake open") for the switch-on. */
static void test_power_off_then_on_at_every_instant(void **state)
{
    (void)state;
    int failed = 0, last = cycles_of(P.brake_delay) + 8;
    for (int off = 1; off <= last; off++)
        failed += !cycle_power(10, 1, off);
    assert_int_equal(failed, 0);
}

/* The same from a power-up not yet confirmed: Enable for `on` cycles (the drive switching on,
 * its brake opening brake_delay later, or just opened: the status of it not yet seen), low for
 * `off` cycles, high again, every pair up to past brake_delay + the round trip. Before the fix
 * on >= 63 with off = 63 or 64 failed with 1102 (the brake had opened, the same race). */
static void test_power_off_while_switching_on(void **state)
{
    (void)state;
    int failed = 0, last = cycles_of(P.brake_delay) + 8;
    for (int on = 1; on <= last; on++)
        for (int off = 1; off <= last; off++)
            failed += !cycle_power(on, 0, off);
    assert_int_equal(failed, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_power_off_then_on_at_every_instant, setup),
        cmocka_unit_test_setup(test_power_off_while_switching_on, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
