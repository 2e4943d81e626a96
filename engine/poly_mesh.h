/* poly_mesh.h - shared by the two halves of fct_poly_to_mesh (private to
 * engine/): poly_mesh.c builds the faces, poly_mesh_edges.c keeps the
 * re-triangulation from repeating an edge and repairs what it could not
 * avoid. */
#ifndef FACET_POLY_MESH_H
#define FACET_POLY_MESH_H

#include "geom_internal.h"
#include "poly_internal.h"

/* The undirected edges of the re-triangulation so far (every polygon's loop
 * edges, then each clipped polygon's diagonals), for fcti_clip_opts.avoid:
 * two polygons that share two vertices on a nearly straight common run would
 * otherwise both cut the run off with the same diagonal, an edge of four
 * triangles.  Each edge is listed at both its vertices (chains of nodes in
 * one growing pool); each vertex keeps its degree and a 64-bit filter of
 * its neighbours, which answers most lookups alone, and a lookup walks the
 * chain of the end with fewer edges (ear clipping makes fans of hundreds
 * of edges around some vertices).  The clipper's lookups follow a
 * polygon's ring, whose vertices have nearby ids, so they stay in cache;
 * an open-addressing hash of all edges missed on every ear instead. */
typedef struct fcti_edge_set {
    uint64_t *filter;       /* per vertex */
    uint32_t *head, *deg;   /* per vertex: first node (UINT32_MAX: none), edges */
    uint32_t *other, *next; /* per node: the other end, next node of the chain */
    size_t n, cap;
    int nomem; /* a node could not be added (the caller fails) */
} fcti_edge_set;

typedef struct fcti_avoid_ctx {
    fcti_edge_set *set;
    const uint32_t *ids; /* the clipped polygon's point index -> output vertex */
    uint64_t *rep;       /* keys of the edges the clipper had to repeat */
    size_t n_rep, cap_rep;
    int nomem;
} fcti_avoid_ctx;

/* Triangulate mode: every loop edge of p into es (built here; release with
 * fcti_edge_set_free), as edges the mesh already has, so that a diagonal
 * repeating one is avoided where an ear allows.  n_faces sizes the set. */
int fcti_loop_edges(fcti_edge_set *es, const fct_polygonization *p, size_t n_faces);
void fcti_edge_set_free(fcti_edge_set *s);

/* Ear-clipping options that avoid ac's set of edges and note the ring's
 * own diagonals and bridges (ac->ids maps the ring's points to output
 * vertices and is set before each polygon). */
fcti_clip_opts fcti_avoid_opts(fcti_avoid_ctx *ac);

/* Triangulate mode, after every polygon: flip the diagonals that repeat an
 * edge of the mesh where a neighbour allows, then drop folded pairs (a
 * folded pair repeats its diagonal too, so only then).  idx, col (may be
 * NULL) and region_of hold *nf triangles; *nf receives the count kept.
 * Returns 0 or FCT_ERR_NOMEM. */
int fcti_fix_repeats(size_t *nf, uint32_t *idx, uint8_t *col, const uint32_t *region_of,
                     const fct_polygonization *p, fcti_edge_set *es, const fcti_avoid_ctx *ac);

#endif
