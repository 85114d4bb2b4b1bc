/* acopos_drive.h -- one simulated B&R ACOPOS servo drive (thesis 2.3.2, chapter 6): the cascade
 * of Figures 6.1-6.4 (position, speed and current loops, the feed-forward), its limits, lag-error
 * monitoring, the resolver, the holding brake and the drive's state machine. Motor side, SI units.
 *
 * Discrete loops, each at its own sample time (a drive runs them on its own clock):
 *   current loop   50 us  a first-order lag i' = (i_ref - i)/current_tau, exactly discretised,
 *                         i_ref clipped to min(current_max, torque_max/torque_constant);
 *   speed loop    200 us  PI: i_ctrl = speed_kv (e_v + (1/speed_tn) integral e_v), e_v = v_set - v_act,
 *                         v_act = the resolver position differentiated over 200 us, then filtered
 *                         by a first-order low pass of ACOPOS_SPEED_FILTER_TAU;
 *   position loop 400 us  v_set = pos_kv (e + (1/pos_tn) integral e) + v_ff, e = s_set - s_act,
 *                         clamped to +-speed_max (at the speed loop's rate); v_feed = d s_set/dt
 *                         (backward difference), a_feed = d v_feed/dt; v_ff, the speed feed-forward
 *                         of Fig. 6.1, is v_feed timed and filtered like the measured speed (v_feed
 *                         + a_feed (T_pos - T_speed)/2, then the speed filter), so a drive that
 *                         follows its set values exactly sees no speed error from its own
 *                         measurement delay (the ACOPOS's set-value timing does the same);
 *   feed-forward (Fig. 6.4, at 400 us) torque_feed = torque_load + ff_kv_torque v_feed + ff_inertia
 *                         a_feed + (ff_torque_pos if v_feed > 0, ff_torque_neg if v_feed < 0), added
 *                         after the speed controller as i_feed = torque_feed / torque_constant.
 * Sample k (k = 0, 1, ... since acopos_init) runs the position loop when k % 8 == 0 and the speed
 * loop when k % 4 == 0, in that order, before the current loop of the same sample: the twin calls
 * acopos_sample first in each bus cycle with the frame just received, so s_set is taken at once.
 *
 * State machine (the drive, not PLCopen):
 *   - READY while no fault is latched (the twin's power is always on);
 *   - ENABLE (level) switches the controller on on its rising edge, or when it is high and the drive
 *     has become ready again after a fault was reset *and* ENABLE was seen low in between (as a real
 *     drive needs a new switch-on after a fault: a stale s_set never moves the axis);
 *   - ENABLE low with the brake open: the controller holds the last set position until the brake has
 *     closed (brake_delay), then switches off; with the brake closed it switches off at once;
 *   - a fault (lag error, overspeed, an external one) switches the controller off at once (current 0)
 *     and closes the brake, which holds after brake_delay;
 *   - BRAKE_RELEASE opens the brake brake_delay after it is asked for, only while enabled;
 *   - FAULT_RESET's rising edge clears the fault when its cause is gone: no external fault reported
 *     in the last 8 samples (one bus cycle), finite resolver input, |v_act| <= speed_max;
 *   - SET_HOME's rising edge offsets the position counter so that s_act = home_position (HOMED);
 *     allowed while enabled: the loops' position memories move with it (no speed spike), and
 *     the PLC sends the set position of the new frame in the same command (home_mode DIRECT).
 *     An encoder fault clears HOMED (the reference is lost).
 * The resolver and a lost reference (restore position, B&R's ncRESTORE_POS): a resolver is
 *   absolute within one motor revolution only; the drive counts the turns. While homed it keeps
 *   the last valid count and single-turn angle (ref_s, ref_counted: remanent, kept until
 *   acopos_init, the drive's power-on). An encoder fault loses the reference: from then on the
 *   drive shows s_act = ref_s + wrap(angle - ref_angle) (wrap to [-pi, pi)), the position within
 *   half a turn of the last valid one, all a single-turn angle can tell, and it watches how far
 *   the motor turns (lost_moved): each 50 us reading's step (unambiguous: half a turn in 50 us
 *   is 62,800 rad/s), and over an outage of the resolver, when no reading comes, the mean of
 *   the speeds read just before and just after it times its length. SET_HOME's edge with
 *   home_mode RESTORE makes that position the reference again (HOMED, s_act unchanged) if the
 *   drive has a valid count of this power-on and |lost_moved| < ACOPOS_RESTORE_MOVED_MAX;
 *   otherwise it is refused: DRIVE_ST_HOME_REFUSED until the next SET_HOME edge, not homed, and
 *   the valid count is dropped (only a direct homing, with the robot brought home, gives a
 *   reference again). A direct homing clears the lost state.
 * Limits: a clipped current reference sets DRIVE_ST_TORQUE_LIMIT and DRIVE_ST_WARNING (for the
 * bus cycle it happened in: the last 8 samples), a clamped set speed DRIVE_ST_WARNING: a brief
 * saturation is a warning, as a drive reports it; only what follows from it (a lag error over
 * lag_limit) is a fault. |v_act| > ACOPOS_OVERSPEED_FACTOR speed_max is the OVERSPEED fault.
 * Quick stop (DRIVE_CTRL_QUICKSTOP, level; what an ACOPOS does when its cyclic controller is lost;
 * the twin's bus master sets it at once only when it cannot run its own path-keeping ramp,
 * sync_stop.h, else after that ramp has brought the axis to rest, so the quick stop is then
 * only the stop's end: hold, brake, off):
 *   while enabled, the drive stops following s_set and torque_load (both stale) and generates its own
 *   set values: the ramp starts at the actual position and speed (s_act, v_act), its speed goes to 0
 *   with quickstop_decel, then the position is held, the brake closed and (brake_delay later) the
 *   controller switched off, in position mode whatever the commanded mode. The speed and lag
 *   monitoring stay. Afterwards DRIVE_ST_QUICKSTOP stays set, and a new switch-on needs QUICKSTOP low
 *   and an ENABLE rising edge (as after a fault). A QUICKSTOP while disabled keeps the drive off.
 * Parameter channel (drive/drive_frame.h, the ParID service of MC_BR_WriteParID): a new par_seq
 * in the frame writes par_value to one of the Fig. 6.4 parameters ff_kv_torque, ff_inertia,
 * ff_torque_pos, ff_torque_neg (p.ff_*) in the sample the frame arrives, in any drive state, if
 * it is finite and inside the drive table's range of that field (drive_params.c); the answer
 * (par_ack, par_result, the value in force) is in the status of that bus cycle. The PLC owns
 * these values once it writes them; acopos_init restores the table's (a power-on).
 * DRIVE_MODE_TORQUE: position and speed loops off, i_ref = torque_load / torque_constant (the
 * torque-constant experiment of 9.1); limits, brake and monitoring other than the lag error stay.
 *
 * Bounded work per sample (no loop), no heap, no I/O: it runs inside the twin's bus cycle. */
