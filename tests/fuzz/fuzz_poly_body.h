/* fuzz_poly_body.h - what the polygonization fuzz target (and
 * tests/test_engine_io_corpus.c) does with one input: read it (format
 * sniffed), build the half-edges, check the mesh, orient a second copy and
 * check that, polygonize at eps 0.985 and 0.905 with the paper's options and
 * with the mean rule + least-squares placement + a distance bound + normal
 * smoothing, take the report and both output meshes, and require every
 * output vertex and every report field that must be finite to be finite.
 *
 * Every mesh that reads is inside the coordinate range (FCT_COORD_MAX,
 * FCT_EXTENT_MIN: the readers refuse the rest), and inside it everything
 * that must be finite is required finite. */
#ifndef FCT_FUZZ_POLY_BODY_H
#define FCT_FUZZ_POLY_BODY_H

#include "facet_engine.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define FCT_FUZZ_POLY_MAX_SIZE 65536

/* Why the last fct_fuzz_poly_one returned 1 (for the corpus test). */
static const char *fct_fuzz_poly_why = "";

#define FUZZ_REQUIRE(cond, why)                                                                    \
    do {                                                                                           \
        if (!(cond)) {                                                                             \
            fct_fuzz_poly_why = (why);                                                             \
            bad = 1;                                                                               \
            goto done;                                                                             \
        }                                                                                          \
    } while (0)

static int fct_fuzz_all_finite(const double *x, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i])) return 0;
    return 1;
}

/* One polygonization of m with opts o and everything derived from it.
 * Returns 0 or 1 (invariant broken, reason in fct_fuzz_poly_why). */
static int fct_fuzz_poly_run(const fct_mesh *m, const fct_halfedge *he, const fct_poly_opts *o,
                             int finite)
{
    fct_polygonization *p = NULL;
    fct_mesh *out = NULL;
    int bad = 0;
    int rc = fct_poly_new(&p, m, he, o);
    if (m->n_triangles == 0) {
        /* every face dropped as degenerate: refusing with a message is right */
        FUZZ_REQUIRE(rc < 0 && p == NULL && fct_last_error()[0], "no triangles, no clear refusal");
        return 0;
    }
    FUZZ_REQUIRE(rc == 0, "fct_poly_new failed on a mesh that read");
    fct_poly_view v;
    fct_poly_view_get(&v, p);
    FUZZ_REQUIRE(v.n_triangles == m->n_triangles, "view triangle count");
    for (uint32_t i = 0; i < v.polygon_space; i++)
        FUZZ_REQUIRE(v.loop_verts[i] < v.n_vertices, "loop vertex out of range");
    for (uint32_t t = 0; t < v.n_triangles; t++)
        FUZZ_REQUIRE(v.tri_region[t] < v.n_regions, "triangle region out of range");
    fct_poly_report r;
    FUZZ_REQUIRE(fct_poly_report_get(&r, p) == 0, "fct_poly_report_get failed");
    FUZZ_REQUIRE(r.n_polygons <= r.n_regions && r.n_regions <= m->n_triangles, "region counts");
    if (finite) {
        FUZZ_REQUIRE(fct_fuzz_all_finite(v.vertices, 3 * (size_t)v.n_vertices),
                     "output vertex not finite");
        FUZZ_REQUIRE(fct_fuzz_all_finite(v.plane, 4 * (size_t)v.n_regions), "plane not finite");
        FUZZ_REQUIRE(fct_fuzz_all_finite(v.poly_area, v.n_regions), "polygon area not finite");
        double f[] = {r.area_in, r.area_out, r.plane_dist_max, r.plane_dist_mean, r.region_mean,
                      r.dist,    r.t_grow,   r.t_boundary,     r.t_fit,           r.t_place};
        FUZZ_REQUIRE(fct_fuzz_all_finite(f, sizeof f / sizeof f[0]), "report field not finite");
        /* dA_pct is NAN only for zero input area; compression only without input */
        FUZZ_REQUIRE(r.area_in == 0 || isfinite(r.dA_pct), "dA_pct not finite");
        FUZZ_REQUIRE(r.f_in == 0 || isfinite(r.compression), "compression not finite");
        /* volumes: NAN when the input is not closed, finite when it is */
        if (r.input_closed)
            FUZZ_REQUIRE(isfinite(r.volume_in) && isfinite(r.volume_out),
                         "closed volume not finite");
    }
    for (int mode = FCT_POLYMESH_BRIDGE; mode <= FCT_POLYMESH_TRIANGULATE; mode++) {
        rc = fct_poly_to_mesh(&out, p, mode, mode);
        if (rc) {
            /* Allowed only when there is nothing to write, or when the
             * placed vertices themselves lie outside the range every mesh
             * must have (an input just wide enough whose output collapses
             * below FCT_EXTENT_MIN: writing it would give a file facetdb
             * refuses to read; found by fuzz_poly). */
            int out_of_range =
                rc == FCT_ERR_INVALID && fct_mesh_check_range(v.vertices, v.n_vertices) != 0;
            FUZZ_REQUIRE(out == NULL && (r.n_polygons == 0 || out_of_range),
                         "fct_poly_to_mesh failed with polygons");
            continue;
        }
        FUZZ_REQUIRE(out != NULL, "fct_poly_to_mesh gave no mesh");
        for (size_t i = 0; i < 3 * (size_t)out->n_triangles; i++)
            FUZZ_REQUIRE(out->triangles[i] < out->n_vertices, "output triangle index out of range");
        if (finite)
            FUZZ_REQUIRE(fct_fuzz_all_finite(out->positions, 3 * (size_t)out->n_vertices),
                         "output mesh vertex not finite");
        fct_mesh_free(out);
        out = NULL;
    }
done:
    fct_mesh_free(out);
    fct_poly_free(p);
    return bad;
}

