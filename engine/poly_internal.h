/* poly_internal.h - the polygonization object and its phases, private to
 * engine/ (poly.c, poly_normals.c, poly_grow.c, poly_boundary.c,
 * poly_plane.c, poly_place.c, poly_report.c, poly_mesh.c).
 *
 * Everything is a flat array sized once from the mesh; no phase allocates per
 * face, none recurses, none uses globals.  See docs/polygonization.md. */
#ifndef FACET_POLY_INTERNAL_H
#define FACET_POLY_INTERNAL_H

#include "engine_internal.h"

/* Region ids of triangles still without a region carry this bit; the low bits
 * then hold the last region that tested and rejected the triangle, so each
 * triangle is tested at most once per region without a second array.
 * n_triangles < 2^31 (the mesh caps 3 n at UINT32_MAX), so real ids never
 * have the bit. */
#define FCTI_UNASSIGNED 0x80000000u

struct fct_polygonization {
    const fct_mesh *mesh;
    const fct_halfedge *he;
    fct_poly_opts opts;
    uint32_t n_triangles;
    int input_closed; /* every half-edge has a twin */
    double dist_abs;  /* distance bound used by growth (0 = none) */
    uint32_t n_regions;
    uint32_t n_loops;
    uint32_t polygon_space; /* P_s */
    uint32_t n_vout;

    /* per triangle */
    uint32_t *tri_region;  /* n_triangles */
    uint32_t *region_tris; /* n_triangles: triangles grouped by region, BFS order */
    uint64_t *he_border;   /* bit per half-edge: on its region's boundary (growth to boundary) */
    double area_in, volume_in; /* of the input triangles, summed during growth */

    /* per region */
    uint32_t *region_tri_offsets; /* n_regions + 1 into region_tris */
    uint32_t *region_base;        /* n_regions */
    uint32_t *region_size;        /* n_regions */
    uint32_t *region_loops;       /* n_regions + 1 */
    double *plane;                /* 4 n_regions */
    double *area;                 /* n_regions */
    double *normal;               /* 3 n_regions */
    double *centroid;             /* 3 n_regions */
    double *poly_area;            /* n_regions: |vector area| of the output polygon */
    double *poly_vecarea;         /* 3 n_regions: vector area of the output polygon */
    double *poly_center;          /* 3 n_regions: mean of the output loop vertices */

    /* loops */
    uint32_t *loop_offsets; /* n_loops + 1 */
    uint32_t *loop_verts;   /* polygon_space: input vertex ids until placement, then output ids */

    /* output vertices */
    double *vertices;        /* 3 n_vout */
    uint32_t *vertex_source; /* n_vout */

    double t_grow, t_boundary, t_fit, t_place;
};

/* Cross product (q - p) x (r - p) of triangle t into c (no length: growth's
 * angle test avoids the square root). */
