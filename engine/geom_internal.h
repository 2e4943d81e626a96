/* geom_internal.h - the 2D polygon kernels of the engine (private to
 * engine/): bridging a polygon's holes into one ring (geom_bridge.c) and
 * ear clipping that ring into triangles (geom_earclip.c), shared by the
 * triangulation of input polygon faces (mesh_faces.c) and by the
 * polygonization's output (poly_mesh.c); and the small predicates both
 * kernels use. */
#ifndef FACET_GEOM_INTERNAL_H
#define FACET_GEOM_INTERNAL_H

#include "engine_internal.h"

#include <math.h>

/*
 * Polygons with holes in 2D (geom_bridge.c, geom_earclip.c), shared by the triangulation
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

/* ---- shared by the two kernels ------------------------------------------ */

/* Point i of the 2D points `pts` in the function at hand (2 doubles each). */
#define PX(i) pts[2 * (size_t)(i)]
#define PY(i) pts[2 * (size_t)(i) + 1]

/* Twice the signed area of triangle (a, b, c): > 0 for a left turn. */
static inline double fcti_orient(const double *pts, uint32_t a, uint32_t b, uint32_t c)
{
    return (PX(b) - PX(a)) * (PY(c) - PY(a)) - (PY(b) - PY(a)) * (PX(c) - PX(a));
}

static inline double fcti_orient_pt(const double *pts, uint32_t a, uint32_t b, double x, double y)
{
    return (PX(b) - PX(a)) * (y - PY(a)) - (PY(b) - PY(a)) * (x - PX(a));
}

static inline int fcti_same_pos(const double *pts, uint32_t a, uint32_t b)
{
    return PX(a) == PX(b) && PY(a) == PY(b);
}

static inline uint32_t fcti_cell_coord(double v, double v0, double scale, uint32_t n)
{
    double f = (v - v0) * scale;
    if (!(f > 0)) return 0;
    return f < (double)(n - 1) ? (uint32_t)f : n - 1;
}

/* Square cells over [x0, x1] x [y0, y1], about one per point of `count`;
 * the longer side gets at most 4 sqrt(count) of them (a thin box: rows or
 * columns only), so there are never many more cells than points.  scale 0
 * (one cell) when the box has no extent or is not finite. */
static inline void fcti_grid_size(double x0, double x1, double y0, double y1, size_t count,
                                  double *scale, uint32_t *rows, uint32_t *cols)
{
    double w = x1 - x0, hgt = y1 - y0, side = w > hgt ? w : hgt;
    double nmax = 4 * sqrt((double)count) + 1, cell = sqrt(w * hgt / (double)count);
    if (!(cell >= side / nmax)) cell = side / nmax;
    double sc = cell > 0 ? 1.0 / cell : 0;
    if (!(sc < INFINITY)) sc = 0;
    *scale = sc;
    *rows = sc > 0 ? (uint32_t)(hgt * sc) + 1 : 1;
    *cols = sc > 0 ? (uint32_t)(w * sc) + 1 : 1;
}

#endif
