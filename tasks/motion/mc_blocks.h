/* mc_blocks.h -- the PLCopen / B&R function blocks of the motion library, in the B&R C
 * style: a block is a struct of inputs, outputs and internal state (NAME_typ), called once
 * per cycle as NAME(&fb). Conventions (PLCopen Part 1): Execute blocks start on the rising
 * edge of Execute and show Done / Error / CommandAborted until Execute falls (for one call
 * if it fell while Busy); Enable blocks work while Enable is high and keep Error until it
 * falls. ErrorIDs: mc_error.h. Call mc_axis_update(axis) once per cycle before the blocks. */
#ifndef MC_BLOCKS_H
#define MC_BLOCKS_H

#include <stdint.h>

#include "tasks/motion/mc_axis.h"

/* Switches the drive's controller on and opens the brake (own, or the brake master's).
 * Edge-triggered after an error (a documented choice, docs/plcopen.md): an Error (the drive
 * dropped out, a fault, a time-out, Enable raised in ErrorStop) is kept while Enable stays
 * high, and the drive is powered again only on a new rising edge of Enable after MC_Reset. */
typedef struct MC_Power_typ {
    MC_Axis *Axis;
    uint8_t Enable;
    uint8_t Status;         /* drive enabled with open brake: the axis holds its set position */
    uint8_t Busy;
    uint8_t Error;
    uint16_t ErrorID;
    uint8_t enable_old;
    uint32_t cycles;
} MC_Power_typ;
void MC_Power(MC_Power_typ *fb);

#define mcHOME_DIRECT 0      /* the position counter is set: s_act = Position (B&R's direct mode) */
#define mcHOME_RESTORE_POS 1 /* B&R's ncRESTORE_POS: after a lost reference (a resolver fault) the
                              * drive restores its count from the last valid one and the resolver's
                              * single-turn angle (drive/drive_frame.h); Position is not used */
#define mcHOME_DEFAULT 2     /* RESTORE_POS when the axis had its reference (the drive reported
                              * homed since mc_axis_bind) and lost it, DIRECT otherwise */
/* Homing: Standstill -> Homing -> Standstill, the drive's counter set to Position (direct) or
 * restored. A restore the drive refuses (the motor may have turned half a revolution while
 * the reference was lost) is Error MC_ERR_RESTORE_REFUSED: the axis stays unhomed, and the next
 * mcHOME_DEFAULT is direct (the robot brought home, thesis 8.3). */
/* PLCopen's buffer modes (MC_BufferMode). Only mcABORTING is implemented: MC_Home starts
 * only in Standstill (nothing to abort or to queue behind), and the cyclic move is an Enable
 * block with no end to blend into; any other is refused with MC_ERR_BUFFER_MODE. */
#define mcABORTING 0
#define mcBUFFERED 1
#define mcBLENDING_LOW 2
#define mcBLENDING_PREVIOUS 3
#define mcBLENDING_NEXT 4
#define mcBLENDING_HIGH 5
/* Position, HomingMode and BufferMode are taken at the rising edge of Execute (PLCopen
 * Part 1: an Execute block's inputs are latched at its edge); changing them while Busy has
 * no effect. An aborted homing (CommandAborted: MC_Stop, an error, MC_Power off) leaves the
 * axis unhomed (mc_axis_homed) even if the drive took the request, until an MC_Home is Done. */
typedef struct MC_Home_typ {
    MC_Axis *Axis;
    uint8_t Execute;
    double Position;        /* rad, motor side (direct mode) */
    int32_t HomingMode;     /* mcHOME_DIRECT, mcHOME_RESTORE_POS, mcHOME_DEFAULT */
    int32_t BufferMode;     /* mcABORTING (0) only */
    uint8_t Done, Busy, Active, CommandAborted, Error;
    uint8_t Restored;       /* with Done: the position was restored, not set */
    uint16_t ErrorID;
    uint8_t execute_old;
    int32_t mode;           /* the mode in use: mcHOME_DIRECT or mcHOME_RESTORE_POS */
    double position;        /* rad: Position latched at the edge */
    uint32_t motion, cycles;
} MC_Home_typ;
void MC_Home(MC_Home_typ *fb);

