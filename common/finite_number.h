/* finite_number.h -- the one rule every value of the project's text files follows where a
 * number is expected (the parameter file, the drive table, the twin's plant file, the task
 * configuration's factors): the whole value is one finite number, strtod's syntax, nothing
 * after it (inih has trimmed the blanks). Header-only, C library only. */
#ifndef COMMON_FINITE_NUMBER_H
#define COMMON_FINITE_NUMBER_H

#include <math.h>
#include <stdlib.h>

/* 0 and *out = the number when text is exactly one finite number ("0.3", "-1e-3"); -1 for
 * an empty text, text after the number ("0.3 kg", "1,5"), inf, nan or a value that
 * overflows a double ("1e999"); *out is then left as it was. */
static inline int parse_finite_number(const char *text, double *out)
{
    char *end;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

#endif
