/* error_text.c -- bounded text building without snprintf (error_text.h). text_fixed3 rounds
 * the exact binary value of x to three decimals as printf does; the one case it cannot decide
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

/* With a < 1e9, 1000 a < 2^50: y = fl(1000 a) is within 2^-4 of the exact product, so
 * n = floor(y) is the exact product's floor or one above it (then the remainder is a hair
 * below 0); r = fma(a, 1000, -n) is the remainder rounded once, and rounding is monotonic:
 * r > 0.5 means the exact remainder is above one half, r < 0.5 below. */
void text_fixed3(TextBuf *t, double x)
{
    double a = fabs(x);
    double n = floor(a * 1000.0);
    double r = fma(a, 1000.0, -n);
    if (!(a < 1e9) || r == 0.5) {
        char tmp[64];
        snprintf(tmp, sizeof tmp, "%.3f", x);
        text_str(t, tmp, sizeof tmp);
        return;
    }
    uint64_t k = (uint64_t)n + (r > 0.5);
    if (signbit(x))
        put(t, '-');
    put_u64(t, k / 1000);
    put(t, '.');
    put(t, (char)('0' + k / 100 % 10));
    put(t, (char)('0' + k / 10 % 10));
    put(t, (char)('0' + k % 10));
}
