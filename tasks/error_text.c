/* error_text.c -- bounded text building without snprintf (error_text.h). text_fixed3 / 1
 * round the exact binary value of x to three / one decimals as printf does; the one case it cannot decide
 * cheaply (a remainder that rounds to exactly one half: a tie, or next to one) and values
 * outside +-1e9 go to snprintf, which is rare (lag errors are below 1e3 rad). */
#include "tasks/error_text.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

void text_init(TextBuf *t, char *s, size_t n)
{
    t->s = s;
    t->n = n;
    t->len = 0;
    if (n)
        s[0] = '\0';
}

static void put(TextBuf *t, char c)
{
    if (t->len + 1 < t->n) {
        t->s[t->len++] = c;
        t->s[t->len] = '\0';
    }
}

void text_str(TextBuf *t, const char *src, size_t max)
{
    if (!t->n)
        return;
    size_t room = t->n - 1 - t->len;   /* libc's strnlen / memcpy: a few words a step */
    size_t k = strnlen(src, max < room ? max : room);
    memcpy(t->s + t->len, src, k);
    t->len += k;
    t->s[t->len] = '\0';
}

static void put_u64(TextBuf *t, uint64_t v)
{
    char d[20];
    int k = 0;
    do {
        d[k++] = (char)('0' + v % 10);
        v /= 10;
    } while (v);
    while (k)
        put(t, d[--k]);
}

void text_int(TextBuf *t, int v)
{
    if (v < 0)
        put(t, '-');
    put_u64(t, v < 0 ? (uint64_t)(-(int64_t)v) : (uint64_t)v);
}

/* With a < 1e9, scale a < 2^50 (scale 10 or 1000): y = fl(scale a) is within 2^-4 of the
 * exact product, so n = floor(y) is the exact product's floor or one above it (then the
 * remainder is a hair below 0); r = fma(a, scale, -n) is the remainder rounded once, and
 * rounding is monotonic: r > 0.5 means the exact remainder is above one half, r < 0.5 below.
 * scale: 10^decimals, fmt the printf format it matches. */
static void fixed(TextBuf *t, double x, double scale, const char *fmt)
{
    double a = fabs(x);
    double n = floor(a * scale);
    double r = fma(a, scale, -n);
    if (!(a < 1e9) || r == 0.5) {
        char tmp[64];
        snprintf(tmp, sizeof tmp, fmt, x);
        text_str(t, tmp, sizeof tmp);
        return;
    }
    uint64_t k = (uint64_t)n + (r > 0.5), unit = (uint64_t)scale;
    if (signbit(x))
        put(t, '-');
    put_u64(t, k / unit);
    put(t, '.');
    for (uint64_t d = unit / 10; d > 0; d /= 10)
        put(t, (char)('0' + k / d % 10));
}

void text_fixed3(TextBuf *t, double x)
{
    fixed(t, x, 1000.0, "%.3f");
}

void text_fixed1(TextBuf *t, double x)
{
    fixed(t, x, 10.0, "%.1f");
}