/* Returns 0 when the input was handled consistently (refused, or read and
 * polygonized with finite results), 1 when an invariant broke. */
static int fct_fuzz_poly_one(const uint8_t *data, size_t size)
{
    fct_mesh *m = NULL, *m2 = NULL;
    fct_halfedge *he = NULL, *he2 = NULL;
    int bad = 0;
    fct_fuzz_poly_why = "";
    if (size > FCT_FUZZ_POLY_MAX_SIZE) return 0;
    int rc = fct_mesh_read_memory(&m, data, size, FCT_FMT_AUTO, "fuzz");
    if (rc) {
        fct_fuzz_poly_why = "refused without a message naming the input, or with a mesh";
        return m != NULL || !strstr(fct_last_error(), "'fuzz'");
    }
    FUZZ_REQUIRE(fct_mesh_check_range(m->positions, m->n_vertices) == 0,
                 "a mesh that read is outside the coordinate range");
    const int finite = 1;

    FUZZ_REQUIRE(fct_halfedge_new(&he, m) == 0, "fct_halfedge_new failed on a mesh that read");
    fct_mesh_check_report c;
    FUZZ_REQUIRE(fct_mesh_check(&c, m, he) == 0, "fct_mesh_check failed");
    FUZZ_REQUIRE(c.triangles == m->n_triangles && c.vertices == m->n_vertices, "check counts");
    if (finite) {
        FUZZ_REQUIRE(isfinite(c.area), "check area not finite");
        if (c.closed && c.misoriented_edges == 0)
            FUZZ_REQUIRE(isfinite(c.volume), "check volume not finite");
    }

    /* orient a second copy (reading 64 kB again is cheaper than copying by hand) */
    FUZZ_REQUIRE(fct_mesh_read_memory(&m2, data, size, FCT_FMT_AUTO, "fuzz") == 0,
                 "second read failed");
    uint32_t flipped = 0;
    FUZZ_REQUIRE(fct_mesh_orient(&flipped, m2) == 0, "fct_mesh_orient failed");
    FUZZ_REQUIRE(flipped <= m2->n_triangles, "flipped more triangles than there are");
    FUZZ_REQUIRE(fct_halfedge_new(&he2, m2) == 0, "fct_halfedge_new failed after orient");
    fct_mesh_check_report c2;
    FUZZ_REQUIRE(fct_mesh_check(&c2, m2, he2) == 0, "fct_mesh_check failed after orient");
    /* orienting only flips: the edge structure stays, orientable pieces get consistent */
    FUZZ_REQUIRE(c2.edges == c.edges && c2.components == c.components &&
                     c2.nonmanifold_edges == c.nonmanifold_edges,
                 "orient changed the edge structure");
    FUZZ_REQUIRE(!c.orientable || c2.misoriented_edges == 0, "orientable mesh still misoriented");

    static const double eps[] = {0.985, 0.905};
    for (size_t e = 0; e < 2; e++) {
        fct_poly_opts o;
        fct_poly_opts_default(&o);
        o.eps = eps[e];
        if (fct_fuzz_poly_run(m, he, &o, finite)) {
            bad = 1;
            goto done;
        }
        o.rule = FCT_GROW_MEAN;
        o.place = FCT_PLACE_LSQ;
        o.dist = 0.01;
        o.dist_relative = 1;
        o.smooth_normals = 2;
        if (fct_fuzz_poly_run(m, he, &o, finite)) {
            bad = 1;
            goto done;
        }
    }
done:
    fct_halfedge_free(he2);
    fct_mesh_free(m2);
    fct_halfedge_free(he);
    fct_mesh_free(m);
    return bad;
}

#undef FUZZ_REQUIRE

#endif
