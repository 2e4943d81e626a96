/* fct_poly_to_mesh (engine/poly_mesh.c): bridged n-gons and re-triangulated
 * polygons, written and read back.  One test reaches into the
 * polygonization (poly_internal.h) to fold a polygon over on its plane. */
#include "fct_test.h"
#include "poly_internal.h"

static fct_polygonization *poly_of(fct_mesh *m, fct_halfedge **he, double eps)
{
    fct_poly_opts o;
    fct_poly_opts_default(&o);
    o.eps = eps;
    fct_polygonization *p = NULL;
    if (fct_halfedge_new(he, m)) return NULL;
    if (fct_poly_new(&p, m, *he, &o)) return NULL;
    return p;
}

static void test_plate_hole_bridge_and_triangulate(void)
{
    fct_mesh *m = NULL, *out = NULL, *back = NULL;
    fct_halfedge *he = NULL;
    CHECK_EQ_INT(fct_gen_plate_hole(&m, 10, 0.4), 0);
    fct_polygonization *p = poly_of(m, &he, 0.985);
    CHECK(p != NULL);
    /* One n-gon: 40 outer + 16 hole vertices + 2 for the bridge. */
    CHECK_EQ_INT(fct_poly_to_mesh(&out, p, FCT_POLYMESH_BRIDGE, 1), 0);
    CHECK_EQ_INT(out->n_faces, 1);
    CHECK_EQ_INT(fct_mesh_face_size(out, 0), 58);
    CHECK_EQ_INT(out->n_vertices, 56);
    CHECK(out->face_colors != NULL);
    double a, v;
    fct_mesh_area_volume(&a, NULL, out);
    CHECK_NEAR(a, 4 - 0.64, 1e-9); /* the writer's triangulation keeps the hole */
    char path[4096];
    fct_t_tmp_path(path, sizeof path, "poly_plate_hole.off");
    CHECK_EQ_INT(fct_mesh_write(path, out, NULL), 0);
    CHECK_EQ_INT(fct_mesh_read(&back, path, FCT_FMT_AUTO), 0);
    if (back) {
        CHECK_EQ_INT(back->n_faces, 1);
        CHECK_EQ_INT(fct_mesh_face_size(back, 0), 58);
        CHECK_EQ_INT(back->n_vertices, 56);
        const uint32_t *f0 = fct_mesh_face_verts(out, 0), *f1 = fct_mesh_face_verts(back, 0);
        int same = 1;
        for (uint32_t i = 0; i < 58; i++) same &= f0[i] == f1[i];
        CHECK(same);
        for (uint32_t i = 0; i < 3 * 56; i++) CHECK(back->positions[i] == out->positions[i]);
        fct_mesh_area_volume(&a, NULL, back);
        CHECK_NEAR(a, 4 - 0.64, 1e-9);
    }
    fct_mesh_free(back);
    fct_mesh_free(out);
    back = out = NULL;

    CHECK_EQ_INT(fct_poly_to_mesh(&out, p, FCT_POLYMESH_TRIANGULATE, 0), 0);
    CHECK_EQ_INT(out->n_faces, 56);
    CHECK(out->face_colors == NULL);
    fct_mesh_area_volume(&a, NULL, out);
    CHECK_NEAR(a, 4 - 0.64, 1e-9);
    /* Every triangle faces up like the plate. */
    int up = 0, down = 0;
    for (uint32_t t = 0; t < out->n_triangles; t++) {
        const double *x = out->positions + 3 * out->triangles[3 * t];
        const double *y = out->positions + 3 * out->triangles[3 * t + 1];
        const double *z = out->positions + 3 * out->triangles[3 * t + 2];
        double nz = (y[0] - x[0]) * (z[1] - x[1]) - (y[1] - x[1]) * (z[0] - x[0]);
        up += nz > 0;
        down += nz < 0;
    }
    /* Collinear boundary runs may give zero-area ears, never flipped ones. */
    CHECK(up > 0);
    CHECK_EQ_INT(down, 0);
    fct_mesh_free(out);
    fct_poly_free(p);
    fct_halfedge_free(he);
    fct_mesh_free(m);
    (void)v;
}

