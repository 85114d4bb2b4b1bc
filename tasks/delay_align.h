/* delay_align.h -- the delay compensation of thesis 12.2 on Main1's side (class #1): a torque
 * computed in class #3 / #5 (or by the exact model in class #1) from the set values of seq s
 * reaches the axis together with the set position of that same seq s. Main1 pushes every set
 * position it publishes (by seq) and every new feed-forward torque (tagged with the seq it was
 * computed from); each cycle it sends the set position of seq k - D and the newest torque whose
 * seq is <= k - D (held between the model's samples).
 *
 * Why delay the set position rather than predict the torque: 12.2 itself proposes it ("send
 * the reference value to the models but delay the sending of the values to the axis a time
 * equal to the duration of the calculation of the dynamic model"), and it is exact: the torque
 * used is the model's torque for that set value, so its error is the model's own error, while
 * a prediction would add an extrapolation error growing with the model's latency (up to
 * 63 ms for DynModel2). The path is delayed as a whole, which a pick-and-place cycle does not
 * notice; the seq tag (not a cycle count) makes the alignment independent of when the model
 * class actually ran (preemption, tolerance).
 *
 * D changes only while the robot is at rest (the ring's entries equal): a larger D holds the
 * rest pose longer, a smaller D skips identical entries, so switching the source (DynModel2 at
 * rest -> DynModel1 for the move) never makes the set position jump or distorts a motion.
 * Plain struct, no heap, bounded work per call (at most DELAY_ALIGN_RING steps). */
#ifndef DELAY_ALIGN_H
#define DELAY_ALIGN_H

#include <stdint.h>

#define DELAY_ALIGN_AXES 4
/* Set positions kept: more than the largest delay, DynModel2 in class #5:
 * 62.4 ms / 0.4 ms + 1 = 157 class-#1 cycles. */
#define DELAY_ALIGN_RING 256
/* Torque samples kept: enough for DynModel1 samples (every 8 cycles) spanning the ring. */
#define DELAY_ALIGN_TORQUES 40

typedef struct DelayAlignTorque {
    uint64_t seq;                    /* set-value seq the torque was computed from */
    double tau[DELAY_ALIGN_AXES];    /* N m, motor side */
} DelayAlignTorque;

typedef struct DelayAlign {
    double set[DELAY_ALIGN_RING][DELAY_ALIGN_AXES];   /* rad, by seq % RING */
    uint64_t first;                  /* first set seq pushed: held until the delay is built */
    uint64_t newest;                 /* newest set seq pushed (0: none) */
    uint64_t out_seq;                /* seq of the set position sent last (0: none yet) */
    int target;                      /* D wanted, class-#1 cycles */
    DelayAlignTorque tq[DELAY_ALIGN_TORQUES];  /* increasing seq, oldest first */
    int ntq;
    uint64_t late;                   /* torques that arrived after their aligned cycle */
    uint64_t dropped;                /* torque pushes refused (not newer, or ring full) */
} DelayAlign;

typedef struct DelayAlignOut {
    uint64_t seq;                    /* seq of the set position to send now */
    double theta[DELAY_ALIGN_AXES];  /* rad: that set position */
    double tau[DELAY_ALIGN_AXES];    /* N m: torque aligned with it (0 if none) */
    uint64_t tau_seq;                /* seq the torque was computed from (0: none) */
    uint64_t tau_age;                /* seq - tau_seq: cycles the torque is held */
    int delay;                       /* newest - seq: the delay in force */
} DelayAlignOut;

/* The delay for a source computed in a class of cycle model_ns, seen by class #1 of cycle
 * class1_ns: the model latches seq k at its release (or the cycle before, if it latched
 * before class #1 handed over), publishes within its cycle, and class #1 sees it at the
 * next release: ceil(model / class1) + 1. The exact model in class #1 from the previous
 * cycle's completed set values: delay_align_delay(0, T1) = 1. */
int delay_align_delay(int64_t model_ns, int64_t class1_ns);

void delay_align_init(DelayAlign *d, int delay);
/* Forgets the set positions and torques (the wanted delay and the counters stay): the next
 * push_set is the first entry again, held until the delay is built up. For a restart where
 * the axes stand (motors off, a stop): the history is of a path they no longer follow. */
void delay_align_restart(DelayAlign *d);
/* The wanted delay; takes effect while at rest (see above). 0, or -1 out of [0, RING-1]. */
int delay_align_set_delay(DelayAlign *d, int delay);
/* The set position Main1 publishes with seq (one per cycle, seq = newest + 1; a gap fills
 * with the last position). 0, or -1 for a seq not after newest or a non-finite value. */
int delay_align_push_set(DelayAlign *d, uint64_t seq, const double theta[DELAY_ALIGN_AXES]);
/* A new torque of the source in use, computed from seq. Same seq again: ignored (0). 1 when
 * it was late (seq already sent), 0 stored, -1 refused (older than the newest stored). */
int delay_align_push_torque(DelayAlign *d, uint64_t seq, const double tau[DELAY_ALIGN_AXES]);
/* After this cycle's push_set: what to send. 0, or -1 before the first push_set. */
int delay_align_output(DelayAlign *d, DelayAlignOut *out);

#endif
