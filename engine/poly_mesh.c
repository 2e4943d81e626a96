/* The polygonization as a mesh for the writers (fct_poly_to_mesh).
 *
 * Each polygon's loops are projected on its region's plane (orthonormal
 * u, v with u x v = n, about the region centroid) and handed to the 2D
 * helpers of engine/earclip.c:
 *  - FCT_POLYMESH_BRIDGE: holes joined to the outer loop by bridge edges into
 *    one ring, written as one n-gon face (so viewers without hole support
 *    show the polygon with its holes); the ring runs counter-clockwise seen
 *    from the plane normal.
 *  - FCT_POLYMESH_TRIANGULATE: ear clipping of the polygon with holes, from
 *    its boundary vertices only: a simplified triangle mesh.
 * Regions without loops (closed pieces) give no face.  Colours: polygon k
 * gets hue frac(k * 0.618...) (golden ratio), saturation 0.65, value 0.95:
 * deterministic, and neighbours in region order differ strongly. */
#include "poly_internal.h"

#include <math.h>
#include <string.h>

static void polygon_color(uint32_t k, uint8_t rgba[4])
{
    double h = fmod((double)k * 0.6180339887498949, 1.0) * 6.0, s = 0.65, v = 0.95;
    int i = (int)h;
    double f = h - i, pp = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    double r, g, b;
    switch (i % 6) {
    case 0: r = v, g = t, b = pp; break;
    case 1: r = q, g = v, b = pp; break;
    case 2: r = pp, g = v, b = t; break;
    case 3: r = pp, g = q, b = v; break;
    case 4: r = t, g = pp, b = v; break;
    default: r = v, g = pp, b = q; break;
    }
    rgba[0] = (uint8_t)lrint(r * 255);
    rgba[1] = (uint8_t)lrint(g * 255);
    rgba[2] = (uint8_t)lrint(b * 255);
    rgba[3] = 255;
}

/* Polygons are ear-clipped independently, so two polygons sharing a nearly
 * straight boundary run a-b-c can both clip the ear at b: triangles (a,b,c)
 * and (c,b,a) of different polygons, which would make a-c non-manifold.  The
 * pair covers no area together (opposite orientations: their vector areas
 * and volumes cancel), so both are removed; the rest of the two polygons
 * then meet along a-c and the surface stays closed.  Hash on the sorted
 * vertex triple, O(triangles).  Compacts idx/col in place; returns the new
 * triangle count (or a negative status). */
static int64_t drop_folded_pairs(uint32_t *idx, uint8_t *col, const uint32_t *poly_of, size_t nt)
{
    size_t cap = 16;
    while (cap < 2 * nt) cap *= 2;
    uint32_t *slot = fcti_malloc_array(cap, sizeof(uint32_t));
    uint8_t *drop = fcti_calloc_array(nt ? nt : 1, 1);
    if (!slot || !drop) {
        free(slot);
        free(drop);
        return FCT_ERR_NOMEM;
    }
    for (size_t i = 0; i < cap; i++) slot[i] = FCT_NONE;
    for (size_t t = 0; t < nt; t++) {
        uint32_t a = idx[3 * t], b = idx[3 * t + 1], c = idx[3 * t + 2];
        uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
        uint32_t mid = c < lo ? lo : c > hi ? hi : c;
        lo = c < lo ? c : lo;
        hi = c > hi ? c : hi;
        uint64_t h = ((uint64_t)lo * 0x9E3779B97F4A7C15ull) ^ ((uint64_t)mid * 0xC2B2AE3D27D4EB4Full) ^
                     ((uint64_t)hi * 0x165667B19E3779F9ull);
        h ^= h >> 29;
        for (size_t k = (size_t)h & (cap - 1);; k = (k + 1) & (cap - 1)) {
            uint32_t u = slot[k];
            if (u == FCT_NONE) {
                slot[k] = (uint32_t)t;
                break;
            }
            if (u == FCT_NONE - 1) continue; /* tombstone */
            const uint32_t *q = idx + 3 * (size_t)u;
            int same_set = (q[0] == lo || q[1] == lo || q[2] == lo) &&
                           (q[0] == mid || q[1] == mid || q[2] == mid) &&
                           (q[0] == hi || q[1] == hi || q[2] == hi);
            if (!same_set) continue;
            /* Opposite orientation: (a,b,c) is (q1,q0,..) rotated. */
            int opposite = (q[0] == b && q[1] == a) || (q[1] == b && q[2] == a) ||
                           (q[2] == b && q[0] == a);
            if (opposite && !drop[u] && poly_of[u] != poly_of[t]) {
                drop[u] = drop[t] = 1;
                slot[k] = FCT_NONE - 1; /* tombstone: keeps later probes going */
            }
            if (drop[t]) break;
        }
    }
    size_t k = 0;
    for (size_t t = 0; t < nt; t++) {
        if (drop[t]) continue;
        if (k != t) {
            memmove(idx + 3 * k, idx + 3 * t, 3 * sizeof(uint32_t));
            if (col) memcpy(col + 4 * k, col + 4 * t, 4);
        }
        k++;
    }
    free(slot);
    free(drop);
    return (int64_t)k;
}