/* Stops the axis with Deceleration (0: the axis' stop_decel, taken at the edge): Stopping
 * while Execute is high, Standstill after it falls; moves are refused meanwhile (1005).
 * Aborts homing, cyclic moves and the cyclic move's end ramp. A second MC_Stop while one has
 * the axis is refused with 1005 (CODESYS's reading: the running one is not aborted). Done is
 * kept until Execute falls even if an error or MC_Power off ends the hold afterwards; an error
 * while Busy is CommandAborted. */
typedef struct MC_Stop_typ {
    MC_Axis *Axis;
    uint8_t Execute;
    double Deceleration;    /* rad/s^2, motor side */
    uint8_t Done, Busy, CommandAborted, Error;
    uint16_t ErrorID;
    uint8_t execute_old;
    uint32_t motion;
} MC_Stop_typ;
void MC_Stop(MC_Stop_typ *fb);

/* ErrorStop -> Standstill (drive still on) or Disabled: clears the axis error and, for a
 * drive fault, pulses FAULT_RESET; the set position restarts from the actual position. Busy
 * while the ErrorStop ramp runs (bounded: the set speed over stop_decel), then Done, or Error
 * 1014 if the drive still reports its fault power_timeout_s after the axis came to rest. */
typedef struct MC_Reset_typ {
    MC_Axis *Axis;
    uint8_t Execute;
    uint8_t Done, Busy, Error;
    uint16_t ErrorID;
    uint8_t execute_old;
    uint32_t cycles;
} MC_Reset_typ;
void MC_Reset(MC_Reset_typ *fb);

/* B&R: the cyclic set position s_set, every cycle while Enable (SynchronizedMotion).
 * Starts only on a homed axis (mc_axis_homed) at rest whose actual position is within
 * jump_max of CyclicPosition; a step over the speed limit or out of the arm limits ->
 * ErrorStop. Enable falling stops the axis with stop_decel (Stopping -> Standstill, no
 * MC_Stop: a move or MC_Home on that end ramp is refused with MC_ERR_END_RAMP). */
typedef struct MC_BR_MoveCyclicPosition_typ {
    MC_Axis *Axis;
    uint8_t Enable;
    double CyclicPosition;  /* rad, motor side */
    uint8_t Busy, Active, CommandAborted, Error;
    uint16_t ErrorID;
    uint32_t motion;
} MC_BR_MoveCyclicPosition_typ;
void MC_BR_MoveCyclicPosition(MC_BR_MoveCyclicPosition_typ *fb);

/* B&R: writes a drive value every cycle; here the feed-forward torque_load of Fig. 6.4
 * (N m, motor side). 0 is written while the axis is not powered or in ErrorStop, and when
 * Enable falls. */
typedef struct MC_BR_CyclicWrite_typ {
    MC_Axis *Axis;
    uint8_t Enable;
    double Value;           /* N m, motor side: torque_load */
    uint8_t Valid, Busy, Error;
    uint16_t ErrorID;
} MC_BR_CyclicWrite_typ;
void MC_BR_CyclicWrite(MC_BR_CyclicWrite_typ *fb);

/* B&R: writes one drive parameter over the parameter channel (drive/drive_frame.h), here the
 * Fig. 6.4 feed-forward parameters (DriveParId). On the rising edge of Execute the request
 * goes out with this cycle's frame; Done when the drive answers OK (ValueRead: its read-back),
 * Error with MC_ERR_PARID_REFUSED (DriveResult says why; the old value stays in force),
 * MC_ERR_PARID_TIMEOUT after MC_PARID_TIMEOUT_S, MC_ERR_BAD_INPUT for a non-finite Value.
 * Any axis state: a drive takes parameters with its controller off too. One write at a time
 * per axis (a second block's edge while one is Busy is refused with MC_ERR_STATE). */