#ifndef ACOPOS_DRIVE_H
#define ACOPOS_DRIVE_H

#include <stdint.h>
#include "drive/drive_frame.h"

typedef struct AcoposParams {         /* one axis: the ACOPOS parameter table (thesis 2.3.2), SI, motor side */
    double torque_constant;           /* N m/A the drive assumes (motor data) */
    double current_max;               /* A */
    double current_tau;               /* s: the current loop as a first-order lag */
    double pos_kv;                    /* 1/s: position controller P gain */
    double pos_tn;                    /* s: its integral time (0: off) */
    double speed_kv;                  /* A s/rad: speed controller P gain */
    double speed_tn;                  /* s: its integral time (0: off) */
    double speed_max;                 /* rad/s */
    double torque_max;                /* N m */
    double lag_limit;                 /* rad: lag-error stop limit */
    double ff_kv_torque;              /* N m s/rad   (Fig. 6.4) */
    double ff_inertia;                /* kg m^2      (Fig. 6.4) */
    double ff_torque_pos, ff_torque_neg; /* N m     (Fig. 6.4) */
    double resolver_counts;           /* counts per motor revolution */
    double brake_delay;               /* s: brake opening/closing time */
    double quickstop_decel;           /* rad/s^2: the quick-stop ramp's deceleration (DRIVE_CTRL_QUICKSTOP) */
} AcoposParams;

