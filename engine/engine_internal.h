/* engine_internal.h - helpers shared by the engine's source files only.
 * Not installed, not included outside engine/. */
#ifndef FACET_ENGINE_INTERNAL_H
#define FACET_ENGINE_INTERNAL_H

#include "facet_engine.h"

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

/* Checked allocation helpers: n * size with overflow check; NULL on failure
 * (and the per-thread error set). */
void *fcti_malloc_array(size_t n, size_t size);
void *fcti_calloc_array(size_t n, size_t size);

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
 * (negative status on failure).  The ring runs counter-clockwise. */
int fcti_bridge_holes(uint32_t *ring, const double *pts, const uint32_t *loop_offsets,
                      uint32_t n_loops);

/* Ear-clip the polygon with holes into triangles (point indices, counter-
 * clockwise) written to tri[0 .. 3 * (n + 2 (n_loops - 1) - 2)); returns
 * the number of triangles.  Never fails on degenerate input (collinear,
 * repeated or self-touching points): it falls back to clipping the least bad
 * ear, so it always terminates with ring length - 2 triangles. */
int fcti_earclip(uint32_t *tri, const double *pts, const uint32_t *loop_offsets, uint32_t n_loops);

#endif
