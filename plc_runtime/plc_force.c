/* plc_force.c -- forcing process variables (plc_client.h): which paths the task table's
 * [force] allows, the checks that refuse a force before anything changes, the list of forces
 * kept under ext_lock and published to the consumers as one state (plc_image.h), the log line
 * of every force, release and refusal with who asked, and the marks of `plc vars`. */
#include <stdarg.h>
#include <string.h>

#include "plc_runtime/plc_clock.h"
#include "plc_runtime/plc_runtime.h"

/* A refusal's reason: room for the path, a patterns' source file and a value's reason. */
#define REASON_MAX (PLC_ERR_MAX + 2 * PLC_FORCE_PATH_MAX + 64)

/* Runtime time: the bus instant between emulated cycles, the monotonic clock in real time. */
static int64_t now_ns(const PlcRuntime *rt)
{
    if (rt->emulated)
        return rt->elapsed_ns;
    return rt->epoch_ns ? plc_mono_ns() - rt->epoch_ns : 0;
}

/* One line of the runtime's log, whole (a class's supervisor may print at the same time). */
static void log_line(PlcRuntime *rt, const char *fmt, ...) PLC_PRINTF(2, 3);
static void log_line(PlcRuntime *rt, const char *fmt, ...)
{
    FILE *f = rt->log_file;
    if (!f)
        return;
    va_list ap;
    va_start(ap, fmt);
    flockfile(f);
    plc_log_time(f, now_ns(rt));
    fputc(' ', f);
    vfprintf(f, fmt, ap);
    fputc('\n', f);
    fflush(f);
    funlockfile(f);
    va_end(ap);
}

static int valid_who(const char *who)
{
    size_t n = who ? strlen(who) : 0;
    if (n == 0 || n >= PLC_FORCE_WHO_MAX)
        return 0;
    for (; *who; who++)
        if ((unsigned char)*who < 0x20 || *who == 0x7f)
            return 0; /* one log line per force: no line break in it */
    return 1;
}

/* A pattern matches path, or the variable or a part that path lies in ("Robot.status"
 * allows "Robot.status.state"). */
static int allowed(const PlcForceCfg *fc, const char *path)
{
    char head[PLC_FORCE_PATH_MAX];
    size_t n = strlen(path);
    if (n >= sizeof head)
        return 0;
    for (int k = 0; k < fc->npatterns; k++) {
        if (plc_glob_match(fc->pattern[k], path, 0))
            return 1;
        for (size_t i = 1; i < n; i++)
            if (path[i] == '.' || path[i] == '[') {
                memcpy(head, path, i);
                head[i] = '\0';
                if (plc_glob_match(fc->pattern[k], head, 0))
                    return 1;
            }
    }
    return 0;
}

int plc_client_force_allowed(PlcRuntime *rt, const char *path)
{
    return rt && path && rt->cfg.force.defined && allowed(&rt->cfg.force, path);
}

/* --- the list of forces (ext_lock held) -------------------------------------------------- */

static int same_part(const PlcForceSet *s, int i, uint32_t off, uint32_t size)
{
    return s->offset[i] == off && s->size[i] == size;
}

static int overlaps(const PlcForceSet *s, int i, uint32_t off, uint32_t size)
{
    return off < s->offset[i] + s->size[i] && s->offset[i] < off + size;
}

static int find_part(const PlcForces *f, uint32_t off, uint32_t size)
{
    for (uint32_t i = 0; i < f->set.n; i++)
        if (same_part(&f->set, (int)i, off, size))
            return (int)i;
    return -1;
}

static void value_text(const PlcForces *f, int i, char *buf, size_t len)
{
    plc_value_format(f->entry[i].type, f->set.value + f->set.at[i], buf, len);
}

/* Part i out of the list: its value bytes closed up, the later parts moved down. */
static void remove_part(PlcForces *f, int i)
{
    PlcForceSet *s = &f->set;
    uint32_t at = s->at[i], size = s->size[i];
    memmove(s->value + at, s->value + at + size, s->used - at - size);
    for (uint32_t j = (uint32_t)i; j + 1 < s->n; j++) {
        s->offset[j] = s->offset[j + 1];
        s->size[j] = s->size[j + 1];
        s->owner[j] = s->owner[j + 1];
        s->at[j] = s->at[j + 1] - size; /* values lie in list order */
        f->entry[j] = f->entry[j + 1];
    }
    s->n--;
    s->used -= size;
}

