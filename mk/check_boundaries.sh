#!/usr/bin/env bash
# check_boundaries.sh -- enforces the module boundaries of mk/boundaries.txt.
#   check_boundaries.sh includes ROOT [MATRIX]   every project #include of ROOT's C and
#       headers against the matrix (default ROOT/mk/boundaries.txt)
#   check_boundaries.sh symbols ARCHIVE...       the archives together (the cyclic robot
#       library and the generated code) need nothing from SUNDIALS, libinih, stdio, the
#       heap or blocking calls (nm -u, less what the archives define themselves)
# Prints one line per violation and exits 1 when there is any, else prints a summary.
set -u
set -f  # the matrix holds a literal *: no globbing

# Project folders: ROOT's top-level folders and the matrix's. An include whose first
# component is one of them is a project header (also in <...>, so angle brackets do not
# get round the check); a new folder is covered the day it appears.
project_dirs() {  # $1 = root, $2 = matrix
    { find "$1" -mindepth 1 -maxdepth 1 -type d ! -name '.*' ! -name build ! -name 'build-*' \
          -printf '%f\n'
      sed -n 's|^\([^#[:space:]][^/[:space:]]*\)/.*|\1|p' "$2"; } | sort -u | tr '\n' ' '
}

includes() {
    local root=$1 matrix=${2:-$1/mk/boundaries.txt} bad=0 files=0 f dir rule allowed
    local -A allow=()
    [ -f "$matrix" ] || { echo "check_boundaries: no matrix $matrix"; return 1; }
    local PROJECT_DIRS
    PROJECT_DIRS=$(project_dirs "$root" "$matrix")
    while read -r dir rule; do
        [ -z "$dir" ] || [ "${dir#\#}" != "$dir" ] && continue
        allow[$dir]=$rule
    done < "$matrix"
    while IFS= read -r f; do
        files=$((files + 1))
        # the longest folder of the matrix that holds f
        dir=$(dirname "$f")/
        while [ -z "${allow[$dir]+x}" ] && [ "$dir" != "./" ] && [ "$dir" != "/" ]; do
            dir=$(dirname "${dir%/}")/
        done
        if [ -z "${allow[$dir]+x}" ]; then
            echo "$f: folder not in $(basename "$matrix"): add its line (what it may include)"
            bad=1
            continue
        fi
        allowed=${allow[$dir]}
        while IFS=: read -r line delim inc; do
            local top=${inc%%/*} ok=0 a
            if [ "$top" = "$inc" ]; then
                # no folder: a system header in <...>; in "..." a project header that
                # does not name its folder (the convention: the root is the only -I)
                [ "$delim" = "<" ] && continue
                echo "$f:$line: #include \"$inc\" does not name its folder"
                bad=1
                continue
            fi
            case " $PROJECT_DIRS " in *" $top "*) ;; *) continue ;; esac
            for a in $allowed; do
                if [ "$a" = "*" ] || [ "$a" = "$inc" ] ||
                   { [ "${a%/}" != "$a" ] && [ "${inc#"$a"}" != "$inc" ]; }; then
                    ok=1
                    break
                fi
            done
            if [ $ok -eq 0 ]; then
                echo "$f:$line: includes \"$inc\", but $dir may include only: $allowed"
                bad=1
            fi
        done < <(awk 'match($0, /^[ \t]*#[ \t]*include[ \t]*[<"][^">]*[">]/) {
                          s = substr($0, RSTART, RLENGTH); sub(/^[^<"]*/, "", s)
                          print FNR ":" substr(s, 1, 1) ":" substr(s, 2, length(s) - 2) }' \
                     "$root/$f")
    done < <(cd "$root" && find . \( -path ./build -o -path './build-*' -o -path ./.venv -o \
                 -path ./.git \) -prune -o \( -name '*.c' -o -name '*.h' \) -print |
             sed 's|^\./||' | sort)
    [ $bad -eq 0 ] && echo "check_boundaries: includes of $files files follow $(basename "$matrix")"
    return $bad
}

# Symbols cyclic code must not need. Rows: what, extended regex over the symbol names.
FORBIDDEN=(
    "SUNDIALS|^(IDA|CVode|ARKode|KIN[A-Z]|N_V|SUN)"
    "libinih|^ini_"
    "stdio or file I/O|^(_IO_|__printf_chk$|__fprintf_chk$|__sprintf_chk$|__snprintf_chk$|__vfprintf_chk$|__vsnprintf_chk$|__fgets_chk$)|^(printf|vprintf|fprintf|vfprintf|dprintf|sprintf|vsprintf|snprintf|vsnprintf|asprintf|puts|fputs|putchar|fputc|putc|fwrite|fread|fgets|fgetc|getc|getchar|gets|scanf|fscanf|sscanf|vsscanf|fopen|fdopen|freopen|fclose|fflush|fseek|ftell|rewind|perror|remove|rename|tmpfile|setvbuf|stdin|stdout|stderr|open|openat|close|read|write|fsync)$"
    "the heap|^(malloc|calloc|realloc|reallocarray|free|aligned_alloc|posix_memalign|memalign|valloc|pvalloc|strdup|strndup)$"
    "blocking|^(pthread_.*|sem_.*|sleep|usleep|nanosleep|clock_nanosleep|poll|select|syslog)$"
)

symbols() {
    local bad=0 a row what re hits defined undefined
    for a in "$@"; do
        [ -f "$a" ] || { echo "check_boundaries: no archive $a"; return 1; }
    done
    defined=$(nm --defined-only -g "$@" 2>/dev/null | awk 'NF >= 3 {print $3}' | sort -u)
    undefined=$(nm -u "$@" 2>/dev/null | awk 'NF >= 2 {print $2}' | sed 's/@.*//' | sort -u |
                comm -23 - <(echo "$defined"))
    for row in "${FORBIDDEN[@]}"; do
        what=${row%%|*}
        re=${row#*|}
        hits=$(echo "$undefined" | grep -E "$re" | tr '\n' ' ')
        if [ -n "$hits" ]; then
            echo "check_boundaries: $* need $what: $hits"
            bad=1
        fi
    done
    [ $bad -eq 0 ] && echo "check_boundaries: $(echo "$undefined" | grep -c .) external symbols of $*, none from SUNDIALS, libinih, stdio, the heap or blocking calls"
    return $bad
}

case "${1:-}" in
    includes) shift; includes "$@" ;;
    symbols) shift; symbols "$@" ;;
    *) echo "usage: check_boundaries.sh includes ROOT [MATRIX] | symbols ARCHIVE..."; exit 1 ;;
esac
