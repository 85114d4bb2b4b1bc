/* delay_align.c -- thesis 12.2's delay compensation on the class-#1 side: a ring of the set
 * positions by seq, a short queue of tagged torques, and the choice of the seq to send so
 * that set position and torque belong to one instant (tasks/delay_align.h). */
#include "tasks/delay_align.h"

#include <math.h>
#include <string.h>

int delay_align_delay(int64_t model_ns, int64_t class1_ns)
{
    if (class1_ns <= 0 || model_ns < 0)
        return -1;
    if (model_ns == 0)
        return 1;
    int64_t n = (model_ns + class1_ns - 1) / class1_ns + 1;
    return n < DELAY_ALIGN_RING ? (int)n : -1;
}

void delay_align_init(DelayAlign *d, int delay)
{
    memset(d, 0, sizeof(*d));
    d->target = delay >= 0 && delay < DELAY_ALIGN_RING ? delay : 0;
}

void delay_align_restart(DelayAlign *d)
{
    d->first = d->newest = d->out_seq = 0;   /* the ring's contents are dead without them */
    d->ntq = 0;
}

int delay_align_set_delay(DelayAlign *d, int delay)
{
    if (delay < 0 || delay >= DELAY_ALIGN_RING)
        return -1;
    d->target = delay;
    return 0;
}

static const double *slot(const DelayAlign *d, uint64_t seq)
{
    return d->set[seq % DELAY_ALIGN_RING];
}

int delay_align_push_set(DelayAlign *d, uint64_t seq, const double theta[DELAY_ALIGN_AXES])
{
    for (int i = 0; i < DELAY_ALIGN_AXES; i++)
        if (!isfinite(theta[i]))
            return -1;
    if (seq <= d->newest || seq == 0)
        return -1;
    /* a gap (class #1 skipped publishing) holds the last position; bounded by the ring */
    uint64_t from = d->newest ? d->newest + 1 : seq;
    if (seq - from >= DELAY_ALIGN_RING)
        from = seq - DELAY_ALIGN_RING + 1;
    for (uint64_t s = from; s < seq; s++)
        memcpy(d->set[s % DELAY_ALIGN_RING], slot(d, d->newest), sizeof(d->set[0]));
    memcpy(d->set[seq % DELAY_ALIGN_RING], theta, sizeof(d->set[0]));
    if (d->newest == 0)
        d->first = seq;
    d->newest = seq;
    return 0;
}

int delay_align_push_torque(DelayAlign *d, uint64_t seq, const double tau[DELAY_ALIGN_AXES])
{
    if (d->ntq > 0 && seq == d->tq[d->ntq - 1].seq)
        return 0;   /* the model has not published a new one */
    if ((d->ntq > 0 && seq < d->tq[d->ntq - 1].seq) || seq == 0) {
        d->dropped++;
        return -1;
    }
    if (d->ntq == DELAY_ALIGN_TORQUES) {   /* drop the oldest */
        memmove(d->tq, d->tq + 1, sizeof(d->tq[0]) * (DELAY_ALIGN_TORQUES - 1));
        d->ntq--;
    }
    d->tq[d->ntq].seq = seq;
    for (int i = 0; i < DELAY_ALIGN_AXES; i++)
        d->tq[d->ntq].tau[i] = isfinite(tau[i]) ? tau[i] : 0.0;
    d->ntq++;
    int late = d->out_seq != 0 && seq < d->out_seq;
    if (late)
        d->late++;
    return late;
}

static int same_pose(const DelayAlign *d, uint64_t a, uint64_t b)
{
    return memcmp(slot(d, a), slot(d, b), sizeof(d->set[0])) == 0;
}

/* The seq to send: one step on from the last (constant delay), held or skipped only across
 * equal entries (at rest) to move the delay toward the target. */
static uint64_t next_seq(const DelayAlign *d)
{
    uint64_t k = d->newest, c;
    uint64_t want = k > (uint64_t)d->target ? k - (uint64_t)d->target : 1;
    if (d->out_seq == 0)
        return d->newest;   /* the first entry: hold it until the delay is built up */
    if (d->out_seq == d->first && want <= d->first)
        return d->first;    /* nothing sent before it: holding it only postpones the start */
    c = d->out_seq + 1 <= k ? d->out_seq + 1 : k;
    if (k - c >= DELAY_ALIGN_RING)
        c = k - DELAY_ALIGN_RING + 1;   /* only after a gap longer than the ring */
    if (c > want && same_pose(d, c, d->out_seq))
        c = d->out_seq;                  /* more delay wanted: hold the rest pose */
    while (c < want && same_pose(d, c + 1, c))
        c++;                             /* less delay wanted: skip equal entries */
    return c;
}

int delay_align_output(DelayAlign *d, DelayAlignOut *out)
{
    if (d->newest == 0)
        return -1;
    d->out_seq = next_seq(d);
    memset(out, 0, sizeof(*out));
    out->seq = d->out_seq;
    memcpy(out->theta, slot(d, d->out_seq), sizeof(out->theta));
    out->delay = (int)(d->newest - d->out_seq);
    /* newest torque not after the set position; older ones are no longer needed */
    int j = -1;
    for (int i = 0; i < d->ntq; i++)
        if (d->tq[i].seq <= d->out_seq)
            j = i;
    if (j >= 0) {
        memcpy(out->tau, d->tq[j].tau, sizeof(out->tau));
        out->tau_seq = d->tq[j].seq;
        out->tau_age = d->out_seq - d->tq[j].seq;
        if (j > 0) {
            memmove(d->tq, d->tq + j, sizeof(d->tq[0]) * (size_t)(d->ntq - j));
            d->ntq -= j;
        }
    }
    return 0;
}