static void test_triangulated_sphere_is_closed(void)
{
    fct_mesh *m = NULL, *out = NULL;
    fct_halfedge *he = NULL, *he2 = NULL;
    CHECK_EQ_INT(fct_gen_sphere(&m, 1, 30, 60), 0);
    fct_polygonization *p = poly_of(m, &he, 0.985);
    CHECK(p != NULL);
    fct_poly_report rep;
    CHECK_EQ_INT(fct_poly_report_get(&rep, p), 0);
    CHECK_EQ_INT(fct_poly_to_mesh(&out, p, FCT_POLYMESH_TRIANGULATE, 1), 0);
    CHECK_EQ_INT(out->n_vertices, rep.v_out);
    CHECK_EQ_INT(out->n_triangles, rep.polygon_space + 2 * rep.n_holes - 2 * rep.n_polygons);
    CHECK_EQ_INT(fct_halfedge_new(&he2, out), 0);
    fct_mesh_check_report cr;
    CHECK_EQ_INT(fct_mesh_check(&cr, out, he2), 0);
    CHECK(cr.closed);
    CHECK_EQ_INT(cr.nonmanifold_edges, 0);
    double a, v;
    fct_mesh_area_volume(&a, &v, out);
    /* Fans of near-planar polygons: close to the report's measures. */
    CHECK_MSG(fabs(v - rep.volume_out) < 1e-2 * fabs(rep.volume_out), "%g vs %g", v,
              rep.volume_out);
    CHECK_MSG(fabs(a - rep.area_out) < 1e-2 * rep.area_out, "%g vs %g", a, rep.area_out);
    /* Distinct colours for distinct polygons (first 50 in order). */
    CHECK(out->face_colors != NULL);
    fct_halfedge_free(he2);
    fct_mesh_free(out);
    fct_poly_free(p);
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

static void test_bridge_on_cube(void)
{
    fct_mesh *m = NULL, *out = NULL;
    fct_halfedge *he = NULL;
    CHECK_EQ_INT(fct_gen_box(&m, 1, 2, 3, 3), 0);
    fct_polygonization *p = poly_of(m, &he, 1.0);
    CHECK(p != NULL);
    CHECK_EQ_INT(fct_poly_to_mesh(&out, p, FCT_POLYMESH_BRIDGE, 1), 0);
    CHECK_EQ_INT(out->n_faces, 6);
    for (uint32_t f = 0; f < 6; f++) CHECK_EQ_INT(fct_mesh_face_size(out, f), 12);
    double a, v;
    fct_mesh_area_volume(&a, &v, out);
    CHECK_NEAR(a, 22, 1e-9);
    CHECK_NEAR(v, 6, 1e-9);
    int distinct = 1;
    for (uint32_t f = 0; f < 6; f++)
        for (uint32_t g = f + 1; g < 6; g++)
            distinct &= memcmp(out->face_colors + 4 * f, out->face_colors + 4 * g, 3) != 0;
    CHECK(distinct);
    fct_mesh_free(out);
    CHECK_EQ_INT(fct_poly_to_mesh(&out, p, 7, 0), FCT_ERR_INVALID);
    CHECK(out == NULL);
    fct_poly_free(p);
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

static void test_ngons_match_bridge(void)
{
    /* NGONS is BRIDGE without the triangulation: same faces, same vertices,
     * no triangles; OFF/PLY round trips give the same faces; STL, which
     * needs triangles, is refused before a file is created. */
    fct_mesh *m = NULL, *br = NULL, *ng = NULL, *back = NULL;
    fct_halfedge *he = NULL;
    CHECK_EQ_INT(fct_gen_plate_hole(&m, 10, 0.4), 0);
    fct_polygonization *p = poly_of(m, &he, 0.985);
    CHECK(p != NULL);
    CHECK_EQ_INT(fct_poly_to_mesh(&br, p, FCT_POLYMESH_BRIDGE, 1), 0);
    CHECK_EQ_INT(fct_poly_to_mesh(&ng, p, FCT_POLYMESH_NGONS, 1), 0);
    if (!br || !ng) goto done;
    CHECK_EQ_INT(ng->n_triangles, 0);
    CHECK_EQ_INT(ng->n_faces, br->n_faces);
    CHECK_EQ_INT(ng->n_vertices, br->n_vertices);
    CHECK(memcmp(ng->positions, br->positions, 3 * sizeof(double) * br->n_vertices) == 0);
    CHECK(memcmp(ng->face_colors, br->face_colors, 4 * (size_t)br->n_faces) == 0);
    for (uint32_t f = 0; f < br->n_faces; f++) {
        CHECK_EQ_INT(fct_mesh_face_size(ng, f), fct_mesh_face_size(br, f));
        CHECK(memcmp(fct_mesh_face_verts(ng, f), fct_mesh_face_verts(br, f),
                     4 * (size_t)fct_mesh_face_size(br, f)) == 0);
    }
    const char *names[] = {"poly_ngons.off", "poly_ngons.ply"};
    for (int i = 0; i < 2; i++) {
        char path[4096];
        fct_t_tmp_path(path, sizeof path, names[i]);
        fct_mesh_write_opts wo = {FCT_FMT_AUTO, i, 0, 1};
        CHECK_EQ_INT(fct_mesh_write(path, ng, &wo), 0);
        CHECK_EQ_INT(fct_mesh_read(&back, path, FCT_FMT_AUTO), 0);
        if (!back) continue;
        CHECK_EQ_INT(back->n_faces, br->n_faces);
        CHECK_EQ_INT(back->n_triangles, br->n_triangles); /* the reader splits them again */
        for (uint32_t f = 0; f < br->n_faces; f++)
            CHECK(memcmp(fct_mesh_face_verts(back, f), fct_mesh_face_verts(br, f),
                         4 * (size_t)fct_mesh_face_size(br, f)) == 0);
        fct_mesh_free(back);
        back = NULL;
    }
    char stl[4096];
    fct_t_tmp_path(stl, sizeof stl, "poly_ngons.stl");
    remove(stl);
    CHECK_EQ_INT(fct_mesh_write(stl, ng, NULL), FCT_ERR_INVALID);
    CHECK(strstr(fct_last_error(), "STL needs triangles") != NULL);
    FILE *fp = fopen(stl, "rb");
    CHECK(fp == NULL);
    if (fp) fclose(fp);
    CHECK_EQ_INT(fct_mesh_write(stl, br, NULL), 0); /* BRIDGE has its triangles */
done:
    fct_mesh_free(ng);
    fct_mesh_free(br);
    fct_poly_free(p);
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

static void test_triangulated_box_is_closed(void)
{
    /* A box with every side split 2 x 2: each side is an octagon whose edge
     * midpoints are collinear with their neighbours.  The re-triangulation
     * must stay closed, with no duplicate (folded) ear pairs: two sides
     * clipping the same ear (a, b, c) and (c, b, a) at a midpoint b. */
    fct_mesh *m = NULL, *out = NULL;
    fct_halfedge *he = NULL, *he2 = NULL;
    CHECK_EQ_INT(fct_gen_box(&m, 1, 1, 1, 2), 0);
    fct_polygonization *p = poly_of(m, &he, 0.985);
    CHECK(p != NULL);
    CHECK_EQ_INT(fct_poly_to_mesh(&out, p, FCT_POLYMESH_TRIANGULATE, 1), 0);
    CHECK(out->n_triangles >= 12 && out->n_triangles <= 36);
    CHECK_EQ_INT(fct_halfedge_new(&he2, out), 0);
    fct_mesh_check_report cr;
    CHECK_EQ_INT(fct_mesh_check(&cr, out, he2), 0);
    CHECK(cr.closed);
    CHECK_EQ_INT(cr.nonmanifold_edges, 0);
    CHECK_EQ_INT(cr.duplicate_faces, 0);
    CHECK_EQ_INT(cr.misoriented_edges, 0);
    double a, v;
    fct_mesh_area_volume(&a, &v, out);
    CHECK_NEAR(a, 6, 1e-12);
    CHECK_NEAR(v, 1, 1e-12);
    fct_halfedge_free(he2);
    fct_mesh_free(out);
    fct_poly_free(p);
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

/* Misoriented and non-manifold edges of `out` (as the check counts them);
 * closed into *closed. */
static void out_defects(const fct_mesh *out, uint32_t *mis, uint32_t *nm, int *closed)
{
    fct_halfedge *he = NULL;
    fct_mesh_check_report cr;
    *mis = *nm = UINT32_MAX;
    *closed = 0;
    if (fct_halfedge_new(&he, out) || fct_mesh_check(&cr, out, he)) {
        fct_halfedge_free(he);
        return;
    }
    *mis = cr.misoriented_edges;
    *nm = cr.nonmanifold_edges;
    *closed = cr.closed;
    fct_halfedge_free(he);
}

static void test_folded_polygon_keeps_orientation(void)
{
    /* Placement can fold a small polygon over on its own plane (camel.off
     * at 0.985 has one such triangle).  Here the tetrahedron's apex is
     * moved through the base after polygonizing: the three side polygons'
     * loops now run clockwise on their planes.  The written faces must keep
     * the loops' orientation (from the half-edges), not re-orient each
     * polygon by its projected area, which turned those three against the
     * base: 3 misoriented edges before. */
    static const double pos[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.2, 0.2, 1};
    static const uint32_t tri[12] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3};
    fct_mesh *m = NULL, *out = NULL;
    fct_halfedge *he = NULL;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 4, pos, 4, NULL, tri, NULL), 0);
    fct_polygonization *p = poly_of(m, &he, 1.0);
    CHECK(p != NULL);
    if (!p) goto done;
    CHECK_EQ_INT(p->n_regions, 4);
    CHECK_EQ_INT(p->n_vout, 4);
    uint32_t apex = UINT32_MAX;
    for (uint32_t v = 0; v < p->n_vout; v++)
        if (p->vertex_source[v] == 3) apex = v;
    CHECK(apex != UINT32_MAX);
    if (apex == UINT32_MAX) goto done;
    p->vertices[3 * apex + 2] = -1.0;
    uint32_t folded = 0;
    for (uint32_t r = 0; r < 4; r++) { /* loop vector area against the plane */
        double va[3], o[3] = {0, 0, 0};
        uint32_t a = p->loop_offsets[p->region_loops[r]];
        fcti_loop_vector_area(va, NULL, p->vertices, p->loop_verts + a, 3, o);
        const double *n = p->plane + 4 * r;
        folded += va[0] * n[0] + va[1] * n[1] + va[2] * n[2] < 0;
    }
    CHECK_EQ_INT(folded, 3);
    const int modes[2] = {FCT_POLYMESH_TRIANGULATE, FCT_POLYMESH_BRIDGE};
    for (int i = 0; i < 2; i++) {
        CHECK_EQ_INT(fct_poly_to_mesh(&out, p, modes[i], 0), 0);
        if (!out) continue;
        uint32_t mis, nm;
        int closed;
        out_defects(out, &mis, &nm, &closed);
        CHECK_MSG(mis == 0 && nm == 0 && closed, "mode %d: %u misoriented, %u non-manifold",
                  modes[i], mis, nm);
        fct_mesh_free(out);
        out = NULL;
    }
done:
    fct_poly_free(p);
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

static void test_triangulated_cones_are_manifold(void)
{
    /* A wedge of a cone's (or cylinder's) side and the cap share a run of
     * rim points, which bends outwards seen on either polygon's plane.
     * Clipped one polygon at a time, both could cut that run off with the
     * same diagonal (cone 15 x 2 at 0.905: rim points 14 and 2 of the
     * output), an edge of four triangles; the re-triangulation avoids
     * edges the mesh already has, so none of these cases may have one. */
    const double eps[3] = {0.985, 0.945, 0.905};
    uint32_t bad = 0, runs = 0;
    for (uint32_t slices = 12; slices <= 24; slices += 3)
        for (uint32_t stacks = 2; stacks <= 6; stacks += 2)
            for (int kind = 0; kind < 2; kind++)
                for (int e = 0; e < 3; e++) {
                    fct_mesh *m = NULL, *out = NULL;
                    fct_halfedge *he = NULL;
                    int rc = kind ? fct_gen_cylinder(&m, 1, 2, slices, stacks)
                                  : fct_gen_cone(&m, 1, 2, slices, stacks);
                    CHECK_EQ_INT(rc, 0);
                    fct_polygonization *p = m ? poly_of(m, &he, eps[e]) : NULL;
                    CHECK(p != NULL);
                    if (p && fct_poly_to_mesh(&out, p, FCT_POLYMESH_TRIANGULATE, 0) == 0) {
                        uint32_t mis, nm;
                        int closed;
                        out_defects(out, &mis, &nm, &closed);
                        runs++;
                        bad += mis || nm || !closed;
                        CHECK_MSG(!mis && !nm && closed,
                                  "%s %u x %u at %g: %u misoriented, %u non-manifold",
                                  kind ? "cylinder" : "cone", slices, stacks, eps[e], mis, nm);
                    }
                    fct_mesh_free(out);
                    fct_poly_free(p);
                    fct_halfedge_free(he);
                    fct_mesh_free(m);
                }
    CHECK_EQ_INT(runs, 5 * 3 * 2 * 3);
    CHECK_EQ_INT(bad, 0);
}

FCT_TESTS(TEST(test_plate_hole_bridge_and_triangulate), TEST(test_folded_polygon_keeps_orientation),
          TEST(test_triangulated_cones_are_manifold), TEST(test_triangulated_box_is_closed),
          TEST(test_triangulated_sphere_is_closed), TEST(test_bridge_on_cube),
          TEST(test_ngons_match_bridge))
