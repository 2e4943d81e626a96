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

#endif
