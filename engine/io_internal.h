/* io_internal.h - what the mesh readers share (private to engine/): the
 * readers themselves, called by fct_mesh_read_memory (io_read.c); a cursor
 * over text input; and the face lists every reader builds (io_faces.c). */
#ifndef FACET_IO_INTERNAL_H
#define FACET_IO_INTERNAL_H

#include "engine_internal.h"

/*
 * Readers (engine/mesh_io_*.c).  Each parses data[0..size) into a new mesh.
 * Messages are "line N: what" or "offset N: what" without the file name;
 * fct_mesh_read_memory prefixes "cannot read 'NAME'".
 */
int fcti_read_off(fct_mesh **out, const char *data, size_t size);
int fcti_read_ply(fct_mesh **out, const char *data, size_t size);
int fcti_read_obj(fct_mesh **out, const char *data, size_t size);
int fcti_read_stl(fct_mesh **out, const char *data, size_t size);

/* Readers call this now and then with their parse position: when the input
 * is a file mapped by fct_mesh_read, pages already parsed are dropped from
 * memory so peak RSS stays near the size of the mesh, not mesh + file.
 * Harmless for memory input.  `p` must only move forward. */
void fcti_io_progress(const char *p);

/* A cursor over text input shared by the ASCII readers. */
typedef struct fcti_text {
    const char *p, *end, *data;
    uint32_t line; /* 1-based line of p */
} fcti_text;

static inline void fcti_text_init(fcti_text *t, const char *data, size_t size)
{
    t->p = t->data = data;
    t->end = data + size;
    t->line = 1;
}

/* Set the message "line N: <fmt...>" (N = t->line) and return st. */
int fcti_text_error(int st, const fcti_text *t, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Skip blanks within the line (space, tab, CR, FF, VT). */
static inline void fcti_skip_blank(fcti_text *t)
{
    const char *p = t->p, *e = t->end;
    while (p < e && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\f' || *p == '\v')) p++;
    t->p = p;
}

/* Skip blanks, newlines and (when comment != 0) comments running from
 * `comment` to the end of the line. */
static inline void fcti_skip_space(fcti_text *t, char comment)
{
    const char *p = t->p, *e = t->end;
    while (p < e) {
        char c = *p;
        if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
            p++;
        } else if (c == '\n') {
            p++;
            t->line++;
        } else if (comment && c == comment) {
            while (p < e && *p != '\n') p++;
        } else {
            break;
        }
    }
    t->p = p;
}

/* Move past the next newline (or to the end). */
static inline void fcti_skip_line(fcti_text *t)
{
    const char *p = t->p, *e = t->end;
    while (p < e && *p != '\n') p++;
    if (p < e) {
        p++;
        t->line++;
    }
    t->p = p;
}

/* After blanks: at end of line, end of input or a comment? */
static inline int fcti_at_eol(fcti_text *t, char comment)
{
    fcti_skip_blank(t);
    return t->p >= t->end || *t->p == '\n' || (comment && *t->p == comment);
}

/* Is the byte a token separator (or are we at the end)? */
static inline int fcti_is_sep(const fcti_text *t, const char *q)
{
    return q >= t->end || *q == ' ' || *q == '\t' || *q == '\n' || *q == '\r' || *q == '\f' ||
           *q == '\v';
}

/* Growing face lists for the readers (engine/io_faces.c): sizes stay NULL
 * while every face is a triangle, colours NULL until a face has one. */
typedef struct fcti_faces {
    uint32_t n, cap;
    uint32_t *sizes;
    uint32_t *idx;
    size_t n_idx, cap_idx;
    uint8_t *colors;
} fcti_faces;

/* Room for `faces` faces and `indices` indices up front (hints; they grow). */
int fcti_faces_init(fcti_faces *b, size_t faces, size_t indices);
/* Append a face of `size` vertices; returns where to write its indices, or
 * NULL (error set) when out of memory or beyond 32-bit counts. */
uint32_t *fcti_faces_add(fcti_faces *b, uint32_t size);
/* fcti_faces_add with the common case (a triangle while all are triangles,
 * room left) inlined for the readers' hot loops. */
static inline uint32_t *fcti_faces_add_fast(fcti_faces *b, uint32_t size)
{
    if (size == 3 && !b->sizes && !b->colors && b->n < b->cap && b->n_idx + 3 <= b->cap_idx) {
        uint32_t *r = b->idx + b->n_idx;
        b->n_idx += 3;
        b->n++;
        return r;
    }
    return fcti_faces_add(b, size);
}
/* Set the colour of the last face added (earlier faces get opaque grey). */
int fcti_faces_color(fcti_faces *b, const uint8_t rgba[4]);
/* Hand the faces to m (fcti_mesh_take_faces) and empty b. */
int fcti_faces_finish(fcti_faces *b, fct_mesh *m);
void fcti_faces_free(fcti_faces *b);

#endif