#define MC_PARID_TIMEOUT_S 0.05  /* the answer takes 2 bus cycles; 50 ms is a drive gone */
typedef struct MC_BR_WriteParID_typ {
    MC_Axis *Axis;
    uint8_t Execute;
    int32_t ParID;          /* DriveParId */
    double Value;           /* SI, motor side */
    uint8_t Done, Busy, Error;
    uint16_t ErrorID;
    int32_t DriveResult;    /* DriveParResult of the drive's answer */
    double ValueRead;       /* the value in force after the answer */
    uint8_t execute_old;
    uint32_t seq, cycles;
} MC_BR_WriteParID_typ;
void MC_BR_WriteParID(MC_BR_WriteParID_typ *fb);

/* B&R: reads one drive parameter over the same channel (DRIVE_PAR_READ), here the drive
 * table's quick-stop deceleration (DRIVE_PAR_QUICKSTOP_DECEL). On the rising edge of Execute
 * the request goes out; Done with Value when the drive answers OK, Error with
 * MC_ERR_PARID_REFUSED (an unknown ParID; DriveResult), MC_ERR_PARID_TIMEOUT, or MC_ERR_STATE
 * while another block's request is in flight on the axis (Value kept). */
typedef struct MC_BR_ReadParID_typ {
    MC_Axis *Axis;
    uint8_t Execute;
    int32_t ParID;          /* DriveParId */
    uint8_t Done, Busy, Error;
    uint16_t ErrorID;
    int32_t DriveResult;    /* DriveParResult of the drive's answer */
    double Value;           /* SI, motor side: the value in force in the drive */
    MC_BR_WriteParID_typ request;   /* internal: the channel's request (mc_parid.c) */
} MC_BR_ReadParID_typ;
void MC_BR_ReadParID(MC_BR_ReadParID_typ *fb);

/* --- read blocks (Enable): Valid while the value is current --- */
typedef struct MC_ReadStatus_typ {
    MC_Axis *Axis;
    uint8_t Enable;
    uint8_t Valid, Busy, Error;
    uint16_t ErrorID;
    uint8_t Disabled, Standstill, Homing, DiscreteMotion, ContinuousMotion,
        SynchronizedMotion, Stopping, ErrorStop;
} MC_ReadStatus_typ;
void MC_ReadStatus(MC_ReadStatus_typ *fb);

typedef struct MC_ReadAxisError_typ {
    MC_Axis *Axis;
    uint8_t Enable;
    uint8_t Valid, Busy, Error;
    uint16_t ErrorID;
    uint16_t AxisErrorID;   /* the axis error (mc_error.h), 0: none */
    int32_t DriveError;     /* DriveError of a drive fault */
    uint8_t Warning;        /* the drive reports a warning (e.g. torque at its limit) */
    const char *ErrorText;  /* constant-length text of the axis error, "" if none */
} MC_ReadAxisError_typ;
void MC_ReadAxisError(MC_ReadAxisError_typ *fb);

typedef struct MC_ReadActualPosition_typ {
    MC_Axis *Axis;
    uint8_t Enable;
    uint8_t Valid, Busy, Error;
    uint16_t ErrorID;
    double Position;        /* rad, motor side */
} MC_ReadActualPosition_typ;
void MC_ReadActualPosition(MC_ReadActualPosition_typ *fb);

typedef struct MC_ReadActualTorque_typ {
    MC_Axis *Axis;
    uint8_t Enable;
    uint8_t Valid, Busy, Error;
    uint16_t ErrorID;
    double Torque;          /* N m, motor side */
} MC_ReadActualTorque_typ;
void MC_ReadActualTorque(MC_ReadActualTorque_typ *fb);

/* B&R: the actual position every cycle from the cyclic frame. */
typedef struct MC_BR_ReadCyclicPosition_typ {
    MC_Axis *Axis;
    uint8_t Enable;
    uint8_t Valid, Busy, Error;
    uint16_t ErrorID;
    double CyclicPosition;  /* rad, motor side */
} MC_BR_ReadCyclicPosition_typ;
void MC_BR_ReadCyclicPosition(MC_BR_ReadCyclicPosition_typ *fb);

#endif