/* Sample times (documented constants): current loop 50 us, speed loop 200 us, position loop 400 us. */
#define ACOPOS_CURRENT_SAMPLE_NS 50000
#define ACOPOS_SPEED_SAMPLE_NS 200000
#define ACOPOS_POSITION_SAMPLE_NS 400000
#define ACOPOS_SPEED_DIV 4    /* current samples per speed sample */
#define ACOPOS_POSITION_DIV 8 /* current samples per position sample = per bus cycle */
/* s: the speed filter, a first-order low pass on the differentiated resolver position. One speed
 * sample: it halves the quantisation noise of the 200 us difference (one count over 200 us is
 * 0.48 rad/s at 65536 counts) at a phase cost the tuning of 9.5 includes (README, Tuning). */
#define ACOPOS_SPEED_FILTER_TAU 200e-6
/* rad: the largest motion while the reference was lost that a restore accepts. A restore is
 * right when the motor turned less than half a revolution (pi); a quarter turn is left for the
 * estimate over an outage, which misses at most A t_out^2 / 4 for an acceleration |a| <= A
 * unseen: a quarter turn allows A = 2 pi / t_out^2 = 6.3e4 rad/s^2 over the soak's longest
 * outage (10 ms), 4x what the motor's whole 8 N m gives axis 1's 5.2e-4 kg m^2 at home; with
 * the controller off (a fault) only gravity (260 rad/s^2) and the closing brake (the twin's
 * 3 N m: 5.8e3 rad/s^2) act. */
#define ACOPOS_RESTORE_MOVED_MAX (0.5 * 3.141592653589793)
/* The overspeed fault: the measured speed above this multiple of speed_max. The set speed is
 * clamped at speed_max, so 20 % leaves room for the speed loop's overshoot on a move at the limit. */
#define ACOPOS_OVERSPEED_FACTOR 1.2

