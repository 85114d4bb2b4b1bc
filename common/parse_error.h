/* parse_error.h -- the one error record of the project's readers (the task configuration,
 * the parameter file, the parameter validator): where (file, line), which (section, key) and
 * why (a code and a reason). Readers fill it; only the edge (`plc`, `delta`) makes it a line
 * of text. A leaf: it includes only the C library, so plc_runtime/ and robot/ both use it
 * without depending on each other; header-only, so it needs no library and no link order. */
#ifndef COMMON_PARSE_ERROR_H
#define COMMON_PARSE_ERROR_H

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

/* printf-style argument checking where the compiler has it (GCC, Clang), nothing elsewhere. */
#if defined(__GNUC__)
#define PARSE_PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define PARSE_PRINTF(fmt, args)
#endif

/* Why, for a program (the text is in ParseError.reason). */
typedef enum ParseErrorCode {
    PARSE_OK = 0,
    PARSE_ERR_IO,        /* cannot open, read, write or replace the file; not a regular file */
    PARSE_ERR_SYNTAX,    /* not '[section]' or 'key = value', line too long, a NUL byte */
    PARSE_ERR_UNKNOWN,   /* a section or key the format does not have (named as written) */
    PARSE_ERR_DUPLICATE, /* a section or key given twice */
    PARSE_ERR_VALUE,     /* a value of the wrong form or outside its range */
    PARSE_ERR_MISSING,   /* a required key left out of its section */
    PARSE_ERR_LIMIT,     /* more entries than a table holds */
    PARSE_ERR_INVALID    /* values that each parse but do not fit together (whole-set checks) */
} ParseErrorCode;

#define PARSE_ERROR_FILE_MAX 256
#define PARSE_ERROR_NAME_MAX 64
#define PARSE_ERROR_REASON_MAX 256

typedef struct ParseError {
    ParseErrorCode code;
    char file[PARSE_ERROR_FILE_MAX];      /* "" when not from a file */
    int line;                             /* 1-based; 0 when not tied to a line */
    char section[PARSE_ERROR_NAME_MAX];   /* "class 1", "geometry"; "" when none */
    char key[PARSE_ERROR_NAME_MAX];       /* "cycle", "l3"; "" when none */
    char reason[PARSE_ERROR_REASON_MAX];  /* one line without the location: "duplicate key ..." */
} ParseError;

/* src into dst (n bytes with the NUL) with every control byte (below 0x20, and 0x7f) written
 * as \xNN: a reason quotes the file's text, and an escape sequence in a file must not reach
 * the operator's terminal as one. Cut at a whole character. */
static inline void parse_error_escape(char *dst, size_t n, const char *src)
{
    static const char hex[] = "0123456789abcdef";
    size_t k = 0;
    for (const unsigned char *p = (const unsigned char *)src; *p; p++) {
        int ctl = *p < 0x20 || *p == 0x7f;
        if (k + (ctl ? 4 : 1) >= n)
            break;
        if (ctl) {
            dst[k++] = '\\';
            dst[k++] = 'x';
            dst[k++] = hex[*p >> 4];
            dst[k++] = hex[*p & 15];
        } else {
            dst[k++] = (char)*p;
        }
    }
    if (n)
        dst[k] = '\0';
}

/* Fills *e (if not NULL); file, section and key may be NULL for "none"; control bytes in
 * section, key and reason are escaped (parse_error_escape). */
static inline void parse_error_set(ParseError *e, ParseErrorCode code, const char *file,
                                   int line, const char *section, const char *key,
                                   const char *fmt, ...) PARSE_PRINTF(7, 8);
static inline void parse_error_set(ParseError *e, ParseErrorCode code, const char *file,
                                   int line, const char *section, const char *key,
                                   const char *fmt, ...)
{
    va_list ap;
    char raw[PARSE_ERROR_REASON_MAX];
    if (!e)
        return;
    e->code = code;
    snprintf(e->file, sizeof e->file, "%s", file ? file : "");
    e->line = line;
    parse_error_escape(e->section, sizeof e->section, section ? section : "");
    parse_error_escape(e->key, sizeof e->key, key ? key : "");
    va_start(ap, fmt);
    vsnprintf(raw, sizeof raw, fmt, ap);
    va_end(ap);
    parse_error_escape(e->reason, sizeof e->reason, raw);
}

/* The code's name ("syntax", "value", ...), for logs and tests. */
static inline const char *parse_error_code_name(ParseErrorCode code)
{
    static const char *const name[] = {"ok",    "io",      "syntax", "unknown", "duplicate",
                                       "value", "missing", "limit",  "invalid"};
    return (unsigned)code < sizeof name / sizeof name[0] ? name[code] : "?";
}

/* The compiler-style line "FILE:LINE: reason" ("FILE: reason" without a line, the reason
 * alone without a file) into buf; returns buf. */
static inline const char *parse_error_text(const ParseError *e, char *buf, size_t n)
{
    if (e->file[0] && e->line > 0)
        snprintf(buf, n, "%s:%d: %s", e->file, e->line, e->reason);
    else if (e->file[0])
        snprintf(buf, n, "%s: %s", e->file, e->reason);
    else
        snprintf(buf, n, "%s", e->reason);
    return buf;
}

/* Room for parse_error_text of any ParseError. */
#define PARSE_ERROR_TEXT_MAX (PARSE_ERROR_FILE_MAX + PARSE_ERROR_REASON_MAX + 16)

#endif