static inline void fcti_tri_cross_raw(double c[3], const fct_mesh *m, uint32_t t)
{
    const uint32_t *v = m->triangles + 3 * (size_t)t;
    const double *p = m->positions + 3 * (size_t)v[0];
    const double *q = m->positions + 3 * (size_t)v[1];
    const double *r = m->positions + 3 * (size_t)v[2];
    double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    double w[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    c[0] = u[1] * w[2] - u[2] * w[1];
    c[1] = u[2] * w[0] - u[0] * w[2];
    c[2] = u[0] * w[1] - u[1] * w[0];
}

/* Unit face normals of m's triangles into n (3 per triangle); a triangle of
 * zero (or non-finite) area gets (0,0,0).  Returns the number of degenerate
 * triangles. */
uint32_t fcti_face_normals(double *n, const fct_mesh *m);

/* `iters` rounds of similarity-weighted neighbour averaging of the unit
 * normals n (in place; `tmp` is scratch of the same size). */
void fcti_filter_normals(const fct_mesh *m, const uint32_t *twins, double *n, double *tmp,
                         int iters);

/* Phase 1 (and 2, see below): fill tri_region, region_tris,
 * region_tri_offsets, region_base, region_size, region_loops, area, normal,
 * centroid, n_regions, the loops, t_boundary, the he_border bits (zeroed
 * by the caller), polygon_space, input_closed, area_in and volume_in.  `cmp`
 * are the filtered normals compared by the angle rule, or NULL to use each
 * triangle's own normal computed on the fly.  tri_region and region_tris
 * are sized n_triangles by the caller; region arrays grow by doubling and
 * are shrunk afterwards. */
int fcti_grow_regions(fct_polygonization *p, const double *cmp);

/* Phase 2: the boundary loops of every region (loop_offsets, loop_verts as
 * input vertex ids, region_loops, n_loops), walked by growth in batches of
 * finished regions while their half-edges are in cache (engine/poly_boundary.c).
 * begin allocates (FCT_ERR_NOMEM on failure; end or the polygonization's
 * destructor frees), walk_loops walks the loops through the boundary
 * half-edges `marks` (BFS order, regions complete and in order), end
 * closes the arrays once p->n_regions is final. */
typedef struct fcti_walk {
    uint64_t *seen; /* bit per half-edge: already in a loop */
    size_t pos, nl; /* loop vertices and loops so far */
    size_t cap_verts, cap_loops;
    uint32_t next_region; /* regions before it have their region_loops entry */
} fcti_walk;
int fcti_walk_begin(fct_polygonization *p, fcti_walk *w);
int fcti_walk_loops(fct_polygonization *p, fcti_walk *w, const uint32_t *marks, size_t n);
void fcti_walk_end(fct_polygonization *p, fcti_walk *w);

/* Phase 3: one total-least-squares plane per region; also puts each region's
 * outer loop (largest projected area) first. */
int fcti_fit_planes(fct_polygonization *p);

/* Phase 4: output vertices (renumbering loop_verts), placed by opts.place;
 * also the output polygons' vector areas. */
int fcti_place_vertices(fct_polygonization *p);

/* Vector area (half the sum of p_i x p_{i+1}) of the closed loop of `n`
 * points given by vertex ids `ids` into `pos` (3 doubles per vertex) into
 * va, computed relative to `origin` for accuracy.  When `sum` is not NULL
 * the points' coordinates are also added to it, in loop order, so a caller
 * wanting their mean reads them once.  Inline because placement calls it
 * once per loop, most loops being one triangle's: out of line, the call
 * and the per-point test of `sum` would cost more than the loop. */
static inline void fcti_loop_vector_area(double va[3], double *sum, const double *pos,
                                         const uint32_t *ids, uint32_t n, const double origin[3])
{
    va[0] = va[1] = va[2] = 0.0;
    if (n < 3) {
        for (uint32_t i = 0; sum && i < n; i++)
            for (int k = 0; k < 3; k++) sum[k] += pos[3 * (size_t)ids[i] + k];
        return;
    }
    const double *q = pos + 3 * (size_t)ids[n - 1];
    double b[3] = {q[0] - origin[0], q[1] - origin[1], q[2] - origin[2]};
    for (uint32_t i = 0; i < n; i++) {
        const double *x = pos + 3 * (size_t)ids[i];
        if (sum) sum[0] += x[0], sum[1] += x[1], sum[2] += x[2];
        double c[3] = {x[0] - origin[0], x[1] - origin[1], x[2] - origin[2]};
        va[0] += b[1] * c[2] - b[2] * c[1];
        va[1] += b[2] * c[0] - b[0] * c[2];
        va[2] += b[0] * c[1] - b[1] * c[0];
        b[0] = c[0];
        b[1] = c[1];
        b[2] = c[2];
    }
    va[0] *= 0.5;
    va[1] *= 0.5;
    va[2] *= 0.5;
}

/* Orthonormal u, v with u x v = n (n unit). */
void fcti_plane_basis(double u[3], double v[3], const double n[3]);

#endif
