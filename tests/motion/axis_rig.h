/* axis_rig.h -- the axis-layer tests' rig: one MC_Axis bound to the fake drive of fake_drive.h
 * on the bus, stepped one bus cycle at a time (the bus, then the NC manager's part). One rig
 * per test program (its state is the including file's, as in tests/main1/main1_harness.h). */
#ifndef TESTS_MOTION_AXIS_RIG_H
#define TESTS_MOTION_AXIS_RIG_H

#include <string.h>

#include "tasks/motion/mc_blocks.h"
#include "tests/motion/fake_drive.h"

#define T 0.0004   /* s: the bus cycle = class #1 cycle of Figure 8.1 */

static DriveCommand cmd;
static DriveStatus st;
static FakeDrive drv;
static MC_Axis ax;
static MC_AxisParams params;

/* The axis of MODEL.md (arm limits x GearRatio 22, the drive's 628 rad/s) with the given home
 * tolerance [rad motor], bound to a fresh fake drive at 0.002 rad. */
static inline void rig_bind(double home_tolerance)
{
    const MC_AxisParams p = {
        .cycle_s = T, .home_position = 0.0, .home_tolerance = home_tolerance,
        .s_min = -0.70 * 22.0, .s_max = 1.60 * 22.0,
        .speed_max = 628.0, .jump_max = 628.0 * T, .stop_decel = 1000.0,
        .power_timeout_s = 0.1, .home_timeout_s = 0.1};
    params = p;
    memset(&cmd, 0, sizeof cmd);
    fake_drive_init(&drv, 0.002);
    st = drv.out;
    assert_int_equal(mc_axis_bind(&ax, &cmd, &st, NULL, &params), 0);
}

/* The start of a PLC cycle: the bus, then the NC manager's part. */
static inline void bus(void)
{
    fake_drive_step(&drv, &cmd, &st, T);
    mc_axis_update(&ax);
}

#endif
