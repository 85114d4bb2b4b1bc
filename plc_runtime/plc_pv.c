/* plc_pv.c -- the process-variable part of the public API (plc_api.h): declaration in init,
 * in-place and typed access to the calling class's own image, introspection. Every call
 * answers a status; nothing here allocates or blocks (cyclic code calls it). */
#include <string.h>

#include "plc_runtime/plc_runtime.h"

/* The variable pv if ctx and pv are good, else NULL with *rc the status. */
static const PlcPvVar *var_of(const PlcContext *ctx, int pv, int *rc)
{
    const PlcPvVar *v = ctx ? plc_pv_table_var(&ctx->rt->pv, pv) : NULL;
    *rc = !ctx ? PLC_ERR_ARG : !v ? PLC_ERR_HANDLE : PLC_OK;
    return v;
}

/* The variable pv, checked against type (and, for writes, against the caller's class). */
static const PlcPvVar *checked(const PlcContext *ctx, int pv, const PlcType *type, int write,
                               int *rc)
{
    const PlcPvVar *v = var_of(ctx, pv, rc);
    if (!v)
        return NULL;
    if (!type)
        *rc = PLC_ERR_ARG;
    else if (!plc_type_equal(v->type, type))
        *rc = PLC_ERR_TYPE;
    else if (write && v->owner != ctx->class_index)
        *rc = PLC_ERR_OWNER;
    return *rc == PLC_OK ? v : NULL;
}

int plc_pv_declare_typed(PlcContext *ctx, const char *name, const PlcType *type, const char *unit,
                         unsigned flags, const void *initial)
{
    if (!ctx)
        return PLC_ERR_ARG;
    if (!ctx->in_init || ctx->rt->started)
        return PLC_ERR_STATE;
    char why[128];
    if (type && plc_type_check(type, why, sizeof why) != 0) {
        plc_log(ctx, PLC_LOG_ERROR, "process variable '%s': %s", name ? name : "?", why);
        return PLC_ERR_TYPE;
    }
    int id = plc_pv_table_declare(&ctx->rt->pv, name, type, unit, flags, ctx->class_index, initial);
    if (id >= 0) {
        const PlcPvVar *v = &ctx->rt->pv.var[id];
        memcpy(ctx->image.b + v->offset, ctx->rt->pv.initial.b + v->offset, v->size);
    }
    return id;
}

int plc_pv_restore_check(PlcContext *ctx, int pv, PlcRestoreCheckFn fn, void *user)
{
    if (!ctx || !fn)
        return PLC_ERR_ARG;
    if (!ctx->in_init || ctx->rt->started)
        return PLC_ERR_STATE;
    PlcPvTable *t = &ctx->rt->pv;
    if (pv < 0 || pv >= t->count)
        return PLC_ERR_HANDLE;
    PlcPvVar *v = &t->var[pv];
    if (v->owner != ctx->class_index)
        return PLC_ERR_OWNER;
    if (!(v->flags & PLC_PV_RETAIN))
        return PLC_ERR_ARG;
    v->restore_check = fn;
    v->restore_user = user;
    return PLC_OK;
}

int plc_pv_declare(PlcContext *ctx, const char *name, double initial)
{
    return plc_pv_declare_typed(ctx, name, &plc_type_lreal, "", 0, &initial);
}

int plc_pv_find(PlcContext *ctx, const char *name)
{
    return ctx ? plc_pv_table_find(&ctx->rt->pv, name) : PLC_ERR_ARG;
}

int plc_pv_view(const PlcContext *ctx, int pv, const PlcType *type, const void **ptr)
{
    int rc;
    const PlcPvVar *v = checked(ctx, pv, type, 0, &rc);
    if (!ptr)
        return PLC_ERR_ARG;
    *ptr = v ? ctx->image.b + v->offset : NULL;
    return rc;
}

int plc_pv_edit(PlcContext *ctx, int pv, const PlcType *type, void **ptr)
{
    int rc;
    const PlcPvVar *v = checked(ctx, pv, type, 1, &rc);
    if (!ptr)
        return PLC_ERR_ARG;
    if (rc == PLC_ERR_OWNER)
        ctx->owner_errors++;
    *ptr = v ? ctx->image.b + v->offset : NULL;
    return rc;
}

int plc_pv_get(const PlcContext *ctx, int pv, const PlcType *type, void *out)
{
    const void *p;
    int rc = out ? plc_pv_view(ctx, pv, type, &p) : PLC_ERR_ARG;
    if (rc == PLC_OK)
        memcpy(out, p, plc_type_size(type));
    return rc;
}

int plc_pv_set(PlcContext *ctx, int pv, const PlcType *type, const void *value)
{
    void *p;
    int rc = value ? plc_pv_edit(ctx, pv, type, &p) : PLC_ERR_ARG;
    if (rc == PLC_OK)
        memcpy(p, value, plc_type_size(type));
    return rc;
}

int plc_pv_read(const PlcContext *ctx, int pv, double *out)
{
    return plc_pv_get(ctx, pv, &plc_type_lreal, out);
}

int plc_pv_write(PlcContext *ctx, int pv, double value)
{
    return plc_pv_set(ctx, pv, &plc_type_lreal, &value);
}

int plc_pv_count(const PlcContext *ctx) { return ctx ? ctx->rt->pv.count : PLC_ERR_ARG; }

int plc_pv_info(const PlcContext *ctx, int pv, PlcPvInfo *out)
{
    return ctx ? plc_pv_fill_info(&ctx->rt->pv, pv, out) : PLC_ERR_ARG;
}
