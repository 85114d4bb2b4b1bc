/* plc_types.h -- type descriptors of process variables: the IEC 61131-3 elementary types, ARRAY,
 * STRUCT, enumerations and fixed-length STRING, as plain structs a program defines statically.
 * Standalone C99 (part of the public API; no runtime internals). */
#ifndef PLC_TYPES_H
#define PLC_TYPES_H

#include <stddef.h>
#include <stdint.h>

typedef enum PlcTypeKind {
    PLC_T_BOOL = 1, /* uint8_t, 0 or 1 */
    PLC_T_SINT,     /* int8_t */
    PLC_T_INT,      /* int16_t */
    PLC_T_DINT,     /* int32_t */
    PLC_T_LINT,     /* int64_t */
    PLC_T_USINT,    /* uint8_t */
    PLC_T_UINT,     /* uint16_t */
    PLC_T_UDINT,    /* uint32_t */
    PLC_T_ULINT,    /* uint64_t */
    PLC_T_REAL,     /* float */
    PLC_T_LREAL,    /* double */
    PLC_T_ENUM,     /* int32_t, one of the named values */
    PLC_T_STRING,   /* char[count + 1], NUL-terminated, at most count characters */
    PLC_T_ARRAY,    /* count elements of elem, indexed lower .. lower + count - 1 */
    PLC_T_STRUCT    /* a C struct of size bytes with named members */
} PlcTypeKind;

typedef struct PlcType PlcType;

/* One member of a STRUCT: offsetof() in the C struct, its type and SI unit ("" if none). */
typedef struct PlcMember {
    const char *name;
    size_t offset;
    const PlcType *type;
    const char *unit;
} PlcMember;

/* One value of an enumeration. */
typedef struct PlcEnumValue {
    const char *name;
    int32_t value;
} PlcEnumValue;

/* A type. Only the fields of its kind are used; the descriptor (and everything it points
 * to) must stay valid while the runtime exists: define it static const. */
struct PlcType {
    PlcTypeKind kind;
    const char *name;             /* STRUCT / ENUM: the type's name, e.g. "RobotParameter" */
    size_t size;                  /* STRUCT: sizeof the C struct; other kinds: 0 (derived) */
    uint32_t count;               /* ARRAY: elements; STRING: maximum characters */
    int32_t lower;                /* ARRAY: lower index bound (IEC ARRAY[lower..upper]) */
    const PlcType *elem;          /* ARRAY: the element type */
    const PlcMember *members;     /* STRUCT */
    uint32_t nmembers;
    const PlcEnumValue *values;   /* ENUM */
    uint32_t nvalues;
};

/* The elementary types. */
extern const PlcType plc_type_bool, plc_type_sint, plc_type_int, plc_type_dint, plc_type_lint,
    plc_type_usint, plc_type_uint, plc_type_udint, plc_type_ulint, plc_type_real, plc_type_lreal;

/* Static initialisers: ARRAY[0..n-1] OF *elem, STRING[n], a STRUCT member, a STRUCT. */
#define PLC_ARRAY_TYPE(elem_, n_) {PLC_T_ARRAY, NULL, 0, (n_), 0, (elem_), NULL, 0, NULL, 0}
#define PLC_STRING_TYPE(n_) {PLC_T_STRING, NULL, 0, (n_), 0, NULL, NULL, 0, NULL, 0}
#define PLC_MEMBER(ctype_, field_, type_, unit_) {#field_, offsetof(ctype_, field_), (type_), (unit_)}
/* The number of entries of a PlcMember (or PlcEnumValue) array: a STRUCT type's member count
 * from its table, so a member added to the table cannot be left out of the count. */
#define PLC_COUNT(array_) ((int)(sizeof(array_) / sizeof((array_)[0])))
#define PLC_STRUCT_TYPE(ctype_, members_, n_) \
    {PLC_T_STRUCT, #ctype_, sizeof(ctype_), 0, 0, NULL, (members_), (n_), NULL, 0}
#define PLC_ENUM_TYPE(name_, values_, n_) {PLC_T_ENUM, (name_), 0, 0, 0, NULL, NULL, 0, (values_), (n_)}

#define PLC_TYPE_DEPTH_MAX 8      /* nesting of ARRAY / STRUCT */
#define PLC_STRING_MAX 1024       /* longest STRING[n] */
#define PLC_TYPE_NAME_MAX 96      /* room for a printable type name */

/* Bytes a value of t occupies, or 0 for an invalid descriptor. */
size_t plc_type_size(const PlcType *t);
/* Alignment (1, 2, 4 or 8) of a value of t. */
size_t plc_type_align(const PlcType *t);
/* 0 if t is a valid descriptor; else -1 and why says what is wrong (why may be NULL). */
int plc_type_check(const PlcType *t, char *why, size_t len);
/* 1 if a and b describe the same layout (same pointer, or equal field by field). */
int plc_type_equal(const PlcType *a, const PlcType *b);
/* Printable IEC name: "LREAL", "STRING[80]", "ARRAY[0..3] OF LREAL", "RobotParameter";
 * returns buf (truncated to len). */
const char *plc_type_name(const PlcType *t, char *buf, size_t len);
/* Hash of the layout (kinds, sizes, member names, offsets, units, enum values): equal
 * layouts, equal signatures. Used to refuse a retain file saved for another layout. */
uint64_t plc_type_signature(const PlcType *t);
/* The part of t at path: "" (all), "l3" (member), "[2]" (element, IEC index), "q[1].x".
 * 0 with *offset and *sub, or -1 when the path names nothing. */
int plc_type_locate(const PlcType *t, const char *path, size_t *offset, const PlcType **sub);
/* Name of an enumeration value, or NULL. */
const char *plc_enum_name(const PlcType *t, int32_t value);

#endif
