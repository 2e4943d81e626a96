/* Phase 2 of the polygonization: the boundary loops of every region.
 *
 * A half-edge is on its region's boundary when it has no twin (mesh border,
 * non-manifold or misoriented edge) or its twin lies in another region.  The
 * loop through a boundary half-edge h continues at the boundary half-edge
 * that leaves h's end vertex v inside the same wedge of region faces: start
 * at next(h) and, while its twin is in the region, step to next(twin).  This
 * map is a bijection on the region's boundary half-edges, so every boundary
 * half-edge lies in exactly one loop and P_s equals their number.
 *
 * Pinches: where a region touches itself at a vertex, the walk keeps to the
 * wedge it is in, so each loop is weakly simple; a loop may then visit the
 * vertex twice (a hole touching the outer boundary at a vertex becomes part
 * of the outer loop), and two wedges meeting only at a vertex give separate
 * loops.  A region with no boundary half-edge (a closed piece) has no loop.
 *
 * Growth marks the boundary half-edges (he_border) and lists them in BFS
 * order, grouped by region; it hands the list over in batches of a few
 * thousand triangles' worth of regions, so the twins and marks the walk
 * reads are still in cache (walking after all of growth missed the cache at
 * almost every step of a large mesh).  Loops come out grouped by region in
 * region order, so the output is deterministic. */
#include "poly_internal.h"

#include <string.h>

#define BIT(set, h) (((set)[(h) >> 6] >> ((h)&63)) & 1u)

int fcti_walk_begin(fct_polygonization *p, fcti_walk *w)
{
    memset(w, 0, sizeof *w);
    const size_t n_he = 3 * (size_t)p->n_triangles;
    w->seen = fct_calloc_array((n_he + 63) / 64, sizeof(uint64_t));
    w->cap_loops = 1024;
    p->loop_offsets = fct_malloc_array(w->cap_loops + 1, sizeof(uint32_t));
    w->cap_verts = 4096;
    p->loop_verts = fct_malloc_array(w->cap_verts, sizeof(uint32_t));
    if (!w->seen || !p->loop_offsets || !p->loop_verts) return FCT_ERR_NOMEM;
    return FCT_OK;
}

int fcti_walk_loops(fct_polygonization *p, fcti_walk *w, const uint32_t *marks, size_t n)
{
    const uint32_t *twins = fct_halfedge_twins(p->he);
    const uint64_t *border = p->he_border;
    const uint32_t *tris = p->mesh->triangles;
    const size_t n_he = 3 * (size_t)p->n_triangles;
    uint64_t *seen = w->seen;
    /* One loop vertex per boundary half-edge: the batch fits once there is
     * room for all of its marks. */
    if (w->pos + n > w->cap_verts) {
        size_t cap = 2 * w->cap_verts;
        while (cap < w->pos + n) cap *= 2;
        uint32_t *a = fct_realloc_array(p->loop_verts, cap, sizeof *a);
        if (!a) return FCT_ERR_NOMEM;
        p->loop_verts = a;
        w->cap_verts = cap;
    }
    const size_t end = w->pos + n;
    for (size_t i = 0; i < n; i++) {
        uint32_t h0 = marks[i];
        if (BIT(seen, h0)) continue;
        uint32_t rr = p->tri_region[fct_halfedge_face(h0)];
        /* The regions from next_region to rr - 1 have no loop (closed pieces). */
        while (w->next_region <= rr) p->region_loops[w->next_region++] = (uint32_t)w->nl;
        if (w->nl == w->cap_loops) {
            size_t cap = 2 * w->cap_loops;
            uint32_t *a = fct_realloc_array(p->loop_offsets, cap + 1, sizeof *a);
            if (!a) return FCT_ERR_NOMEM;
            p->loop_offsets = a;
            w->cap_loops = cap;
        }
        p->loop_offsets[w->nl++] = (uint32_t)w->pos;
        /* A triangle whose three half-edges are all boundary marks (listed
         * together: growth marks a dequeued triangle's edges in order) is a
         * one-triangle region, the commonest region on finely curved
         * meshes, and its loop is its corners in order: the walk below
         * would step h0, h0 + 1, h0 + 2 with no rotation.  Their seen bits
         * can stay clear: the marks are skipped here, and no other loop
         * walk enters another region's half-edges. */
        if (h0 % 3u == 0 && i + 2 < n && marks[i + 1] == h0 + 1 && marks[i + 2] == h0 + 2) {
            if (w->pos + 3 > end)
                return fct_error_set(FCT_ERR_INVALID,
                                     "boundary walk of region %u: inconsistent twins", rr);
            uint32_t *lv = p->loop_verts + w->pos;
            lv[0] = tris[h0], lv[1] = tris[h0 + 1], lv[2] = tris[h0 + 2];
            w->pos += 3;
            i += 2;
            continue;
        }
        uint32_t h = h0;
        do {
            if (w->pos >= end || BIT(seen, h))
                return fct_error_set(FCT_ERR_INVALID,
                                     "boundary walk of region %u: inconsistent twins", rr);
            seen[h >> 6] |= (uint64_t)1 << (h & 63);
            p->loop_verts[w->pos++] = tris[h];
            /* Rotate around the end vertex inside the region's wedge. */
            uint32_t g = fct_halfedge_next(h);
            size_t steps = 0;
            while (!BIT(border, g)) { /* interior: twin exists, same region */
                g = fct_halfedge_next(twins[g]);
                if (++steps > n_he)
                    return fct_error_set(FCT_ERR_INVALID,
                                         "boundary walk of region %u: twins do not close a fan",
                                         rr);
            }
            h = g;
        } while (h != h0);
    }
    return FCT_OK;
}

void fcti_walk_end(fct_polygonization *p, fcti_walk *w)
{
    while (w->next_region < p->n_regions) p->region_loops[w->next_region++] = (uint32_t)w->nl;
    p->region_loops[p->n_regions] = (uint32_t)w->nl;
    p->loop_offsets[w->nl] = (uint32_t)w->pos;
    p->n_loops = (uint32_t)w->nl;
    /* Trim the slack (keep the old blocks if that fails). */
    uint32_t *a = realloc(p->loop_offsets, (w->nl + 1) * sizeof *a);
    if (a) p->loop_offsets = a;
    a = realloc(p->loop_verts, (w->pos ? w->pos : 1) * sizeof *a);
    if (a) p->loop_verts = a;
    free(w->seen);
    w->seen = NULL;
}
