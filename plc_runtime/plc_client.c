/* plc_client.c -- the non-cyclic clients' access (plc_client.h). Their variables form one
 * producer, PLC_EXTERNAL, whose staging image is rt->ext.image: a transaction writes there
 * under ext_lock and commit publishes it in one hand-over, so a class latches all or none.
 * Reads copy the producers' publications lock free, as one snapshot. */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "plc_runtime/plc_runtime.h"

int plc_client_count(PlcRuntime *rt) { return rt ? rt->pv.count : PLC_ERR_ARG; }

int plc_client_info(PlcRuntime *rt, int pv, PlcPvInfo *out)
{
    return rt ? plc_pv_fill_info(&rt->pv, pv, out) : PLC_ERR_ARG;
}

int plc_client_find(PlcRuntime *rt, const char *name)
{
    return rt ? plc_pv_table_find(&rt->pv, name) : PLC_ERR_ARG;
}

int plc_client_ref(PlcRuntime *rt, const char *path, PlcPvRef *out)
{
    if (!rt || !path || !out)
        return PLC_ERR_ARG;
    /* The longest declared name that the path starts with, followed by a member or index. */
    int best = PLC_ERR_NOT_FOUND;
    size_t best_len = 0;
    for (int i = 0; i < rt->pv.count; i++) {
        size_t n = strlen(rt->pv.var[i].name);
        if (n > best_len && strncmp(path, rt->pv.var[i].name, n) == 0 &&
            (path[n] == '\0' || path[n] == '.' || path[n] == '[')) {
            best = i;
            best_len = n;
        }
    }
    if (best < 0)
        return best;
    if (plc_type_locate(rt->pv.var[best].type, path + best_len, &out->offset, &out->type) != 0)
        return PLC_ERR_NOT_FOUND;
    out->pv = best;
    return PLC_OK;
}

int plc_client_declare(PlcRuntime *rt, const char *name, const PlcType *type, const char *unit,
                       unsigned flags, const void *initial)
{
    if (!rt)
        return PLC_ERR_ARG;
    if (rt->started)
        return PLC_ERR_STATE;
    int id = plc_pv_table_declare(&rt->pv, name, type, unit, flags, PLC_EXTERNAL, initial);
    if (id >= 0) {
        const PlcPvVar *v = &rt->pv.var[id];
        memcpy(rt->ext.image.b + v->offset, rt->pv.initial.b + v->offset, v->size);
    }
    return id;
}

int plc_client_declare_lreal(PlcRuntime *rt, const char *name, double initial)
{
    return plc_client_declare(rt, name, &plc_type_lreal, "", 0, &initial);
}

/* 1 when this thread holds the open transaction (then ext.image holds its writes). */
static int own_tx(PlcRuntime *rt)
{
    return __atomic_load_n(&rt->tx_open, __ATOMIC_ACQUIRE) &&
           pthread_equal(rt->tx_thread, pthread_self());
}

/* ext_lock, unless this thread holds it already for its open transaction. 1 if taken. */
static int lock_ext(PlcRuntime *rt)
{
    if (own_tx(rt))
        return 0;
    pthread_mutex_lock(&rt->ext_lock);
    return 1;
}

int plc_client_lock(PlcRuntime *rt) { return lock_ext(rt); }

#define SNAPSHOT_RETRIES 1000   /* overtaken copies before PLC_ERR_BUSY: each takes ~1 us */

/* The refs' values as the initial ones (before the start: nothing was handed over). */
static void read_initial(PlcRuntime *rt, const PlcPvRef *refs, void *const *outs, int n)
{
    int taken = lock_ext(rt);
    for (int i = 0; i < n; i++) {
        const PlcPvVar *v = &rt->pv.var[refs[i].pv];
        const PlcArena *src = v->owner == PLC_EXTERNAL ? &rt->ext.image : &rt->pv.initial;
        memcpy(outs[i], src->b + v->offset + refs[i].offset, plc_type_size(refs[i].type));
    }
    if (taken)
        pthread_mutex_unlock(&rt->ext_lock);
}

/* What a client reads of a forced part is the forced value (plc_force.c). The forces change
 * under ext_lock: taken only when the table allows forcing at all. */
