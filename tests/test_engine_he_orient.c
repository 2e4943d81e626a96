/* fct_mesh_orient (engine/he_orient.c): consistent winding, outward when
 * closed, polygon faces with their triangles, non-orientable left alone. */
#include "check_test_util.h"
#include "facet_engine.h"
#include "fct_test.h"

/* Flipped triangles next to the holes do not split the loops. */
static void test_flipped_plate(void)
{
    fct_mesh *m = NULL;
    fct_mesh_check_report r;
    CHECK_EQ_INT(fct_gen_plate_hole(&m, 8, 0.5), 0);
    for (uint32_t t = 0; t < m->n_triangles; t += 3) {
        uint32_t *v = m->triangles + 3 * t, x = v[1];
        v[1] = v[2];
        v[2] = x;
    }
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK(r.misoriented_edges > 0);
    CHECK_EQ_INT(r.border_loops, 2);
    CHECK_EQ_INT(r.border_edges, 48);
    CHECK_EQ_INT(r.nonmanifold_vertices, 0);
    CHECK_EQ_INT(r.orientable, 1);
    uint32_t flipped = 0;
    CHECK_EQ_INT(fct_mesh_orient(&flipped, m), 0);
    CHECK_EQ_INT(flipped, 32);
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.misoriented_edges, 0);
    CHECK_EQ_INT(r.border_loops, 2);
    fct_mesh_free(m);
}

/* Flip every 7th triangle of a sphere: the misoriented edges are those whose
 * two triangles disagree; orient flips exactly those back. */
static void test_flipped_sphere(void)
{
    fct_mesh *m = NULL, *ref = NULL;
    fct_halfedge *he = NULL;
    CHECK_EQ_INT(fct_gen_sphere(&ref, 1, 12, 20), 0);
    CHECK_EQ_INT(fct_gen_sphere(&m, 1, 12, 20), 0);
    CHECK_EQ_INT(fct_halfedge_new(&he, ref), 0);
    const uint32_t nt = m->n_triangles;
    const uint32_t *tw = fct_halfedge_twins(he);
    uint32_t expect_mis = 0, n_flip = 0;
    for (uint32_t h = 0; h < 3 * nt; h++)
        if (tw[h] > h && ((h / 3) % 7 == 0) != ((tw[h] / 3) % 7 == 0)) expect_mis++;
    for (uint32_t t = 0; t < nt; t += 7) {
        uint32_t *v = m->triangles + 3 * t, x = v[0];
        v[0] = v[1];
        v[1] = x;
        n_flip++;
    }
    fct_halfedge_free(he);
    fct_mesh_check_report r;
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK(expect_mis > 0);
    CHECK_EQ_INT(r.misoriented_edges, expect_mis);
    CHECK_EQ_INT(r.closed, 1);
    CHECK_EQ_INT(r.orientable, 1);
    CHECK_EQ_INT(r.genus, 0);
    CHECK_EQ_INT(r.components, 1);
    CHECK(isnan(r.volume)); /* not consistently oriented */
    /* A misoriented pair is still a manifold edge: fans stay whole. */
    CHECK_EQ_INT(r.nonmanifold_vertices, 0);
    uint32_t flipped = 0;
    CHECK_EQ_INT(fct_mesh_orient(&flipped, m), 0);
    CHECK_EQ_INT(flipped, n_flip);
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.misoriented_edges, 0);
    CHECK(r.volume > 0);
    double vref = 0;
    fct_mesh_area_volume(NULL, &vref, ref);
    CHECK_NEAR(r.volume, vref, 1e-12);
    /* Same vertex sets and cyclic order as the reference. */
    uint32_t same = 0;
    for (uint32_t t = 0; t < nt; t++) {
        const uint32_t *a = m->triangles + 3 * t, *b = ref->triangles + 3 * t;
        for (int k = 0; k < 3; k++)
            if (a[k] == b[0] && a[(k + 1) % 3] == b[1] && a[(k + 2) % 3] == b[2]) {
                same++;
                break;
            }
    }
    CHECK_EQ_INT(same, nt);
    fct_mesh_free(m);
    fct_mesh_free(ref);
}

