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
 * Growth marked the boundary half-edges (he_border), listed them in BFS
 * order (he_marks, grouped by region) and counted them (sizes loop_verts
 * exactly); here the loops are walked from that list, so loops are grouped
 * by region and the output is deterministic. */
#include "poly_internal.h"

#include <string.h>

#define BIT(set, h) (((set)[(h) >> 6] >> ((h) & 63)) & 1u)

int fcti_find_boundaries(fct_polygonization *p)
{
    const uint32_t *twins = fct_halfedge_twins(p->he);
    const uint64_t *border = p->he_border;
    const uint32_t *tris = p->mesh->triangles;
    const size_t n_he = 3 * (size_t)p->n_triangles;
    int rc = FCT_OK;
    uint64_t *seen = NULL;

    const size_t nb = p->polygon_space;
    p->loop_verts = fcti_malloc_array(nb, sizeof(uint32_t));
    p->region_loops = fcti_malloc_array((size_t)p->n_regions + 1, sizeof(uint32_t));
    seen = fcti_calloc_array((n_he + 63) / 64, sizeof(uint64_t));
    size_t cap = (size_t)p->n_regions + 16;
    p->loop_offsets = fcti_malloc_array(cap + 1, sizeof(uint32_t));
    if (!p->loop_verts || !p->region_loops || !seen || !p->loop_offsets) {
        rc = FCT_ERR_NOMEM;
        goto done;
    }

    size_t pos = 0, nl = 0;
    uint32_t r = 0; /* regions before r have their region_loops entry */
    for (size_t i = 0; i < nb; i++) {
        uint32_t h0 = p->he_marks[i];
        if (BIT(seen, h0)) continue;
        uint32_t rr = p->tri_region[fct_he_face(h0)];
        /* The regions from r to rr - 1 have no loop (closed pieces). */
        while (r <= rr && r < p->n_regions) p->region_loops[r++] = (uint32_t)nl;
        if (nl == cap) {
            cap *= 2;
            uint32_t *a = realloc(p->loop_offsets, (cap + 1) * sizeof *a);
            if (!a) {
                rc = fct_error_set(FCT_ERR_NOMEM, "out of memory growing loops");
                goto done;
            }
            p->loop_offsets = a;
        }
        p->loop_offsets[nl++] = (uint32_t)pos;
        uint32_t h = h0;
        do {
            if (pos >= nb || BIT(seen, h)) {
                rc = fct_error_set(FCT_ERR_INVALID, "boundary walk of region %u: inconsistent twins",
                                   rr);
                goto done;
            }
            seen[h >> 6] |= (uint64_t)1 << (h & 63);
            p->loop_verts[pos++] = tris[h];
            /* Rotate around the end vertex inside the region's wedge. */
            uint32_t g = fct_he_next(h);
            size_t steps = 0;
            while (!BIT(border, g)) { /* interior: twin exists, same region */
                g = fct_he_next(twins[g]);
                if (++steps > n_he) {
                    rc = fct_error_set(FCT_ERR_INVALID,
                                       "boundary walk of region %u: twins do not close a fan", rr);
                    goto done;
                }
            }
            h = g;
        } while (h != h0);
    }
    while (r < p->n_regions) p->region_loops[r++] = (uint32_t)nl;
    p->region_loops[p->n_regions] = (uint32_t)nl;
    p->loop_offsets[nl] = (uint32_t)pos;
    p->n_loops = (uint32_t)nl;
    {
        uint32_t *a = realloc(p->loop_offsets, (nl + 1) * sizeof *a);
        if (a) p->loop_offsets = a;
    }
done:
    free(seen);
    return rc;
}
