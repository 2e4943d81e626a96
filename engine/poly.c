/* The polygonization object: options, construction (the four phases in
 * order, timed), release and the read-only view.  See poly_internal.h and
 * docs/polygonization.md. */
#include "poly_internal.h"

#include <math.h>
#include <string.h>

void fct_poly_opts_default(fct_poly_opts *o)
{
    memset(o, 0, sizeof *o);
    o->eps = 0.985;
    o->rule = FCT_GROW_BASE;
    o->dist = 0.0;
    o->dist_relative = 0;
    o->place = FCT_PLACE_AVERAGE;
    o->lsq_weight = 0.1;
    o->smooth_normals = 0;
    o->float_bytes = 4;
    o->int_bytes = 2;
}

static int check_opts(const fct_poly_opts *o)
{
    if (!isfinite(o->eps) || o->eps < -1.0 || o->eps > 1.0)
        return fct_error_set(FCT_ERR_INVALID, "eps %g is not in [-1, 1]", o->eps);
    if (o->rule != FCT_GROW_BASE && o->rule != FCT_GROW_MEAN)
        return fct_error_set(FCT_ERR_INVALID, "unknown growth rule %d", (int)o->rule);
    if (!isfinite(o->dist) || o->dist < 0)
        return fct_error_set(FCT_ERR_INVALID, "distance bound %g is not a finite number >= 0",
                             o->dist);
    if (o->place != FCT_PLACE_AVERAGE && o->place != FCT_PLACE_LSQ)
        return fct_error_set(FCT_ERR_INVALID, "unknown placement rule %d", (int)o->place);
    if (o->place == FCT_PLACE_LSQ && !(isfinite(o->lsq_weight) && o->lsq_weight > 0))
        return fct_error_set(FCT_ERR_INVALID, "lsq weight %g must be > 0", o->lsq_weight);
    if (o->smooth_normals < 0 || o->smooth_normals > 1000)
        return fct_error_set(FCT_ERR_INVALID, "smoothing iterations %d not in [0, 1000]",
                             o->smooth_normals);
    if (o->float_bytes < 1 || o->float_bytes > 64 || o->int_bytes < 1 || o->int_bytes > 64)
        return fct_error_set(FCT_ERR_INVALID, "byte sizes %d/%d not in [1, 64]", o->float_bytes,
                             o->int_bytes);
    return FCT_OK;
}

void fct_poly_free(fct_polygonization *p)
{
    if (!p) return;
    free(p->tri_region);
    free(p->region_tris);
    free(p->he_border);
    free(p->region_tri_offsets);
    free(p->region_base);
    free(p->region_size);
    free(p->region_loops);
    free(p->plane);
    free(p->area);
    free(p->normal);
    free(p->centroid);
    free(p->poly_area);
    free(p->poly_vecarea);
    free(p->poly_center);
    free(p->loop_offsets);
    free(p->loop_verts);
    free(p->vertices);
    free(p->vertex_source);
    free(p);
}

int fct_poly_new(fct_polygonization **out, const fct_mesh *m, const fct_halfedge *he,
                 const fct_poly_opts *opts)
{
    fct_polygonization *p = NULL;
    double *cmp = NULL, *tmp = NULL;
    int rc = FCT_OK;
    if (!out) return fct_error_set(FCT_ERR_INVALID, "polygonize: no output pointer");
    *out = NULL;
    if (!m || !he) return fct_error_set(FCT_ERR_INVALID, "polygonize: mesh or half-edges missing");
    if (fct_halfedge_mesh(he) != m)
        return fct_error_set(FCT_ERR_INVALID, "polygonize: half-edges built from another mesh");
    if (m->n_triangles == 0) return fct_error_set(FCT_ERR_EMPTY, "polygonize: mesh has no faces");
    fct_poly_opts o;
    if (opts) o = *opts;
    else fct_poly_opts_default(&o);
    if ((rc = check_opts(&o))) return rc;

    p = calloc(1, sizeof *p);
    if (!p) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    p->mesh = m;
    p->he = he;
    p->opts = o;
    const uint32_t nt = m->n_triangles;
    p->n_triangles = nt;

    double t0 = fct_time_now();
    p->tri_region = fct_malloc_array(nt, sizeof(uint32_t));
    p->region_tris = fct_malloc_array(nt, sizeof(uint32_t));
    p->he_border = fct_calloc_array((3 * (size_t)nt + 63) / 64, sizeof(uint64_t));
    if (!p->tri_region || !p->region_tris || !p->he_border) {
        rc = FCT_ERR_NOMEM;
        goto done;
    }
    /* Without filtering each triangle's normal is computed where it is
     * tested (no 24 bytes per triangle to allocate, touch and read back). */
    if (o.smooth_normals > 0) {
        cmp = fct_malloc_array(nt, 3 * sizeof(double));
        tmp = fct_malloc_array(nt, 3 * sizeof(double));
        if (!cmp || !tmp) {
            rc = FCT_ERR_NOMEM;
            goto done;
        }
        fcti_face_normals(cmp, m);
        fcti_filter_normals(m, fct_halfedge_twins(he), cmp, tmp, o.smooth_normals);
        free(tmp);
        tmp = NULL;
    }
    if ((rc = fcti_grow_regions(p, cmp))) goto done;
    free(cmp);
    cmp = NULL;
    free(p->he_border);
    p->he_border = NULL;
    double t2 = fct_time_now();
    /* Growth walked the loops as it went (engine/poly_boundary.c) and timed that. */
    double t1 = t2 - p->t_boundary;
    if ((rc = fcti_fit_planes(p))) goto done;
    double t3 = fct_time_now();
    if ((rc = fcti_place_vertices(p))) goto done;
    double t4 = fct_time_now();
    p->t_grow = t1 - t0;
    p->t_fit = t3 - t2;
    p->t_place = t4 - t3;
done:
    free(cmp);
    free(tmp);
    if (rc) {
        fct_poly_free(p);
        p = NULL;
    }
    *out = p;
    return rc;
}

const fct_mesh *fct_poly_mesh(const fct_polygonization *p) { return p ? p->mesh : NULL; }

void fct_poly_opts_get(fct_poly_opts *o, const fct_polygonization *p) { *o = p->opts; }

void fct_poly_view_get(fct_poly_view *v, const fct_polygonization *p)
{
    memset(v, 0, sizeof *v);
    v->n_regions = p->n_regions;
    v->n_loops = p->n_loops;
    v->polygon_space = p->polygon_space;
    v->n_vertices = p->n_vout;
    v->n_triangles = p->n_triangles;
    v->tri_region = p->tri_region;
    v->region_base = p->region_base;
    v->region_size = p->region_size;
    v->region_loops = p->region_loops;
    v->loop_offsets = p->loop_offsets;
    v->loop_verts = p->loop_verts;
    v->vertices = p->vertices;
    v->vertex_source = p->vertex_source;
    v->plane = p->plane;
    v->area = p->area;
    v->normal = p->normal;
    v->centroid = p->centroid;
    v->region_tri_offsets = p->region_tri_offsets;
    v->region_tris = p->region_tris;
    v->poly_area = p->poly_area;
    v->poly_vecarea = p->poly_vecarea;
}