/* Who, the start, [force] and the path: the checks before the value. */
static int resolve(PlcRuntime *rt, const char *path, const char *who, PlcPvRef *ref, char *why,
                   size_t len)
{
    if (!valid_who(who))
        return snprintf(why, len, "who asked must be named (1..%d printable characters)",
                        PLC_FORCE_WHO_MAX - 1), PLC_ERR_ARG;
    if (!path || !path[0] || strlen(path) >= PLC_FORCE_PATH_MAX)
        return snprintf(why, len, "no path, or one of %d characters or more", PLC_FORCE_PATH_MAX),
               PLC_ERR_ARG;
    if (!rt->started)
        return snprintf(why, len, "the runtime has not started (forces act on a running one)"),
               PLC_ERR_STATE;
    if (!rt->cfg.force.defined)
        return snprintf(why, len, "forcing is off: the task table %s has no [force] section",
                        rt->cfg.source), PLC_ERR_DENIED;
    if (plc_client_ref(rt, path, ref) != PLC_OK)
        return snprintf(why, len, "no process variable or part '%s'", path), PLC_ERR_NOT_FOUND;
    if (!allowed(&rt->cfg.force, path))
        return snprintf(why, len, "'%s' is not allowed to be forced by [force] allow (%s:%d)", path,
                        rt->cfg.source, rt->cfg.force.line), PLC_ERR_DENIED;
    return PLC_OK;
}

/* Enter (or replace) the force of ref's part and publish the new state. */
static int enter(PlcRuntime *rt, const char *path, const PlcPvRef *ref, const void *value,
                 const char *who, char *was, size_t waslen, char *why, size_t len)
{
    PlcForces *f = &rt->forces;
    PlcForceSet *s = &f->set;
    const PlcPvVar *v = plc_pv_table_var(&rt->pv, ref->pv);
    uint32_t off = v->offset + (uint32_t)ref->offset, size = (uint32_t)plc_type_size(ref->type);
    for (uint32_t k = 0; k < s->n; k++)
        if (overlaps(s, (int)k, off, size) && !same_part(s, (int)k, off, size))
            return snprintf(why, len, "'%s' overlaps the force of '%s': release that first", path,
                            f->entry[k].path), PLC_ERR_STATE;
    int i = find_part(f, off, size);
    was[0] = '\0';
    if (i >= 0) {
        value_text(f, i, was, waslen);
    } else {
        if (s->n >= PLC_FORCE_MAX)
            return snprintf(why, len, "%d parts are forced already (at most %d)", PLC_FORCE_MAX,
                            PLC_FORCE_MAX), PLC_ERR_FULL;
        if (size > PLC_FORCE_BYTES - s->used)
            return snprintf(why, len, "the forced values would take more than %d bytes (%u of "
                            "them used, %u more asked)", PLC_FORCE_BYTES, (unsigned)s->used,
                            (unsigned)size), PLC_ERR_FULL;
        i = (int)s->n++;
        s->offset[i] = off;
        s->size[i] = size;
        s->owner[i] = v->owner;
        s->at[i] = s->used;
        s->used += size;
    }
    memcpy(s->value + s->at[i], value, size);
    PlcForceEntry *e = &f->entry[i];
    snprintf(e->path, sizeof e->path, "%s", path);
    snprintf(e->who, sizeof e->who, "%s", who);
    e->since_ns = now_ns(rt);
    e->pv = ref->pv;
    e->type = ref->type;
    plc_pv_force_publish(&rt->pv, s);
    return PLC_OK;
}

/* The log line of a force or its refusal, and why handed back. */
static int report(PlcRuntime *rt, int rc, const char *path, const char *who, const PlcPvRef *ref,
                  const char *was, const char *reason, char *why, size_t whylen)
{
    const char *p = path ? path : "(none)", *w = valid_who(who) ? who : "(nobody)";
    if (rc == PLC_OK) {
        char val[PLC_VALUE_TEXT_MAX], tn[PLC_TYPE_NAME_MAX];
        int i = find_part(&rt->forces, plc_pv_table_var(&rt->pv, ref->pv)->offset +
                          (uint32_t)ref->offset, (uint32_t)plc_type_size(ref->type));
        value_text(&rt->forces, i, val, sizeof val);
        if (was[0])
            log_line(rt, "FORCE %s := %s (was %s) by %s", p, val, was, w);
        else
            log_line(rt, "FORCE %s := %s (%s) by %s", p, val, plc_type_name(ref->type, tn, sizeof tn),
                     w);
        reason = "forced";
    } else {
        log_line(rt, "FORCE REFUSED %s by %s: %s", p, w, reason);
    }
    if (why && whylen)
        snprintf(why, whylen, "%s", reason);
    return rc;
}

