/* path.c -- what the path generators share: status texts and the PathSegment dispatch
 * that lets the sampler and the PLC's Main task treat a move and the jogs alike. */
#include <stddef.h>
#include "robot/path_internal.h"

const char *path_status_str(PathStatus s)
{
    switch (s) {
    case PATH_OK: return "ok";
    case PATH_BAD_INPUT: return "non-finite, missing or out-of-range input";
    case PATH_BAD_ACCEL:
        return "maximum acceleration must be finite, > 0 and give a finite end time";
    case PATH_BAD_DT: return "cycle time must be finite and > 0";
    case PATH_BAD_DIRECTION: return "jog direction has zero length";
    case PATH_BAD_RADIUS: return "circle radius must be finite and > 0";
    case PATH_BAD_TIME: return "time before the start of the path or beyond its range";
    case PATH_BAD_PROFILE: return "unknown velocity profile";
    case PATH_TOO_MANY_STEPS: return "too many cycles for the end time and cycle time";
    }
    return "unknown status";
}

PathStatus path_eval(const PathSegment *seg, double t, PathSample *out)
{
    if (!seg)
        return PATH_BAD_INPUT;
    switch (seg->kind) {
    case PATH_KIND_PTP: return path_ptp_eval(&seg->u.ptp, t, out);
    case PATH_KIND_LINE_JOG: return path_line_jog_eval(&seg->u.line, t, out);
    case PATH_KIND_CIRCLE_JOG: return path_circle_jog_eval(&seg->u.circle, t, out);
    }
    return PATH_BAD_INPUT;
}

PathStatus path_end_time(const PathSegment *seg, double *tf)
{
    if (!seg || !tf)
        return PATH_BAD_INPUT;
    switch (seg->kind) {
    case PATH_KIND_PTP: *tf = seg->u.ptp.tf; return PATH_OK;
    case PATH_KIND_LINE_JOG: *tf = seg->u.line.vc.tf; return PATH_OK;
    case PATH_KIND_CIRCLE_JOG: *tf = seg->u.circle.vc.tf; return PATH_OK;
    }
    return PATH_BAD_INPUT;
}
