/* ini_lines.h -- the line reader under the project's INI files read with libinih (the
 * parameter file, the drive table): opens only a regular file, and refuses, naming the line,
 * what inih would drop silently -- a NUL byte, a CR without LF, text after a "[section]".
 * Header-only, C library and POSIX only, so params/ and twin/ share it. */
#ifndef COMMON_INI_LINES_H
#define COMMON_INI_LINES_H

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/parse_error.h"
#include "common/regular_file.h"

/* Opens PATH for reading only if it is a regular file (common/regular_file.h: the open does
 * not block on a FIFO, the check is on the file opened). NULL with *err (PARSE_ERR_IO)
 * otherwise: "cannot open P: reason" or "P: not a regular file (a FIFO)". */
static inline FILE *ini_open_regular(const char *path, ParseError *err)
{
    const char *kind;
    FILE *f;
    if (!path || !path[0]) {
        parse_error_set(err, PARSE_ERR_IO, "", 0, NULL, NULL, "no file name given (an empty path)");
        return NULL;
    }
    int fd = regular_file_open(path, &kind);
    if (fd < 0) {
        if (kind)
            parse_error_set(err, PARSE_ERR_IO, path, 0, NULL, NULL,
                            "%s: not a regular file (%s)", path, kind);
        else
            parse_error_set(err, PARSE_ERR_IO, path, 0, NULL, NULL, "cannot open %s: %s", path,
                            strerror(errno));
        return NULL;
    }
    if (!(f = fdopen(fd, "r"))) {
        parse_error_set(err, PARSE_ERR_IO, path, 0, NULL, NULL, "cannot open %s: %s", path,
                        strerror(errno));
        close(fd);
        return NULL;
    }
    return f;
}

/* One line (line number LINE) into str (at most num - 1 bytes and the NUL), as fgets, but
 * byte by byte so that what fgets would hide is an error: a NUL byte (inih would end the line
 * there and drop the rest) and a carriage return not followed by a line feed (a file with old
 * Mac line ends would be one long line whose keys inih silently drops). CR LF reads as LF.
 * A UTF-8 byte-order mark opening line 1 is refused too, in every file of the format alike
 * (inih would take it into the first key's name, or skip it, depending on its build).
 * Returns the number of bytes, -1 at the end of the file, -2 on such an error (*err set). */
static inline int ini_get_line(FILE *f, char *str, int num, const char *path, int line,
                               ParseError *err)
{
    int n = 0, c = EOF;
    while (n < num - 1 && (c = getc(f)) != EOF) {
        if (line == 1 && n == 0 && c == 0xEF) { /* EF BB BF: a UTF-8 byte-order mark */
            int c2 = getc(f), c3 = c2 == 0xBB ? getc(f) : EOF;
            if (c2 == 0xBB && c3 == 0xBF) {
                parse_error_set(err, PARSE_ERR_SYNTAX, path, line, NULL, NULL,
                                "a UTF-8 byte-order mark at the start of the file: save it "
                                "without one (the format is plain ASCII)");
                return -2;
            }
            if (c2 == 0xBB) { /* EF BB, no BF: both kept as text, the third read again */
                str[n++] = (char)c;
                c = c2;
                if (c3 != EOF)
                    ungetc(c3, f);
            } else if (c2 != EOF) {
                ungetc(c2, f);
            }
        }
        if (c == '\0') {
            parse_error_set(err, PARSE_ERR_SYNTAX, path, line, NULL, NULL,
                            "a NUL byte in the line (not a text file?)");
            return -2;
        }
        if (c == '\r') {
            if (getc(f) != '\n') {
                parse_error_set(err, PARSE_ERR_SYNTAX, path, line, NULL, NULL,
                                "a carriage return without a line feed: lines must end in "
                                "LF or CR LF");
                return -2;
            }
            c = '\n';
        }
        str[n++] = (char)c;
        if (c == '\n')
            break;
    }
    str[n] = '\0';
    return (n == 0 && c == EOF) ? -1 : n;
}

/* A "[name]" header line: its name into name (cut to len - 1) and 1; 0 when the line is no
 * header (or a malformed one that inih reports); -1 with *err when text follows the ']'
 * (inih would take "[masses] MassLoad = 0.3" as the header alone and drop the key). */
static inline int ini_header(const char *text, char *name, size_t len, const char *path,
                             int line, ParseError *err)
{
    const char *end, *rest;
    size_t n;
    while (*text == ' ' || *text == '\t')
        text++;
    if (*text != '[' || (end = strchr(text, ']')) == NULL)
        return 0;
    for (rest = end + 1; *rest == ' ' || *rest == '\t' || *rest == '\r' || *rest == '\n';)
        rest++;
    if (*rest != '\0' && *rest != ';' && *rest != '#') {
        parse_error_set(err, PARSE_ERR_SYNTAX, path, line, NULL, NULL,
                        "text after the section header: one '[section]' or 'name = value' "
                        "per line");
        return -1;
    }
    n = (size_t)(end - text - 1);
    if (n >= len)
        n = len - 1;
    memcpy(name, text + 1, n);
    name[n] = '\0';
    return 1;
}

#endif
