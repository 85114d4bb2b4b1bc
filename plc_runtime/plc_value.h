/* plc_value.h -- values of process-variable types as text and their range check: what a
 * client that forces or writes a variable from text (the command console, the DDS bridge,
 * the force list) needs. Non-cyclic code; nothing here allocates. */
#ifndef PLC_VALUE_H
#define PLC_VALUE_H

#include <stddef.h>

#include "plc_runtime/plc_types.h"

/* Longest text of one value plc_value_format writes (longer ones end in "..."). */
#define PLC_VALUE_TEXT_MAX 128

/* The value of t written as text: a BOOL TRUE or FALSE, an integer in decimal or with the IEC
 * base prefixes 16#, 8#, 2# ("16#0237"), a REAL / LREAL as strtod reads it, an enumeration
 * by a value's name or number, a STRING[n] as its characters (at most n). Into out (the
 * type's size, a STRING zero-filled after its NUL). PLC_OK; PLC_ERR_TYPE for an ARRAY or
 * STRUCT (no text form); PLC_ERR_ARG for a malformed text; PLC_ERR_RANGE for a number
 * outside the type's range, a non-finite REAL, an enumeration value the type does not
 * name, a STRING longer than n. why says which (may be NULL). */
int plc_value_parse(const PlcType *t, const char *text, void *out, char *why, size_t len);
/* Whether a value of t is one of the type's: every REAL / LREAL in it finite, every BOOL 0
 * or 1, every enumeration value named by the type, every STRING ended within its n + 1
 * bytes (ARRAY and STRUCT checked element by element). PLC_OK or PLC_ERR_RANGE (why names
 * the part: "[2]", ".state"). */
int plc_value_check(const PlcType *t, const void *value, char *why, size_t len);
/* value as text in buf (len bytes, truncated with "..."): as plc_value_parse reads it for
 * the elementary kinds, an ARRAY as [a, b, ...], a STRUCT as (m := a, n := b). Returns buf. */
const char *plc_value_format(const PlcType *t, const void *value, char *buf, size_t len);

#endif