static void overlay_forces(PlcRuntime *rt, const PlcPvRef *refs, void *const *outs, int n)
{
    if (!rt->cfg.force.defined)
        return;
    int taken = lock_ext(rt);
    for (int i = 0; i < n; i++)
        plc_force_overlay_read(rt, rt->pv.var[refs[i].pv].offset + refs[i].offset,
                               plc_type_size(refs[i].type), outs[i]);
    if (taken)
        pthread_mutex_unlock(&rt->ext_lock);
}

/* The generation of every producer first, then every copy, then every generation again:
 * each producer kept its generation over an interval that holds the whole of [last first
 * look, first second look], so all values are of one instant. */
int plc_client_read_many(PlcRuntime *rt, const PlcPvRef *refs, void *const *outs, int n,
                         uint64_t *gens)
{
    if (!rt || !refs || !outs || n < 0)
        return PLC_ERR_ARG;
    for (int i = 0; i < n; i++) {
        const PlcPvVar *v = plc_pv_table_var(&rt->pv, refs[i].pv);
        if (!outs[i] || !refs[i].type)
            return PLC_ERR_ARG;
        if (!v)
            return PLC_ERR_HANDLE;
        size_t size = plc_type_size(refs[i].type);
        if (refs[i].offset > v->size || size > v->size - refs[i].offset)
            return PLC_ERR_TYPE;
    }
    if (!rt->started) {
        read_initial(rt, refs, outs, n);
        for (int i = 0; gens && i < n; i++)
            gens[i] = 0;
        return PLC_OK;
    }
    int mine = own_tx(rt); /* then nobody else publishes PLC_EXTERNAL meanwhile */
    unsigned used = 0;     /* the producers involved */
    for (int i = 0; i < n; i++)
        used |= 1u << rt->pv.var[refs[i].pv].owner;
    for (int attempt = 0; attempt < SNAPSHOT_RETRIES; attempt++) {
        uint64_t gen[PLC_PRODUCERS];
        for (int p = 0; p < PLC_PRODUCERS; p++)
            if (used & (1u << p))
                gen[p] = plc_pv_generation(&rt->pv, p);
        for (int i = 0; i < n; i++) {
            const PlcPvVar *v = &rt->pv.var[refs[i].pv];
            uint32_t off = v->offset + (uint32_t)refs[i].offset;
            uint32_t size = (uint32_t)plc_type_size(refs[i].type);
            if (mine && v->owner == PLC_EXTERNAL)
                memcpy(outs[i], rt->ext.image.b + off, size);
            else
                plc_pv_copy_part(&rt->pv, v->owner, gen[v->owner], off, size, outs[i]);
        }
        int whole = 1;
        for (int p = 0; p < PLC_PRODUCERS && whole; p++)
            if (used & (1u << p))
                whole = plc_pv_unchanged(&rt->pv, p, gen[p]);
        if (whole) {
            for (int i = 0; gens && i < n; i++)
                gens[i] = gen[rt->pv.var[refs[i].pv].owner];
            overlay_forces(rt, refs, outs, n);
            return PLC_OK;
        }
    }
    return PLC_ERR_BUSY;
}

int plc_client_read_ref(PlcRuntime *rt, const PlcPvRef *ref, void *out)
{
    if (!ref || !out)
        return PLC_ERR_ARG;
    void *const outs[1] = {out};
    return plc_client_read_many(rt, ref, outs, 1, NULL);
}

uint64_t plc_client_generation(PlcRuntime *rt, int pv)
{
    const PlcPvVar *v = rt ? plc_pv_table_var(&rt->pv, pv) : NULL;
    return v && rt->started ? plc_pv_generation(&rt->pv, v->owner) : 0;
}

/* A whole variable as a reference, its type checked. */
static int whole(PlcRuntime *rt, int pv, const PlcType *type, PlcPvRef *ref)
{
    const PlcPvVar *v = rt ? plc_pv_table_var(&rt->pv, pv) : NULL;
    if (!rt || !type)
        return PLC_ERR_ARG;
    if (!v)
        return PLC_ERR_HANDLE;
    if (!plc_type_equal(v->type, type))
        return PLC_ERR_TYPE;
    *ref = (PlcPvRef){pv, 0, type};
    return PLC_OK;
}

