/* he_internal.h - pieces shared by engine/he_check.c and engine/he_orient.c
 * only (private to engine/). */
#ifndef FACET_HALFEDGE_INTERNAL_H
#define FACET_HALFEDGE_INTERNAL_H

#include "facet_engine.h"

/*
 * Orientation classes: triangles joined across twinned edges (same
 * orientation) and misoriented pairs (one of the two must flip), by a
 * union-find that keeps each triangle's parity to its root.  On return
 * root[t] is the smallest triangle of t's class, parity[t] is 1 when t must
 * flip to agree with root[t], and bad[r] (for roots r) is 1 when the class
 * cannot be oriented consistently.  All arrays have n_triangles entries;
 * `bad` must be zeroed by the caller.  O(n alpha(n)).
 */
void fcti_orientation_classes(uint32_t *root, uint8_t *parity, uint8_t *bad, const fct_mesh *m,
                              const fct_halfedge *he);

#endif
