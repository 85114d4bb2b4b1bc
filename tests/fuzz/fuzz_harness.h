/* fuzz_harness.h -- the fuzz targets of the project's parsers, one entry per parser, each
 * taking any bytes and abort()ing when an invariant breaks (a crash or a sanitizer report is
 * a finding too). Built two ways (tests/fuzz/fuzz.mk): into libFuzzer programs for `make
 * fuzz`, and into tests/fuzz/test_fuzz_replay, which replays the committed corpus in `make
 * test`. */
#ifndef FUZZ_HARNESS_H
#define FUZZ_HARNESS_H

#include <stddef.h>
#include <stdint.h>

/* The parameter file (params/param_file.h): a file with these bytes loaded over the
 * defaults is either refused, leaving the set untouched, or gives a valid finite set. */
int fuzz_param_file(const uint8_t *data, size_t size);

/* The task configuration (plc_runtime/plc_config.h): refused with a message, or parsed
 * into a configuration that plc_config_write writes as a text that reads back as the same
 * configuration, the writer's text a fixed point from the second write on. */
int fuzz_task_config(const uint8_t *data, size_t size);

/* The numeric command-line arguments: delta's cli_numbers (one argument per line) and the
 * runtime's plc_parse_duration: refused, or a finite number / a duration within
 * [0, PLC_DURATION_MAX_NS] whose plc_format_duration text reads back to it exactly. */
int fuzz_cli_numbers(const uint8_t *data, size_t size);

#define FUZZ_CHECK(cond) ((cond) ? (void)0 : fuzz_fail(#cond, __FILE__, __LINE__))
/* 1 when s holds no control byte (below 0x20, or 0x7f): an error's text is escaped. */
static inline int fuzz_printable(const char *s)
{
    for (; *s; s++)
        if ((unsigned char)*s < 0x20 || *s == 0x7f)
            return 0;
    return 1;
}
void fuzz_fail(const char *what, const char *file, int line);
/* Where fuzz_fail reports (stderr; the replay silences the parsers' own messages). */
extern int fuzz_report_fd;

#endif