int plc_client_read(PlcRuntime *rt, int pv, const PlcType *type, void *out)
{
    PlcPvRef ref;
    int rc = whole(rt, pv, type, &ref);
    return rc == PLC_OK ? plc_client_read_ref(rt, &ref, out) : rc;
}

int plc_client_read_lreal(PlcRuntime *rt, int pv, double *out)
{
    return plc_client_read(rt, pv, &plc_type_lreal, out);
}

/* --- transactions ------------------------------------------------------------------------- */

int plc_client_begin(PlcRuntime *rt, PlcTx *tx)
{
    if (!rt || !tx)
        return PLC_ERR_ARG;
    if (!rt->started)
        return PLC_ERR_STATE; /* before the start, the declared initial values are the values */
    pthread_mutex_lock(&rt->ext_lock);
    rt->tx_thread = pthread_self();
    __atomic_store_n(&rt->tx_open, 1, __ATOMIC_RELEASE);
    *tx = (PlcTx){rt, 1, 0};
    return PLC_OK;
}

int plc_client_tx_write_ref(PlcTx *tx, const PlcPvRef *ref, const void *value)
{
    if (!tx || !tx->open || !ref || !value || !ref->type)
        return PLC_ERR_ARG;
    PlcRuntime *rt = tx->rt;
    const PlcPvVar *v = plc_pv_table_var(&rt->pv, ref->pv);
    if (!v)
        return PLC_ERR_HANDLE;
    if (v->owner != PLC_EXTERNAL)
        return PLC_ERR_OWNER;
    size_t size = plc_type_size(ref->type);
    if (ref->offset > v->size || size > v->size - ref->offset)
        return PLC_ERR_TYPE;
    memcpy(rt->ext.image.b + v->offset + ref->offset, value, size);
    tx->writes++;
    return PLC_OK;
}

int plc_client_tx_write(PlcTx *tx, int pv, const PlcType *type, const void *value)
{
    PlcPvRef ref;
    int rc = tx && tx->open ? whole(tx->rt, pv, type, &ref) : PLC_ERR_ARG;
    return rc == PLC_OK ? plc_client_tx_write_ref(tx, &ref, value) : rc;
}

int plc_client_tx_write_lreal(PlcTx *tx, int pv, double value)
{
    return plc_client_tx_write(tx, pv, &plc_type_lreal, &value);
}

static void close_tx(PlcTx *tx)
{
    __atomic_store_n(&tx->rt->tx_open, 0, __ATOMIC_RELEASE);
    tx->open = 0;
    pthread_mutex_unlock(&tx->rt->ext_lock);
}

int plc_client_commit(PlcTx *tx)
{
    if (!tx || !tx->open)
        return PLC_ERR_ARG;
    if (tx->writes)
        plc_pv_publish(&tx->rt->pv, PLC_EXTERNAL, &tx->rt->ext.image);
    close_tx(tx);
    return PLC_OK;
}

void plc_client_abort(PlcTx *tx)
{
    if (!tx || !tx->open)
        return;
    /* Back to the last publication: nobody else publishes PLC_EXTERNAL while we hold the
     * lock, so the first copy succeeds. */
    PlcRuntime *rt = tx->rt;
    if (tx->writes)
        plc_pv_copy_producer(&rt->pv, PLC_EXTERNAL, &rt->ext.image, &rt->ext.scratch);
    close_tx(tx);
}

int plc_client_write_lreal(PlcRuntime *rt, int pv, double value)
{
    PlcTx tx;
    PlcPvRef ref;
    int rc = whole(rt, pv, &plc_type_lreal, &ref);
    if (rc == PLC_OK && plc_pv_table_var(&rt->pv, pv)->owner != PLC_EXTERNAL)
        rc = PLC_ERR_OWNER;
    if (rc == PLC_OK)
        rc = plc_client_begin(rt, &tx);
    if (rc != PLC_OK)
        return rc;
    rc = plc_client_tx_write_ref(&tx, &ref, &value);
    if (rc == PLC_OK)
        return plc_client_commit(&tx);
    plc_client_abort(&tx);
    return rc;
}

