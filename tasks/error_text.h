/* error_text.h -- bounded text building for cyclic code without snprintf (~700 instructions
 * a call, several thousand with a %f): a string cut at a length ("%.Ns"), a decimal integer
 * ("%d") and a double with three or one decimals, the same bytes as "%.3f" / "%.1f" give. */
#ifndef ERROR_TEXT_H
#define ERROR_TEXT_H

#include <stddef.h>

typedef struct TextBuf {
    char *s;         /* always NUL-terminated */
    size_t n;        /* size of s: at most n - 1 characters, the rest cut as snprintf cuts */
    size_t len;
} TextBuf;

void text_init(TextBuf *t, char *s, size_t n);
void text_str(TextBuf *t, const char *src, size_t max);   /* "%.{max}s" */
void text_int(TextBuf *t, int v);                         /* "%d" */
void text_fixed3(TextBuf *t, double x);                   /* "%.3f" */
void text_fixed1(TextBuf *t, double x);                   /* "%.1f" */

#endif
