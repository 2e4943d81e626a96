/* engine_internal.h - helpers shared by the engine's source files only.
 * Not installed, not included outside engine/. */
#ifndef FACET_ENGINE_INTERNAL_H
#define FACET_ENGINE_INTERNAL_H

#include "facet_engine.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

/* Allocate a mesh with room for n_vertices positions.  The face arrays are
 * left NULL; the caller fills them (or calls fcti_mesh_set_faces). */
int fcti_mesh_alloc(fct_mesh **out, uint32_t n_vertices);

/* Install faces into m (which owns no faces yet), copying `indices`
 * (3 * n_faces entries when face_sizes is NULL, else sum(face_sizes)),
 * checking every index against m->n_vertices, and triangulating polygons.
 * `colors` (4 * n_faces) may be NULL.  `name` prefixes error messages. */
int fcti_mesh_set_faces(fct_mesh *m, uint32_t n_faces, const uint32_t *face_sizes,
                        const uint32_t *indices, const uint8_t *colors, const char *name);

/* Like fcti_mesh_set_faces but takes ownership of `face_sizes`, `indices`
 * and `colors` (all malloc'ed; freed here on success and on failure), so a
 * reader's arrays become the mesh's without a copy: an all-triangle index
 * array becomes m->triangles.  `name` may be NULL (messages then start with
 * "face N: ..."). */
int fcti_mesh_take_faces(fct_mesh *m, uint32_t n_faces, uint32_t *face_sizes,
                         uint32_t *indices, uint8_t *colors, const char *name);

/* Like fcti_mesh_take_faces but without splitting polygons into triangles:
 * the mesh gets the faces and n_triangles 0 (unless every face is a
 * triangle), for the writers only (FCT_POLYMESH_NGONS).  Takes ownership of
 * the three arrays. */
int fcti_mesh_take_ngons(fct_mesh *m, uint32_t n_faces, uint32_t *face_sizes,
                         uint32_t *indices, uint8_t *colors);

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

/* Growing face lists for the readers (engine/mesh_io.c): sizes stay NULL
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

/* Is x a coordinate facetdb computes with (finite, |x| <= FCT_COORD_MAX;
 * false for NaN)? */
static inline int fcti_coord_ok(double x)
{
    return fabs(x) <= FCT_COORD_MAX;
}
/* What is wrong with a coordinate that is not: "coordinate is not finite"
 * or "coordinate 1e+300 is beyond +-1e+50", into buf (returned). */
const char *fcti_coord_problem(double x, char *buf, size_t size);
/* The extent half of fct_mesh_check_range, for the readers, which have
 * checked each coordinate as they parsed it (one pass of min / max: 0.5 ms
 * for 500k vertices). */
int fcti_check_extent(const double *positions, uint32_t n);

/* |v| without overflow or underflow in the squares.  Cross products of
 * coordinates beyond about 1e77 have squares beyond DBL_MAX, so a triangle
 * there would get an infinite area (and count as degenerate) though its
 * area is representable.  The plain formula when the sum of squares is a
 * normal number (the same bits as always), a rescaled one otherwise (rare:
 * zero vectors, huge or tiny ones, NaN). */
double fcti_norm3_scaled(const double v[3]);
static inline double fcti_norm3(const double v[3])
{
    double s = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if (s <= DBL_MAX && s >= DBL_MIN) return sqrt(s);
    return fcti_norm3_scaled(v);
}

/*
 * Polygons with holes in 2D (engine/earclip.c), shared by the triangulation
 * of input polygon faces and by the polygonization's output.
 *
 * pts: 2 * n points (x, y); loop l is points loop_offsets[l] ..
 * loop_offsets[l+1]); loop 0 is the outer boundary, the others holes; any
 * orientation.  Points may repeat (pinched boundaries).
 */

/* Join the holes to the outer loop by bridge edges into one ring of point
 * indices written to ring[0 .. n + 2 (n_loops - 1)) and return its length
 * (negative status on failure).  The ring runs counter-clockwise.  Cost:
 * O(n h) for few holes; from 64 holes on a cell index, near O(n) when the
 * holes are spread out. */
int fcti_bridge_holes(uint32_t *ring, const double *pts, const uint32_t *loop_offsets,
                      uint32_t n_loops);

/* The same for loops whose orientation is already known (the
 * polygonization's: outer loop counter-clockwise, holes clockwise, from the
 * half-edges) when `oriented` is non-zero: no loop is reversed, whatever its
 * area, so the ring keeps the mesh's orientation even where vertex placement
 * has folded a polygon over. */
int fcti_bridge_holes_oriented(uint32_t *ring, const double *pts, const uint32_t *loop_offsets,
                               uint32_t n_loops, int oriented);

/* From how many holes fcti_bridge_holes uses its cell-indexed search (64 by
 * default, 0 restores it); for tests, which compare it with the plain one.
 * Not thread-safe: set it before any bridging. */
void fcti_bridge_index_threshold(uint32_t holes);

/* From which ring length fcti_earclip finds blocking vertices through a cell
 * grid instead of z order (4096 by default, 0 restores it; at least 16
 * takes effect); for tests, which compare the two.  Not thread-safe. */
void fcti_earclip_grid_threshold(uint32_t ring_len);

/* Ear-clip the polygon with holes into triangles (point indices, counter-
 * clockwise) written to tri[0 .. 3 * (n + 2 (n_loops - 1) - 2)); returns
 * the number of triangles.  Never fails on degenerate input (collinear,
 * repeated or self-touching points): it falls back to clipping the least bad
 * ear, so it always terminates with ring length - 2 triangles. */
int fcti_earclip(uint32_t *tri, const double *pts, const uint32_t *loop_offsets, uint32_t n_loops);

/* What the polygonization's re-triangulation adds to fcti_earclip. */
typedef struct fcti_clip_opts {
    int oriented; /* as fcti_bridge_holes_oriented */
    /* Non-zero when the diagonal between points a and b would repeat an edge
     * the rest of the mesh already has; an ear adding it is taken only when
     * no other ear is left (an edge shared by four triangles is not
     * manifold).  May be NULL. */
    int (*avoid)(void *ctx, uint32_t a, uint32_t b);
    /* Told of every edge a-b the triangulation has although avoid flags it:
     * a diagonal no other ear could replace, or a hole's bridge (bridges
     * are placed by visibility alone).  May be NULL. */
    void (*repeated)(void *ctx, uint32_t a, uint32_t b);
    /* Told of every bridge and every diagonal a-b as it is taken (so that
     * avoid knows the polygon's own: a bridged ring holds the bridge ends
     * twice).  May be NULL. */
    void (*took)(void *ctx, uint32_t a, uint32_t b);
    void *ctx;
} fcti_clip_opts;

/* fcti_earclip with `o` (NULL: fcti_earclip itself). */
int fcti_earclip_opts(uint32_t *tri, const double *pts, const uint32_t *loop_offsets,
                      uint32_t n_loops, const fcti_clip_opts *o);

#endif