int plc_client_force(PlcRuntime *rt, const char *path, const PlcType *type, const void *value,
                     const char *who, char *why, size_t whylen)
{
    char reason[REASON_MAX], was[PLC_VALUE_TEXT_MAX] = "", a[PLC_TYPE_NAME_MAX], b[PLC_TYPE_NAME_MAX];
    PlcPvRef ref;
    if (!rt)
        return PLC_ERR_ARG;
    int taken = plc_client_lock(rt);
    int rc = resolve(rt, path, who, &ref, reason, sizeof reason);
    if (rc == PLC_OK && (!type || !value))
        rc = PLC_ERR_ARG, snprintf(reason, sizeof reason, "no type or no value");
    else if (rc == PLC_OK && !plc_type_equal(type, ref.type))
        rc = PLC_ERR_TYPE, snprintf(reason, sizeof reason, "'%s' is %s, not %s", path,
                                    plc_type_name(ref.type, a, sizeof a),
                                    plc_type_name(type, b, sizeof b));
    else if (rc == PLC_OK)
        rc = plc_value_check(ref.type, value, reason, sizeof reason);
    if (rc == PLC_OK)
        rc = enter(rt, path, &ref, value, who, was, sizeof was, reason, sizeof reason);
    rc = report(rt, rc, path, who, &ref, was, reason, why, whylen);
    if (taken)
        pthread_mutex_unlock(&rt->ext_lock);
    return rc;
}

int plc_client_force_text(PlcRuntime *rt, const char *path, const char *text, const char *who,
                          char *why, size_t whylen)
{
    char reason[REASON_MAX], was[PLC_VALUE_TEXT_MAX] = "";
    uint64_t value[PLC_STRING_MAX / 8 + 1]; /* the largest part with a text form: STRING[1024] */
    PlcPvRef ref;
    if (!rt)
        return PLC_ERR_ARG;
    int taken = plc_client_lock(rt);
    int rc = resolve(rt, path, who, &ref, reason, sizeof reason);
    if (rc == PLC_OK && !text)
        rc = PLC_ERR_ARG, snprintf(reason, sizeof reason, "no value");
    else if (rc == PLC_OK) {
        char what[PLC_ERR_MAX];
        rc = plc_value_parse(ref.type, text, value, what, sizeof what);
        if (rc != PLC_OK)
            snprintf(reason, sizeof reason, "%s: %s", path, what);
    }
    if (rc == PLC_OK)
        rc = enter(rt, path, &ref, value, who, was, sizeof was, reason, sizeof reason);
    rc = report(rt, rc, path, who, &ref, was, reason, why, whylen);
    if (taken)
        pthread_mutex_unlock(&rt->ext_lock);
    return rc;
}

static void log_release(PlcRuntime *rt, int i, const char *who)
{
    char val[PLC_VALUE_TEXT_MAX];
    value_text(&rt->forces, i, val, sizeof val);
    log_line(rt, "FORCE RELEASED %s (was %s, forced by %s) by %s", rt->forces.entry[i].path, val,
             rt->forces.entry[i].who, who);
}

int plc_client_release(PlcRuntime *rt, const char *path, const char *who)
{
    PlcPvRef ref;
    if (!rt || !path || !valid_who(who))
        return PLC_ERR_ARG;
    int taken = plc_client_lock(rt);
    int released = 0;
    if (plc_client_ref(rt, path, &ref) == PLC_OK) {
        /* The part itself, or every forced part inside it ("P.status" releases its members). */
        uint32_t lo = plc_pv_table_var(&rt->pv, ref.pv)->offset + (uint32_t)ref.offset;
        uint32_t hi = lo + (uint32_t)plc_type_size(ref.type);
        PlcForceSet *s = &rt->forces.set;
        for (uint32_t i = 0; i < s->n;) {
            if (s->offset[i] >= lo && s->offset[i] + s->size[i] <= hi) {
                log_release(rt, (int)i, who);
                remove_part(&rt->forces, (int)i);
                released++;
            } else {
                i++;
            }
        }
    }
    if (released)
        plc_pv_force_publish(&rt->pv, &rt->forces.set);
    else
        log_line(rt, "FORCE RELEASE REFUSED %s by %s: not forced", path, who);
    if (taken)
        pthread_mutex_unlock(&rt->ext_lock);
    return released ? PLC_OK : PLC_ERR_NOT_FOUND;
}

