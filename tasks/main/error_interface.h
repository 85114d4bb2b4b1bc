/* error_interface.h -- ErrorHandling's process variables: its status (the latched stop that
 * Main1 obeys, until a reset clears it) and the error list for the HMI, the latest
 * ERROR_LIST_MAX messages with time, source and code, newest first. */
#ifndef ERROR_INTERFACE_H
#define ERROR_INTERFACE_H

#include <stdint.h>

#include "plc_runtime/plc_types.h"

#define ERROR_STATUS_PV "ErrorHandling.status"
#define ERROR_LIST_PV "ErrorHandling.errors"
#define ERROR_LIST_MAX 8
#define ERROR_TEXT_MAX 80     /* STRING[79] */
#define ERROR_SOURCE_MAX 32   /* STRING[31] */

/* ErrorEntry.code of ErrorHandling's own detections; axis errors carry the MC_ErrorID,
 * failures the raising program's status. */
enum {
    ERR_CODE_LAG = 9001,          /* |lag error| over ERROR_LAG_LIMIT_MOTOR */
    ERR_CODE_DIVERGED = 9002,     /* a dynamic model diverged: feed-forward falls back */
    ERR_CODE_SAFE_STOP = 9003,    /* the runtime's safe stop (cycle-time violation) */
    ERR_CODE_AXIS = 9004          /* an axis entered ErrorStop (code: its MC_ErrorID) */
};

typedef struct ErrorEntry {
    uint32_t seq;                 /* UDINT: 1, 2, ... over the run */
    int64_t t_ns;                 /* LINT: runtime time */
    char source[ERROR_SOURCE_MAX];/* e.g. "Axis_01", "NeWmoving", "runtime" */
    int32_t code;                 /* DINT */
    uint8_t stops;                /* BOOL: this error stopped the axes */
    char text[ERROR_TEXT_MAX];
} ErrorEntry;

typedef struct ErrorList {
    uint32_t count;               /* UDINT: entries ever recorded */
    ErrorEntry entry[ERROR_LIST_MAX]; /* [0] newest; only min(count, MAX) are filled */
} ErrorList;

typedef struct ErrorStatus {
    uint8_t stop;                 /* BOOL: latched: the axes stop (MC_Stop), Main1 in STATE_ERROR */
    uint8_t safe_stop;            /* BOOL: the runtime called the safe-stop hook */
    uint32_t stops;               /* UDINT: stops latched since start */
    int32_t code;                 /* the code of the error that latched the stop */
    char text[ERROR_TEXT_MAX];
} ErrorStatus;

extern const PlcType error_list_type, error_status_type;

#endif