/* All triangles inward: consistent, negative volume; orient turns it out. */
static void test_inside_out(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_box(&m, 1, 1, 1, 2), 0);
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        uint32_t *v = m->triangles + 3 * t, x = v[1];
        v[1] = v[2];
        v[2] = x;
    }
    fct_mesh_check_report r;
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.misoriented_edges, 0);
    CHECK_NEAR(r.volume, -1, 1e-12);
    uint32_t flipped = 0;
    CHECK_EQ_INT(fct_mesh_orient(&flipped, m), 0);
    CHECK_EQ_INT(flipped, m->n_triangles);
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_NEAR(r.volume, 1, 1e-12);
    /* Orienting an oriented mesh changes nothing. */
    CHECK_EQ_INT(fct_mesh_orient(&flipped, m), 0);
    CHECK_EQ_INT(flipped, 0);
    fct_mesh_free(m);
}

/* Quad faces: orient reverses the input polygons, not only the triangles. */
static void test_orient_polygons(void)
{
    static const double pos[] = {-1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1,
                                 -1, -1, 1,  1, -1, 1,  1, 1, 1,  -1, 1, 1};
    static const uint32_t sizes[] = {4, 4, 4, 4, 4, 4};
    uint32_t quads[] = {0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 2, 3, 7, 6, 1, 2, 6, 5, 0, 4, 7, 3};
    /* Reverse the top face (4 5 6 7 -> 4 7 6 5): its two triangles disagree. */
    quads[5] = 7;
    quads[7] = 5;
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 8, pos, 6, sizes, quads, NULL), 0);
    fct_mesh_check_report r;
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.faces, 6);
    CHECK_EQ_INT(r.triangles, 12);
    CHECK_EQ_INT(r.misoriented_edges, 4);
    uint32_t flipped = 0;
    CHECK_EQ_INT(fct_mesh_orient(&flipped, m), 0);
    CHECK_EQ_INT(flipped, 2);
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.misoriented_edges, 0);
    CHECK_NEAR(r.volume, 8, 1e-12);
    const uint32_t *f1 = fct_mesh_face_verts(m, 1);
    CHECK_EQ_INT(fct_mesh_face_size(m, 1), 4);
    CHECK(f1[0] == 4 && f1[1] == 5 && f1[2] == 6 && f1[3] == 7);
    /* Triangles still map to their faces, and each lies in its face. */
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        uint32_t f = fct_mesh_tri_face(m, t);
        const uint32_t *fv = fct_mesh_face_verts(m, f);
        int inside = 0;
        for (int k = 0; k < 3; k++)
            for (uint32_t i = 0; i < fct_mesh_face_size(m, f); i++)
                inside += m->triangles[3 * t + k] == fv[i];
        CHECK_EQ_INT(inside, 3);
    }
    fct_mesh_free(m);
}

/* A Moebius band: one border loop, not orientable; orient leaves it alone. */
static void test_moebius(void)
{
    enum { N = 12 };
    double pos[2 * N * 3];
    uint32_t tri[2 * N * 3];
    for (int i = 0; i < N; i++) {
        double u = 2 * PI * i / N;
        for (int s = 0; s < 2; s++) {
            double w = s ? 0.3 : -0.3;
            double *p = pos + 3 * (2 * i + s);
            p[0] = (2 + w * cos(u / 2)) * cos(u);
            p[1] = (2 + w * cos(u / 2)) * sin(u);
            p[2] = w * sin(u / 2);
        }
    }
    for (int i = 0; i < N; i++) {
        uint32_t a = 2 * i, d = 2 * i + 1, b, c;
        if (i + 1 < N) {
            b = 2 * (i + 1);
            c = 2 * (i + 1) + 1;
        } else { /* the half twist: bottom meets top */
            b = 1;
            c = 0;
        }
        uint32_t *q = tri + 6 * i;
        q[0] = a, q[1] = b, q[2] = c, q[3] = a, q[4] = c, q[5] = d;
    }
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 2 * N, pos, 2 * N, NULL, tri, NULL), 0);
    fct_mesh_check_report r;
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.orientable, 0);
    CHECK_EQ_INT(r.misoriented_edges, 1);
    CHECK_EQ_INT(r.euler, 0);
    CHECK_EQ_INT(r.components, 1);
    CHECK_EQ_INT(r.genus, -1);
    CHECK_EQ_INT(r.border_edges, 2 * N);
    uint32_t flipped = 7;
    CHECK_EQ_INT(fct_mesh_orient(&flipped, m), 0);
    CHECK_EQ_INT(flipped, 0);
    fct_mesh_free(m);
}

FCT_TESTS(TEST(test_flipped_plate), TEST(test_flipped_sphere), TEST(test_inside_out),
          TEST(test_orient_polygons), TEST(test_moebius))