int plc_client_release_all(PlcRuntime *rt, const char *who)
{
    if (!rt || !valid_who(who))
        return PLC_ERR_ARG;
    int taken = plc_client_lock(rt);
    int n = (int)rt->forces.set.n;
    for (int i = 0; i < n; i++)
        log_release(rt, i, who);
    if (n) {
        rt->forces.set.n = rt->forces.set.used = 0;
        plc_pv_force_publish(&rt->pv, &rt->forces.set);
    }
    if (taken)
        pthread_mutex_unlock(&rt->ext_lock);
    return n;
}

int plc_client_forced(PlcRuntime *rt, PlcForceInfo *out, int max)
{
    if (!rt || !out || max < 0)
        return PLC_ERR_ARG;
    int taken = plc_client_lock(rt);
    int n = (int)rt->forces.set.n < max ? (int)rt->forces.set.n : max;
    for (int i = 0; i < n; i++) {
        const PlcForceEntry *e = &rt->forces.entry[i];
        PlcForceInfo *o = &out[i];
        snprintf(o->path, sizeof o->path, "%s", e->path);
        plc_type_name(e->type, o->type_name, sizeof o->type_name);
        value_text(&rt->forces, i, o->value, sizeof o->value);
        snprintf(o->who, sizeof o->who, "%s", e->who);
        o->since_ns = e->since_ns;
    }
    if (taken)
        pthread_mutex_unlock(&rt->ext_lock);
    return n;
}

/* --- what clients and `plc vars` see ----------------------------------------------------- */

void plc_force_overlay_read(PlcRuntime *rt, size_t lo, size_t size, void *out)
{
    const PlcForceSet *s = &rt->forces.set;
    for (uint32_t i = 0; i < s->n; i++) {
        size_t a = s->offset[i] > lo ? s->offset[i] : lo;
        size_t b = s->offset[i] + s->size[i] < lo + size ? s->offset[i] + s->size[i] : lo + size;
        if (a < b)
            memcpy((uint8_t *)out + (a - lo), s->value + s->at[i] + (a - s->offset[i]), b - a);
    }
}

void plc_force_flags(PlcRuntime *rt, int pv, char *buf, size_t len)
{
    const PlcForceCfg *fc = &rt->cfg.force;
    const PlcPvVar *v = plc_pv_table_var(&rt->pv, pv);
    buf[0] = '\0';
    if (!v || !fc->defined)
        return;
    int whole = 0, part = 0;
    int taken = plc_client_lock(rt);
    for (uint32_t i = 0; i < rt->forces.set.n; i++)
        if (rt->forces.entry[i].pv == pv) {
            if (rt->forces.set.size[i] == v->size)
                whole = 1;
            else
                part = 1;
        }
    if (taken)
        pthread_mutex_unlock(&rt->ext_lock);
    if (whole || part) {
        snprintf(buf, len, "%s", whole ? "FORCED" : "FORCED:part");
        return;
    }
    if (allowed(fc, v->name)) {
        snprintf(buf, len, "force");
        return;
    }
    char dot[PLC_PV_NAME_MAX + 1], bracket[PLC_PV_NAME_MAX + 1];
    snprintf(dot, sizeof dot, "%s.", v->name);
    snprintf(bracket, sizeof bracket, "%s[", v->name);
    for (int k = 0; k < fc->npatterns; k++)
        if (plc_glob_match(fc->pattern[k], dot, 1) || plc_glob_match(fc->pattern[k], bracket, 1)) {
            snprintf(buf, len, "force:part");
            return;
        }
}

void plc_force_print(PlcRuntime *rt, FILE *f)
{
    PlcForceInfo in[PLC_FORCE_MAX];
    int n = plc_client_forced(rt, in, PLC_FORCE_MAX);
    if (rt->cfg.force.defined) {
        fprintf(f, "force allowed by %s:%d:", rt->cfg.source, rt->cfg.force.line);
        for (int k = 0; k < rt->cfg.force.npatterns; k++)
            fprintf(f, "%s %s", k ? "," : "", rt->cfg.force.pattern[k]);
        fprintf(f, "\n");
    }
    for (int i = 0; i < n; i++) {
        fprintf(f, "forced: %s := %s (%s) by %s since ", in[i].path, in[i].value, in[i].type_name,
                in[i].who);
        plc_log_time(f, in[i].since_ns);
        fprintf(f, "\n");
    }
}
