/* lcm_recorder.h -- the [service lcm] recorder (services/lcm/README.md): every class-#1
 * cycle, event and ring overflow as LCM messages (plc_lcm.lcm) in an event log or on a
 * provider URL, written between the cycles (emulated) or on the service's own thread. */
#ifndef LCM_RECORDER_H
#define LCM_RECORDER_H

#include <stdint.h>

#define LCM_RECORDER_SERVICE "lcm"
#define LCM_RECORDER_FILE "plc.lcmlog"        /* file = PATH default */
#define LCM_RECORDER_CAPACITY 8192            /* records: 3.3 s of class #1 at 0.4 ms */
#define LCM_RECORDER_CAPACITY_MAX (1 << 20)   /* plc_client.h PLC_RECORD_CAPACITY_MAX */
#define PLC_LCM_CYCLE_CHANNEL "PLC_CYCLE"
#define PLC_LCM_EVENT_CHANNEL "PLC_EVENT"
#define PLC_LCM_GAP_CHANNEL "PLC_GAP"

typedef struct LcmRecorderStats {
    uint64_t cycles, events, gaps, lost;      /* messages written of each kind; cycles lost */
    uint64_t messages, bytes;                 /* all messages, their encoded bytes */
    uint64_t last_cycle;                      /* the last cycle written */
    uint64_t most_waiting;                    /* the most records read at one poll: the
                                               * ring's high-water mark (full: capacity) */
    int64_t last_t_ns;
} LcmRecorderStats;

/* Registers the service "lcm" (services_app.c). 0, or -1. */
int lcm_recorder_register(void);
/* What the recorder of this process wrote so far. */
void lcm_recorder_stats(LcmRecorderStats *out);

#endif
