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
int fcti_mesh_take_faces(fct_mesh *m, uint32_t n_faces, uint32_t *face_sizes, uint32_t *indices,
                         uint8_t *colors, const char *name);

/* Like fcti_mesh_take_faces but without splitting polygons into triangles:
 * the mesh gets the faces and n_triangles 0 (unless every face is a
 * triangle), for the writers only (FCT_POLYMESH_NGONS).  Takes ownership of
 * the three arrays. */
int fcti_mesh_take_ngons(fct_mesh *m, uint32_t n_faces, uint32_t *face_sizes, uint32_t *indices,
                         uint8_t *colors);

/* Is x a coordinate facetdb computes with (finite, |x| <= FCT_COORD_MAX;
 * false for NaN)? */
static inline int fcti_coord_ok(double x) { return fabs(x) <= FCT_COORD_MAX; }
/* What is wrong with a coordinate that is not: "coordinate is not finite"
 * or "coordinate 1e+300 is beyond +-1e+50", into buf (returned). */
const char *fcti_coord_problem(char *buf, size_t size, double x);
/* The extent half of fct_mesh_check_range, for the readers, which have
 * checked each coordinate as they parsed it (one pass of min / max). */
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

#endif
