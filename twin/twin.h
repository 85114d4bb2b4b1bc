/* twin.h -- the digital twin as an I/O driver ("twin"): the simulated POWERLINK bus with one
 * bus cycle of delay each way, four ACOPOS drives (acopos_drive.h) and the robot
 * (robot_plant.h), 8 current-loop samples of 50 us per bus cycle of 400 us.
 *
 * Timing (bus cycle T = 400 us, t_n = n T; bus cycle n is the driver cycle at t_n, which feeds
 * the class-#1 cycle n+1 released at t_n):
 *   - command: class-#1 cycle m (released t_{m-1}) writes gAxis0i.command; the bus takes it at
 *     t_m (bus cycle m); it reaches the drive one bus cycle later, at t_{m+1}: the drive's
 *     samples at t_{m+1} + j 50 us, j = 0..7, run on it (its position loop takes s_set at j = 0);
 *   - status: the drive's status measured at t_n (after the samples of [t_{n-1}, t_n)) reaches
 *     class #1 one bus cycle later: the bus publishes it at t_{n+1}, class-#1 cycle n+2 latches it.
 *   Round trip: a command of class-#1 cycle m shows in the status class-#1 cycle m+4 latches
 *   (the drive acts at t_{m+1}, measured at t_{m+2}, on the bus at t_{m+3}).
 *   Bus cycle n therefore: publish the status measured at t_{n-1}; keep the one measured at t_n;
 *   hand the command taken at t_{n-1} to the drives; take the new one; simulate [t_n, t_{n+1})
 *   (8 x: every drive samples the plant, the plant integrates 50 us with the currents held).
 *   At create the twin simulates one bus cycle with the drives off (power on before the PLC):
 *   the first statuses class #1 sees are measured, not blank.
 * Faults of the plant become drive faults: an end stop -> DRIVE_ERR_END_STOP on that axis, a
 * solver failure or bad input -> DRIVE_ERR_PLANT on every axis (the robot stands).
 *
 * Not cyclic PLC code (the outside world): allocates at create; a bus cycle is bounded and
 * allocation-free (CVODE's memory is the plant's, made at create). */
#ifndef TWIN_H
#define TWIN_H

#include <stdint.h>

#include "drive/drive_frame.h"
#include "common/parse_error.h"
#include "twin/acopos_drive.h"
#include "twin/drive_params.h"
#include "twin/robot_plant.h"
#include "twin/sync_stop.h"

#define TWIN_SAMPLES_PER_BUS 8                          /* current-loop samples per bus cycle */
#define TWIN_BUS_CYCLE_NS (TWIN_SAMPLES_PER_BUS * ACOPOS_CURRENT_SAMPLE_NS) /* 400 us */
#define TWIN_PATH_MAX 512

typedef struct TwinStats {
    uint64_t bus_cycles;
    uint64_t end_stops;        /* plant end-stop hits turned into drive faults */
    uint64_t plant_failures;   /* solver failures / bad input turned into DRIVE_ERR_PLANT */
    uint64_t time_slips;       /* as a driver: bus cycles the world did not simulate (real
                                * time, slots the runtime skipped; never when emulated) */
    uint64_t quickstop_cycles; /* as a driver: bus cycles sent with DRIVE_CTRL_QUICKSTOP (service mode) */
    uint64_t syncstop_cycles;  /* as a driver: bus cycles sent with the path-keeping ramp (sync_stop.h) */
    uint64_t syncstop_stops;   /* as a driver: service-mode stops done by the ramp ... */
    uint64_t syncstop_fallbacks; /* ... and by the drives' own quick stop (no plan, or a drive failed) */
} TwinStats;

/* The safe stop in service mode ([io] safe_stop): */
typedef enum TwinSafeStop {
    TWIN_STOP_PATH = 0, /* the bus master's common ramp (sync_stop.h), the drives' quick stop as fallback */
    TWIN_STOP_DRIVE = 1 /* each drive's own quick stop at once (the fallback alone) */
} TwinSafeStop;

typedef struct Twin {
    DriveParamSet dp;
    PlantParams pp;
    AcoposDrive drive[DRIVE_AXES];
    RobotPlant *plant;
    DriveCommand cmd_bus[DRIVE_AXES];   /* taken by the bus at the last bus cycle: in flight */
    DriveCommand cmd_drive[DRIVE_AXES]; /* what the drives have received */
    DriveStatus st_now[DRIVE_AXES];     /* measured at the current bus instant */
    DriveStatus st_bus[DRIVE_AXES];     /* measured one bus cycle earlier: what the bus delivers */
    int64_t t_ns;                       /* the bus instant of the next bus cycle (runtime time:
                                         * the world is simulated up to it) */
    TwinStats stats;
    int h_cmd[DRIVE_AXES], h_st[DRIVE_AXES]; /* process-variable handles (as an I/O driver) */
    int encoder_fault[DRIVE_AXES];      /* twin_set_encoder_fault */
    /* as a driver: the safe stop in service mode */
    TwinSafeStop safe_stop;
    SyncStop sync;                      /* the frames' history and the ramp */
    int stop_phase;                     /* 0 none, 1 the ramp runs, 2 the drives' own quick stop
                                         * (fallback), 3 the ramp ended: its end with QUICKSTOP */
    DriveStatus st_seen[DRIVE_AXES];    /* the statuses the bus delivered last */
} Twin;

/* The twin at rest at arm angles theta0 [rad] (MODEL.md theta), drives off: dp and pp as read
 * and validated (drive_params_load, plant_params_load). 0, or -1 with *err (may be NULL). */
int twin_init(Twin *tw, const DriveParamSet *dp, const PlantParams *pp, const double theta0[4],
              ParseError *err);
/* One bus cycle (above): cmd = the commands class #1 handed over, st = the statuses to publish. */
void twin_bus_cycle(Twin *tw, const DriveCommand cmd[DRIVE_AXES], DriveStatus st[DRIVE_AXES]);
void twin_free(Twin *tw);
/* Fault injection (tests, experiments): while on, the resolver of axis 0..3 delivers no valid
 * angle (not a number to the drive: its ENCODER fault) from the next current sample on; the
 * world's own fault, so it is not delayed by the bus. */
void twin_set_encoder_fault(Twin *tw, int axis, int on);

/* The I/O driver "twin" (plc_iodriver.h). Options of [io]: drive_params = FILE (default the
 * source tree's twin/acopos.params), plant = FILE (default MODEL.md's robot,
 * plant_params_default), theta0 = A, B, C, D (rad, arm side; default home 0, 0, 0, 0),
 * safe_stop = path | drive (service mode: the master's common ramp, sync_stop.h, with each
 * drive's own quick stop as the fallback; or that quick stop always; default path). It
 * declares gAxis01..04.command (outputs, DriveCommand) and gAxis01..04.status (inputs,
 * DriveStatus): drive/drive_frame_types.h's names and descriptors; it needs class #1 at 400 us. */
int twin_register(void);
/* The driver's twin while a runtime with [io] driver = twin is initialised (between the
 * driver's init and exit), else NULL: for a tool on the emulator's thread (the soak) that
 * reads the plant's truth and injects the twin's faults between bus cycles. */
Twin *twin_driver_instance(void);

#endif
