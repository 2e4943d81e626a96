/* io_ply.h - the PLY reader's header model, shared by its two halves
 * (private to engine/): io_ply_header.c parses the header, io_ply.c reads
 * the body it describes. */
#ifndef FACET_IO_PLY_H
#define FACET_IO_PLY_H

#include "io_internal.h"

enum { T_NONE, T_I8, T_U8, T_I16, T_U16, T_I32, T_U32, T_F32, T_F64 };
static const unsigned tsize[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};

enum { R_NONE, R_X, R_Y, R_Z, R_IDX, R_RED, R_GREEN, R_BLUE, R_ALPHA };

#define MAX_ELEMS 64
#define MAX_PROPS 64

typedef struct ply_prop {
    int type;  /* value type (list: item type) */
    int ctype; /* list count type, T_NONE for scalars */
    int role;
} ply_prop;

typedef struct ply_elem {
    char name[32];
    uint64_t count;
    int np;
    ply_prop props[MAX_PROPS];
    int fixed;       /* no list property */
    size_t stride;   /* bytes per item when fixed (binary) */
    size_t min_size; /* least bytes per item (lists empty) */
} ply_elem;

typedef struct ply_header {
    int format; /* 0 ascii, 1 little, 2 big */
    int ne;
    ply_elem el[MAX_ELEMS];
} ply_header;

static inline int is_float_type(int t) { return t == T_F32 || t == T_F64; }

/* Parse the header of data[0..size); *body receives the first byte after
 * end_header's line and *body_line that byte's line.  FCT_ERR_PARSE (or
 * FCT_ERR_LIMIT) naming the header line otherwise. */
int fcti_ply_header(ply_header *h, const char *data, size_t size, size_t *body,
                    uint32_t *body_line);

/* Set the message "line N: <fmt...>" and return st. */
int fcti_ply_herr(int st, uint32_t line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#endif