int fct_poly_to_mesh(fct_mesh **out, const fct_polygonization *p, int mode, int colors)
{
    if (!out) return fct_error_set(FCT_ERR_INVALID, "poly to mesh: no output pointer");
    *out = NULL;
    if (!p) return fct_error_set(FCT_ERR_INVALID, "poly to mesh: no polygonization");
    if (mode != FCT_POLYMESH_BRIDGE && mode != FCT_POLYMESH_TRIANGULATE &&
        mode != FCT_POLYMESH_NGONS)
        return fct_error_set(FCT_ERR_INVALID, "poly to mesh: unknown mode %d", mode);
    const int tri_mode = mode == FCT_POLYMESH_TRIANGULATE;
    int rc = FCT_OK;
    size_t n_faces = 0, n_idx = 0, max_ring = 0, max_loops = 0;
    for (uint32_t r = 0; r < p->n_regions; r++) {
        uint32_t l0 = p->region_loops[r], l1 = p->region_loops[r + 1];
        if (l1 == l0) continue;
        size_t n = p->loop_offsets[l1] - p->loop_offsets[l0];
        size_t ring = n + 2 * (size_t)(l1 - l0 - 1);
        if (ring > max_ring) max_ring = ring;
        if (l1 - l0 > max_loops) max_loops = l1 - l0;
        if (tri_mode) {
            size_t nt = ring >= 3 ? ring - 2 : 0;
            n_faces += nt;
            n_idx += 3 * nt;
        } else {
            n_faces++;
            n_idx += ring;
        }
    }
    if (n_faces > UINT32_MAX || n_idx > UINT32_MAX)
        return fct_error_set(FCT_ERR_LIMIT, "poly to mesh: too many faces");
    double *pts = fcti_malloc_array(max_ring + 1, 2 * sizeof(double));
    uint32_t *buf = fcti_malloc_array(3 * max_ring + 3, sizeof(uint32_t));
    uint32_t *loff = fcti_malloc_array(max_loops + 1, sizeof(uint32_t));
    uint32_t *idx = fcti_malloc_array(n_idx + 1, sizeof(uint32_t));
    uint32_t *sizes = tri_mode ? NULL : fcti_malloc_array(n_faces + 1, sizeof(uint32_t));
    uint8_t *col = colors ? fcti_malloc_array(n_faces + 1, 4) : NULL;
    uint32_t *poly_of = tri_mode ? fcti_malloc_array(n_faces + 1, sizeof(uint32_t)) : NULL;
    if (!pts || !buf || !loff || !idx || (!tri_mode && !sizes) || (colors && !col) ||
        (tri_mode && !poly_of)) {
        rc = FCT_ERR_NOMEM;
        goto done;
    }
    size_t f = 0, k = 0;
    uint32_t poly = 0;
    for (uint32_t r = 0; r < p->n_regions; r++) {
        uint32_t l0 = p->region_loops[r], l1 = p->region_loops[r + 1];
        if (l1 == l0) continue;
        uint32_t a = p->loop_offsets[l0], b = p->loop_offsets[l1];
        const double *pl = p->plane + 4 * (size_t)r, *c = p->centroid + 3 * (size_t)r;
        double u[3], v[3];
        fcti_plane_basis(pl, u, v);
        for (uint32_t i = a; i < b; i++) {
            const double *x = p->vertices + 3 * (size_t)p->loop_verts[i];
            double d[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]};
            pts[2 * (size_t)(i - a)] = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
            pts[2 * (size_t)(i - a) + 1] = d[0] * v[0] + d[1] * v[1] + d[2] * v[2];
        }
        /* The loops' orientation comes from the half-edges (outer loop
         * counter-clockwise about the normal, holes clockwise) and is kept:
         * placement can fold a small polygon over, so that its outer loop
         * runs clockwise on its own plane; reversing it there (as the 2D
         * helpers do for loops of unknown orientation) would turn the
         * polygon against its neighbours.  Mirroring the projection instead
         * gives the 2D helpers the counter-clockwise outer loop they need. */
        double area2 = 0;
        for (uint32_t i = 0, n0 = p->loop_offsets[l0 + 1] - a; i < n0; i++) {
            const double *q0 = pts + 2 * (size_t)i, *q1 = pts + 2 * (size_t)((i + 1) % n0);
            area2 += q0[0] * q1[1] - q1[0] * q0[1];
        }
        if (area2 < 0)
            for (uint32_t i = 0; i < b - a; i++) pts[2 * (size_t)i + 1] = -pts[2 * (size_t)i + 1];
        for (uint32_t l = l0; l <= l1; l++) loff[l - l0] = p->loop_offsets[l] - a;
        uint8_t rgba[4];
        if (colors) polygon_color(poly, rgba);
        poly++;
        if (tri_mode) {
            const fcti_clip_opts co = {1};
            int nt = fcti_earclip_opts(buf, pts, loff, l1 - l0, &co);
            if (nt < 0) {
                rc = nt;
                goto done;
            }
            for (int t = 0; t < nt; t++) {
                for (int j = 0; j < 3; j++) idx[k++] = p->loop_verts[a + buf[3 * t + j]];
                if (colors) memcpy(col + 4 * f, rgba, 4);
                poly_of[f] = poly;
                f++;
            }
        } else {
            int len = fcti_bridge_holes_oriented(buf, pts, loff, l1 - l0, 1);
            if (len < 0) {
                rc = len;
                goto done;
            }
            for (int j = 0; j < len; j++) idx[k++] = p->loop_verts[a + buf[j]];
            sizes[f] = (uint32_t)len;
            if (colors) memcpy(col + 4 * f, rgba, 4);
            f++;
        }
    }
    if (tri_mode) {
        int64_t kept = drop_folded_pairs(idx, col, poly_of, f);
        if (kept < 0) {
            rc = (int)kept;
            goto done;
        }
        f = (size_t)kept;
    }
    if (mode == FCT_POLYMESH_NGONS) {
        fct_mesh *m = NULL;
        if ((rc = fcti_mesh_alloc(&m, p->n_vout))) goto done;
        memcpy(m->positions, p->vertices, (size_t)p->n_vout * 3 * sizeof(double));
        rc = fcti_mesh_take_ngons(m, (uint32_t)f, sizes, idx, col);
        sizes = NULL, idx = NULL, col = NULL; /* taken, also on failure */
        if (rc) fct_mesh_free(m);
        else *out = m;
        goto done;
    }
    rc = fct_mesh_new_copy(out, p->n_vout, p->vertices, (uint32_t)f, sizes, idx, col);
done:
    free(poly_of);
    free(pts);
    free(buf);
    free(loff);
    free(idx);
    free(sizes);
    free(col);
    return rc;
}
