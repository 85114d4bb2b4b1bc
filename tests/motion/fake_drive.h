/* fake_drive.h -- a tiny stand-in for one ACOPOS drive on the bus, for the axis-layer tests:
 * one bus cycle of delay each way (as the drive frame specifies), the position loop as an
 * ideal first-order lag, brake, enable, FAULT_RESET and SET_HOME edges (direct, and restore
 * after an encoder fault lost the reference: accepted, or refused when told), injectable faults,
 * the parameter channel (the Fig. 6.4 parameters kept, the quick-stop deceleration read only, a
 * refusing or silent drive injectable). */
#ifndef FAKE_DRIVE_H
#define FAKE_DRIVE_H

#include <math.h>
#include <string.h>

#include "drive/drive_frame.h"

typedef struct FakeDrive {
    DriveCommand rx;        /* the command as the drive has it (handed over one cycle ago) */
    DriveStatus meas;       /* measured this step, on the bus next step */
    DriveStatus out;        /* on the bus now */
    double pos;             /* rad: the true motor angle */
    double offset;          /* rad: position counter s_act = pos + offset */
    double tau;             /* s: the closed position loop as a first-order lag */
    double torque_per_rad;  /* N m/rad: torque_act = torque_load + this x lag (a P loop) */
    int32_t fault;          /* latched DriveError, 0: none */
    int cause;              /* the fault's cause persists (FAULT_RESET does not clear it) */
    int homed;
    int had_home;           /* homed once: a count to restore */
    int restore_refuse;     /* test: a restore is refused (the motor turned too far unseen) */
    int home_refused;       /* the last SET_HOME edge (RESTORE) was refused */
    int off;                /* the drive switches its controller off by itself (e.g. STO) */
    uint32_t ctrl_old;
    double par[DRIVE_PAR_COUNT]; /* the parameters by DriveParId (1..4: Fig. 6.4, 5: the
                                  * quick-stop deceleration, FAKE_DRIVE_QUICKSTOP_DECEL) */
    uint32_t par_seq;       /* the last request answered */
    uint32_t par_writes;    /* values written */
    int par_refuse;         /* test: every write is refused (DRIVE_PAR_OUT_OF_RANGE) */
    int par_mute;           /* test: requests are never answered */
} FakeDrive;

/* rad/s^2: the shipped drive table's quickstop_decel (twin/acopos.params) */
#define FAKE_DRIVE_QUICKSTOP_DECEL 4000.0

static inline void fake_drive_init(FakeDrive *d, double pos)
{
    memset(d, 0, sizeof *d);
    d->par[DRIVE_PAR_QUICKSTOP_DECEL] = FAKE_DRIVE_QUICKSTOP_DECEL;
    d->pos = pos;
    d->tau = 0.002;
    d->torque_per_rad = 50.0;
    d->meas.status = d->out.status = DRIVE_ST_READY;
    d->meas.s_act = d->out.s_act = pos;
}

static inline void fake_drive_fault(FakeDrive *d, int32_t e, int cause)
{
    d->fault = e;
    d->cause = cause;
    if (e == DRIVE_ERR_ENCODER)
        d->homed = 0;   /* the reference is lost */
}

/* One bus cycle of T [s] at the start of a class-#1 cycle: the drive works with the command
 * class #1 handed over at its last cycle end (it arrived one bus cycle after) and puts the
 * measurement of the previous step on the bus (it arrives one bus cycle after): a command
 * of PLC cycle k acts in step k+1 and is seen in the status of cycle k+2. */
static inline void fake_drive_step(FakeDrive *d, const DriveCommand *handed, DriveStatus *bus, double T)
{
    *bus = d->out;
    d->rx = *handed;
    const DriveCommand *c = &d->rx;
    uint32_t rise = c->control & ~d->ctrl_old;
    d->ctrl_old = c->control;
    if ((rise & DRIVE_CTRL_FAULT_RESET) && d->fault && !d->cause)
        d->fault = 0;
    int enabled = (c->control & DRIVE_CTRL_ENABLE) && !d->fault && !d->off;
    int brake_open = enabled && (c->control & DRIVE_CTRL_BRAKE_RELEASE);
    if (c->par_seq && c->par_seq != d->par_seq && !d->par_mute) {
        int32_t id = c->par_id & ~DRIVE_PAR_READ, read = (c->par_id & DRIVE_PAR_READ) != 0;
        int known = id > DRIVE_PAR_NONE && id < DRIVE_PAR_COUNT;
        d->par_seq = c->par_seq;
        d->meas.par_result = !known ? DRIVE_PAR_UNKNOWN_ID
                             : read ? DRIVE_PAR_OK
                             : id == DRIVE_PAR_QUICKSTOP_DECEL ? DRIVE_PAR_READ_ONLY
                             : d->par_refuse || !isfinite(c->par_value) ? DRIVE_PAR_OUT_OF_RANGE
                                                                       : DRIVE_PAR_OK;
        if (d->meas.par_result == DRIVE_PAR_OK && !read) {
            d->par[id] = c->par_value;
            d->par_writes++;
        }
        d->meas.par_value = known ? d->par[id] : 0.0;
        d->meas.par_ack = d->par_seq;
    }
    if ((rise & DRIVE_CTRL_SET_HOME) && c->home_mode == DRIVE_HOME_RESTORE) {
        d->home_refused = d->restore_refuse || !d->had_home;
        d->homed = !d->home_refused;   /* the count is kept: offset unchanged */
        d->had_home = d->homed;
    } else if (rise & DRIVE_CTRL_SET_HOME) {
        d->offset = c->home_position - d->pos;
        d->homed = d->had_home = 1;
        d->home_refused = 0;
    }
    double v = 0.0, lag = 0.0;
    if (enabled && brake_open) {
        double target = c->s_set - d->offset, old = d->pos;
        d->pos += (target - d->pos) * (1.0 - exp(-T / d->tau));
        v = (d->pos - old) / T;
        lag = c->s_set - (d->pos + d->offset);
    }
    DriveStatus *m = &d->meas;
    m->status = (d->fault ? DRIVE_ST_FAULT : DRIVE_ST_READY) | (enabled ? DRIVE_ST_ENABLED : 0) |
                (brake_open ? DRIVE_ST_BRAKE_OPEN : 0) | (d->homed ? DRIVE_ST_HOMED : 0) |
                (d->home_refused ? DRIVE_ST_HOME_REFUSED : 0) |
                (d->had_home ? DRIVE_ST_REF_KEPT : 0);
    m->error_id = d->fault;
    m->s_act = d->pos + d->offset;
    m->v_act = v;
    m->lag_error = lag;
    m->torque_feed = enabled ? c->torque_load : 0.0;
    m->torque_act = enabled ? c->torque_load + d->torque_per_rad * lag : 0.0;
    d->out = *m;
}

#endif
