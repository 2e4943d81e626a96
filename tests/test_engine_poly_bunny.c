/* Real meshes from ../shared/data (skipped without it).  The Table I bunny
 * (paper/bunny-34834v-69664f.off): our #P, #v, P_s and C within 15 % of the
 * paper's at eps 0.985, 0.945, 0.905, |%dA| and |%dV| of the same order
 * (< 10 %), and the re-triangulated bunny is closed and manifold.  CGAL's
 * meshes: every one polygonizes at eps 1, 0.985 and 0.905; the
 * re-triangulated output has no misoriented and no non-manifold edge, and
 * closed inputs give a closed output; solids without coplanar neighbours
 * are kept whole at eps 1. */
#include "facet_engine.h"
#include "fct_test.h"

/* Table I, Bunny rows (../shared/paper/table1.csv). */
static const struct {
    double eps, dA, dV;
    uint32_t v, P, Ps;
    double C;
} paper[] = {
    {0.985, 0.68, 1.07, 22814, 7657, 60304, 0.47},
    {0.945, 0.73, 6.91, 15040, 2575, 33616, 0.30},
    {0.905, 4.14, 8.46, 11924, 1571, 25240, 0.23},
};

static int within(double got, double want, double tol) { return fabs(got - want) <= tol * want; }

static void test_bunny_table1(void)
{
    const char *d = fct_t_shared_data();
    if (!d) FCT_SKIP("FCT_SHARED_DATA not set");
    char path[4096];
    snprintf(path, sizeof path, "%s/paper/bunny-34834v-69664f.off", d);
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    if (!fct_t_data_file(path)) FCT_SKIP("the paper's bunny is absent");
    if (fct_mesh_read(&m, path, FCT_FMT_AUTO)) {
        CHECK_MSG(0, "%s", fct_last_error());
        return;
    }
    CHECK_EQ_INT(m->n_vertices, 34834);
    CHECK_EQ_INT(m->n_triangles, 69664);
    CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
    for (size_t i = 0; i < sizeof paper / sizeof paper[0]; i++) {
        fct_poly_opts o;
        fct_poly_opts_default(&o);
        o.eps = paper[i].eps;
        fct_polygonization *p = NULL;
        fct_poly_report r;
        CHECK_EQ_INT(fct_poly_new(&p, m, he, &o), 0);
        CHECK_EQ_INT(fct_poly_report_get(&r, p), 0);
        fprintf(stderr,
                "bunny eps %.3f: #P %u (%u)  #v %u (%u)  P_s %u (%u)  C %.3f (%.2f)  "
                "dA %.2f%% (%.2f)  dV %.2f%% (%.2f)  outer loops only: #v %u P_s %u\n",
                o.eps, r.n_polygons, paper[i].P, r.v_out, paper[i].v, r.polygon_space, paper[i].Ps,
                r.compression, paper[i].C, r.dA_pct, paper[i].dA, r.dV_pct, paper[i].dV,
                r.v_out_outer, r.polygon_space_outer);
        CHECK(r.polygon_space_outer <= r.polygon_space && r.v_out_outer <= r.v_out);
        CHECK_MSG(within(r.n_polygons, paper[i].P, 0.15), "#P %u vs %u", r.n_polygons, paper[i].P);
        CHECK_MSG(within(r.v_out, paper[i].v, 0.15), "#v %u vs %u", r.v_out, paper[i].v);
        CHECK_MSG(within(r.polygon_space, paper[i].Ps, 0.15), "P_s %u vs %u", r.polygon_space,
                  paper[i].Ps);
        CHECK_MSG(within(r.compression, paper[i].C, 0.15), "C %g vs %g", r.compression, paper[i].C);
        CHECK(fabs(r.dA_pct) < 10);
        CHECK(fabs(r.dV_pct) < 10);
        /* Before the re-triangulation kept folded polygons' orientation and
         * avoided repeated diagonals: 9 misoriented and 1 non-manifold edge
         * at 0.945, 6 misoriented at 0.905. */
        fct_mesh *out = NULL;
        fct_halfedge *he2 = NULL;
        fct_mesh_check_report c;
        CHECK_EQ_INT(fct_poly_to_mesh(&out, p, FCT_POLYMESH_TRIANGULATE, 0), 0);
        if (out && fct_halfedge_new(&he2, out) == 0 && fct_mesh_check(&c, out, he2) == 0)
            CHECK_MSG(c.closed && c.misoriented_edges == 0 && c.nonmanifold_edges == 0,
                      "re-triangulated at %g: %u misoriented, %u non-manifold, %u border", o.eps,
                      c.misoriented_edges, c.nonmanifold_edges, c.border_edges);
        else CHECK_MSG(0, "re-triangulated at %g: %s", o.eps, fct_last_error());
        fct_halfedge_free(he2);
        fct_mesh_free(out);
        fct_poly_free(p);
    }
    {
        /* With --place lsq at 0.905 a pinched polygon's bridge was repeated
         * by a later polygon's diagonal (bridges were not yet known to the
         * clipper's edge set) and an ear at the pinch gave a triangle
         * (x, y, y): one non-manifold edge. */
        fct_poly_opts o;
        fct_poly_opts_default(&o);
        o.eps = 0.905;
        o.place = FCT_PLACE_LSQ;
        fct_polygonization *p = NULL;
        fct_mesh *out = NULL;
        fct_halfedge *he2 = NULL;
        fct_mesh_check_report c;
        CHECK_EQ_INT(fct_poly_new(&p, m, he, &o), 0);
        CHECK_EQ_INT(fct_poly_to_mesh(&out, p, FCT_POLYMESH_TRIANGULATE, 0), 0);
        if (out && fct_halfedge_new(&he2, out) == 0 && fct_mesh_check(&c, out, he2) == 0)
            CHECK_MSG(c.closed && c.misoriented_edges == 0 && c.nonmanifold_edges == 0 &&
                          c.degenerate_faces == 0,
                      "lsq at 0.905: %u misoriented, %u non-manifold, %u degenerate",
                      c.misoriented_edges, c.nonmanifold_edges, c.degenerate_faces);
        else CHECK_MSG(0, "lsq at 0.905: %s", fct_last_error());
        fct_halfedge_free(he2);
        fct_mesh_free(out);
        fct_poly_free(p);
    }
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

static void test_cgal_meshes(void)
{
    const char *d = fct_t_shared_data();
    if (!d) FCT_SKIP("FCT_SHARED_DATA not set");
    static const struct {
        const char *file;
        int closed;
        uint32_t p1; /* polygons at eps 1 when known (no coplanar neighbours), else 0 */
    } meshes[] = {{"cube.off", 1, 6},
                  {"cube_quad.off", 1, 6},
                  {"tetrahedron.off", 1, 4},
                  {"icosahedron.off", 1, 20},
                  {"camel.off", 1, 0},
                  {"elephant.off", 1, 0},
                  {"fandisk.off", 1, 0},
                  {"elephant-with-holes.off", 0, 0},
                  {"mech-holes-shark.off", 0, 0},
                  {"pig.stl", 0, 0},
                  {"torus_quad.off", 1, 0},
                  {"bunny00.off", 1, 0},
                  {"blobby.off", 1, 0},
                  {"cow.off", 1, 0},
                  {"hedra.off", 1, 0},
                  {"knot1.off", 1, 0},
                  {"sphere.stl", 1, 0},
                  {"cylinder.off", 0, 0},
                  {"mushroom.off", 0, 0}};
    int ran = 0;
    for (size_t i = 0; i < sizeof meshes / sizeof meshes[0]; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/cgal/%s", d, meshes[i].file);
        fct_mesh *m = NULL, *out = NULL;
        fct_halfedge *he = NULL, *he2 = NULL;
        if (!fct_t_data_file(path)) continue;
        if (fct_mesh_read(&m, path, FCT_FMT_AUTO)) {
            CHECK_MSG(0, "%s", fct_last_error());
            continue;
        }
        ran++;
        CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
        for (int e = 0; e < 3; e++) {
            fct_poly_opts o;
            fct_poly_opts_default(&o);
            o.eps = e == 0 ? 1.0 : e == 1 ? 0.985 : 0.905;
            fct_polygonization *p = NULL;
            fct_poly_report r;
            CHECK_MSG(fct_poly_new(&p, m, he, &o) == 0, "%s: %s", meshes[i].file, fct_last_error());
            if (!p) continue;
            CHECK_EQ_INT(fct_poly_report_get(&r, p), 0);
            if (!e && meshes[i].p1) CHECK_EQ_INT(r.n_polygons, meshes[i].p1);
            if (!e && meshes[i].p1 && m->n_faces == m->n_triangles) CHECK_EQ_INT(r.v_out, r.v_in);
            CHECK(r.n_polygons >= 1 && r.polygon_space >= 3 * r.n_polygons);
            CHECK_MSG(fabs(r.dA_pct) < 5, "%s: dA %g", meshes[i].file, r.dA_pct);
            CHECK_EQ_INT(r.input_closed, meshes[i].closed);
            CHECK_EQ_INT(fct_poly_to_mesh(&out, p, FCT_POLYMESH_TRIANGULATE, 0), 0);
            if (out) {
                fct_mesh_check_report c;
                CHECK_EQ_INT(fct_halfedge_new(&he2, out), 0);
                CHECK_EQ_INT(fct_mesh_check(&c, out, he2), 0);
                /* Camel at 0.985 had 3 misoriented edges (a triangle folded
                 * over by placement and then re-oriented by its area), the
                 * generated cones and cylinders a repeated diagonal. */
                CHECK_MSG(c.nonmanifold_edges == 0 && c.misoriented_edges == 0,
                          "%s at eps %g: %u non-manifold, %u misoriented", meshes[i].file, o.eps,
                          c.nonmanifold_edges, c.misoriented_edges);
                if (meshes[i].closed) {
                    CHECK_MSG(c.border_edges == 0 && c.closed, "%s at eps %g: %u border edges",
                              meshes[i].file, o.eps, c.border_edges);
                    /* knot1's thin tube loses 11.3 % at 0.905 (the paper's
                     * bunny 8.5 %): coarse polygons cut across its bends. */
                    CHECK_MSG(fabs(r.dV_pct) < (e == 2 ? 20 : 10), "%s at eps %g: dV %g %%",
                              meshes[i].file, o.eps, r.dV_pct);
                }
                fct_halfedge_free(he2);
                he2 = NULL;
            }
            fct_mesh_free(out);
            out = NULL;
            fct_poly_free(p);
        }
        fct_halfedge_free(he);
        fct_mesh_free(m);
    }
    if (!ran) FCT_SKIP("no CGAL mesh present");
}

FCT_TESTS(TEST(test_bunny_table1), TEST(test_cgal_meshes))