int plc_client_failures(PlcRuntime *rt, PlcFailure *out, int max)
{
    if (!rt || !out || max < 0)
        return PLC_ERR_ARG;
    return plc_failures_latest(&rt->ctx[0], out, max);
}

int plc_client_service_mode(PlcRuntime *rt)
{
    return rt && __atomic_load_n(&rt->service_mode, __ATOMIC_ACQUIRE) ? 1 : 0;
}

uint64_t plc_client_violations(PlcRuntime *rt)
{
    return rt ? __atomic_load_n(&rt->violations, __ATOMIC_ACQUIRE) : 0;
}

/* Emulated: at once (the caller is the non-cyclic world between bus instants). Real time,
 * while plc_rt_run runs: the supervisor leaves service mode in its own thread (where it
 * entered it), so this asks it and waits (polling, at most its 5 ms period). */
int plc_client_service_reset(PlcRuntime *rt)
{
    if (!rt)
        return PLC_ERR_STATE;
    if (rt->emulated || !__atomic_load_n(&rt->wake, __ATOMIC_ACQUIRE))
        return plc_runtime_service_reset(rt, rt->elapsed_ns); /* no class thread running */
    if (!__atomic_load_n(&rt->service_mode, __ATOMIC_ACQUIRE))
        return PLC_ERR_STATE;
    uint32_t before = __atomic_load_n(&rt->service_resets, __ATOMIC_ACQUIRE);
    int idle = 0;
    if (!__atomic_compare_exchange_n(&rt->reset_request, &idle, 1, 0, __ATOMIC_ACQ_REL,
                                     __ATOMIC_ACQUIRE))
        return PLC_ERR_STATE; /* another client's reset is under way */
    const struct timespec poll = {0, 1000000L};
    while (__atomic_load_n(&rt->service_resets, __ATOMIC_ACQUIRE) == before) {
        int asked = 1;
        if (!__atomic_load_n(&rt->wake, __ATOMIC_ACQUIRE) &&
            __atomic_compare_exchange_n(&rt->reset_request, &asked, 0, 0, __ATOMIC_ACQ_REL,
                                        __ATOMIC_ACQUIRE))
            return PLC_ERR_STATE; /* the run ended before the supervisor took it */
        nanosleep(&poll, NULL);
    }
    return PLC_OK;
}

void plc_runtime_print_vars(PlcRuntime *rt, FILE *f)
{
    PlcPvInfo in;
    fprintf(f, "%-32s %-28s %7s %-8s %-10s %s\n", "name", "type", "bytes", "owner", "unit", "flags");
    for (int i = 0; plc_client_info(rt, i, &in) == PLC_OK; i++) {
        char owner[PLC_IO_DRIVER_NAME_MAX + 8];
        int io = rt->io ? rt->io->kind[i] : PLC_IO_NONE;
        if (in.owner_class == PLC_OWNER_EXTERNAL)
            snprintf(owner, sizeof owner, "external");
        else if (in.owner_class == PLC_OWNER_IODRIVER)
            snprintf(owner, sizeof owner, "io:%s", rt->io->drv.name); /* the driver's input */
        else
            snprintf(owner, sizeof owner, "#%d", in.owner_class);
        /* flags: an I/O output is class #1's, handed to the driver (io-out:NAME) */
        char flags[PLC_IO_DRIVER_NAME_MAX + 32], force[16];
        plc_force_flags(rt, i, force, sizeof force);
        snprintf(flags, sizeof flags, "%s%s%s%s%s", in.flags & PLC_PV_RETAIN ? "RETAIN" : "",
                 io == PLC_IO_OUT ? "io-out:" : io == PLC_IO_IN ? "io-in" : "",
                 io == PLC_IO_OUT ? rt->io->drv.name : "",
                 force[0] && (io || (in.flags & PLC_PV_RETAIN)) ? "," : "", force);
        fprintf(f, "%-32s %-28s %7zu %-8s %-10s %s\n", in.name, in.type_name, in.size, owner,
                in.unit[0] ? in.unit : "-", flags[0] ? flags : "-");
    }
    if (rt->pv.count == 0)
        fprintf(f, "(no process variables declared)\n");
    plc_force_print(rt, f);
}