typedef struct AcoposDrive {          /* plain struct, no heap; fields are the drive's own */
    AcoposParams p;
    /* derived at init */
    double i_lim;                     /* A: min(current_max, torque_max / torque_constant) */
    double kt_inv;                    /* A/(N m): 1 / torque_constant */
    double i_coeff;                   /* 1 - exp(-50 us / current_tau) */
    double v_coeff;                   /* 1 - exp(-200 us / ACOPOS_SPEED_FILTER_TAU) */
    double quantum;                   /* rad: 2 pi / resolver_counts */
    uint32_t brake_samples;           /* brake_delay in current samples (rounded up) */
    /* timing and the command's edges */
    uint32_t k;                       /* sample index mod ACOPOS_POSITION_DIV */
    uint32_t control_prev;
    /* state machine */
    int enabled;                      /* controller on */
    int switching_off;                /* ENABLE dropped: holding until the brake has closed */
    int enable_blocked;               /* after a fault: needs ENABLE low before it counts again */
    int fault;                        /* DriveError latched, 0 = none */
    uint32_t cause_samples;           /* samples left in which an external cause counts as present */
    int input_bad;                    /* the last resolver input was not finite */
    int homed;
    int measured;                     /* a resolver reading has been taken since init */
    /* the lost reference and its restore (DRIVE_HOME_RESTORE) */
    int ref_valid;                    /* a valid count of this power-on is kept (homed once) */
    int ref_lost;                     /* an encoder fault cleared HOMED: s_act from ref_* */
    int home_refused;                 /* the last SET_HOME edge (RESTORE) was refused */
    double ref_s;                     /* rad: s_act at the last valid reading while homed */
    double ref_counted;               /* rad: the quantised angle counted then (single turn: mod 2 pi) */
    double counted_prev;              /* rad: the quantised angle of the last valid reading */
    double step_prev;                 /* rad: the step of that reading from the one before */
    uint32_t outage;                  /* samples without a valid reading since the last one */
    int outage_closing;               /* the reading after an outage: the next one closes it */
    double outage_v0;                 /* rad/s: the speed read before the outage */
    uint32_t outage_samples;          /* its length [samples], from the last reading before */
    double lost_moved;                /* rad: the motion seen since the reference was lost */
    /* resolver */
    double offset;                    /* rad: s_act = counts * quantum + offset */
    double s_act;                     /* rad */
    double s_speed_prev;              /* rad: s_act at the previous speed sample */
    double v_act;                     /* rad/s, filtered */
    /* position loop and feed-forward */
    double s_set;                     /* rad: the set position in use */
    double s_set_prev;                /* rad: at the previous position sample */
    double v_feed, a_feed;            /* rad/s, rad/s^2 */
    double torque_load;               /* N m: the last valid torque_load received */
    double pos_int;                   /* rad: the position integrator (integral e dt / pos_tn) */
    double v_pos;                     /* rad/s: the position controller's output */
    double v_ff, v_ff_f;              /* rad/s: speed feed-forward, timed and filtered like v_act */
    double v_set;                     /* rad/s: v_pos + v_ff_f, clamped, the speed loop's set value */
    double lag_error;                 /* rad */
    double torque_feed;               /* N m */
    double i_feed;                    /* A */
    /* speed loop */
    double speed_int;                 /* rad/s: integral e_v dt / speed_tn */
    double i_ctrl;                    /* A: speed controller output, held between its samples */
    /* current loop */
    double i_act;                     /* A */
    uint32_t limit_mask;              /* bit j: current reference clipped j samples ago (8 bits) */
    uint32_t clamp_mask;              /* bit j: set speed clamped j samples ago */
    /* brake */
    int brake_open;                   /* mechanically open */
    uint32_t brake_count;             /* samples the brake has been asked to change */
    /* quick stop */
    int qs_active;                    /* ramping / holding under DRIVE_CTRL_QUICKSTOP */
    int qs_done;                      /* a quick stop switched the drive off (DRIVE_ST_QUICKSTOP) */
    double qs_speed;                  /* rad/s: the ramp's set speed */
    /* parameter channel */
    uint32_t par_seq;                 /* the last request seen (and answered) */
    int32_t par_result;               /* DriveParResult of it */
    double par_value;                 /* the value in force of its parameter after it */
} AcoposDrive;

/* p: one axis of a table that passed drive_params_validate (the drive keeps a copy). */
void acopos_init(AcoposDrive *d, const AcoposParams *p);
/* One current-loop sample (50 us): cmd as the drive has received it (after the bus delay), the plant's
 * true motor angle and speed; returns the motor current [A] applied until the next sample (0 when
 * disabled) and sets *brake_closed. omega_m_true is not used by the loops (the drive's only sensor is
 * the resolver position, Fig. 6.1); a non-finite angle or speed is the resolver fault ENCODER. */
double acopos_sample(AcoposDrive *d, const DriveCommand *cmd, double theta_m_true, double omega_m_true,
                     int *brake_closed);
void acopos_status(const AcoposDrive *d, DriveStatus *st);   /* what goes on the bus */
/* External faults: end stop, encoder, plant. Latches e (the first fault stays in error_id) and
 * switches the controller off at once; the cause counts as present for the next 8 samples, so the
 * twin reports it every bus cycle while it lasts and FAULT_RESET clears it only once it has gone.
 * DRIVE_ERR_NONE is ignored. */
void acopos_fault(AcoposDrive *d, DriveError e);

#endif
