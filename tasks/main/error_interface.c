/* error_interface.c -- STRUCT descriptors of ErrorHandling's process variables. */
#include "tasks/main/error_interface.h"

#include <stddef.h>

static const PlcType text = PLC_STRING_TYPE(ERROR_TEXT_MAX - 1);
static const PlcType source = PLC_STRING_TYPE(ERROR_SOURCE_MAX - 1);

static const PlcMember entry_members[] = {
    PLC_MEMBER(ErrorEntry, seq, &plc_type_udint, ""),
    PLC_MEMBER(ErrorEntry, t_ns, &plc_type_lint, "ns"),
    PLC_MEMBER(ErrorEntry, source, &source, ""),
    PLC_MEMBER(ErrorEntry, code, &plc_type_dint, ""),
    PLC_MEMBER(ErrorEntry, stops, &plc_type_bool, ""),
    PLC_MEMBER(ErrorEntry, text, &text, ""),
};
static const PlcType entry_type = PLC_STRUCT_TYPE(ErrorEntry, entry_members, PLC_COUNT(entry_members));
static const PlcType entries = PLC_ARRAY_TYPE(&entry_type, ERROR_LIST_MAX);

static const PlcMember list_members[] = {
    PLC_MEMBER(ErrorList, count, &plc_type_udint, ""),
    PLC_MEMBER(ErrorList, entry, &entries, ""),
};
const PlcType error_list_type = PLC_STRUCT_TYPE(ErrorList, list_members, PLC_COUNT(list_members));

static const PlcMember status_members[] = {
    PLC_MEMBER(ErrorStatus, stop, &plc_type_bool, ""),
    PLC_MEMBER(ErrorStatus, safe_stop, &plc_type_bool, ""),
    PLC_MEMBER(ErrorStatus, stops, &plc_type_udint, ""),
    PLC_MEMBER(ErrorStatus, code, &plc_type_dint, ""),
    PLC_MEMBER(ErrorStatus, text, &text, ""),
};
const PlcType error_status_type = PLC_STRUCT_TYPE(ErrorStatus, status_members, PLC_COUNT(status_members));
