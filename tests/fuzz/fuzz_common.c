/* fuzz_common.c -- what the fuzz targets share: the failure report (an abort, which
 * libFuzzer saves as a crash input and cmocka's replay reports as a failed test). */
#include <stdio.h>
#include <stdlib.h>
#include "tests/fuzz/fuzz_harness.h"

int fuzz_report_fd = 2;

void fuzz_fail(const char *what, const char *file, int line)
{
    dprintf(fuzz_report_fd, "fuzz: invariant broken at %s:%d: %s\n", file, line, what);
    abort();
}
