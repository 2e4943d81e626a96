/* Generated meshes have the counts and measures their formulas promise. */
#include "facet_engine.h"
#include "fct_test.h"

static void test_box_counts(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_box(&m, 2, 3, 4, 5), 0);
    CHECK_EQ_INT(m->n_triangles, 12 * 25);
    CHECK_EQ_INT(m->n_vertices, 6 * 25 + 2); /* V = 6n^2 + 2 for a subdivided cube */
    double a, v;
    fct_mesh_area_volume(&a, &v, m);
    CHECK_NEAR(a, 2 * (2 * 3 + 3 * 4 + 2 * 4), 1e-9);
    CHECK_NEAR(v, 24, 1e-9);
    fct_mesh_free(m);
}

static void test_sphere_torus(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_sphere(&m, 1, 16, 32), 0);
    CHECK_EQ_INT(m->n_vertices, 15 * 32 + 2);
    CHECK_EQ_INT(m->n_triangles, 2 * 32 * 15);
    double a, v;
    fct_mesh_area_volume(&a, &v, m);
    CHECK(v > 0 && fabs(v - 4.18879) < 0.1);
    fct_mesh_free(m);
    CHECK_EQ_INT(fct_gen_torus(&m, 2, 0.5, 24, 12), 0);
    CHECK_EQ_INT(m->n_vertices, 24 * 12);
    fct_mesh_area_volume(&a, &v, m);
    CHECK(v > 0);
    fct_mesh_free(m);
}

static void test_cylinder_cone(void)
{
    fct_mesh *m = NULL;
    double a, v;
    CHECK_EQ_INT(fct_gen_cylinder(&m, 1, 2, 64, 3), 0);
    CHECK_EQ_INT(m->n_vertices, 64 * 4 + 2);
    fct_mesh_area_volume(&a, &v, m);
    CHECK(v > 6.0 && v < 6.3);
    fct_mesh_free(m);
    CHECK_EQ_INT(fct_gen_cone(&m, 1, 2, 64, 3), 0);
    fct_mesh_area_volume(&a, &v, m);
    CHECK(v > 2.0 && v < 2.1); /* pi r^2 h / 3 = 2.094 */
    fct_mesh_free(m);
}

static void test_plates(void)
{
    fct_mesh *m = NULL;
    double a, v;
    CHECK_EQ_INT(fct_gen_plate_hole(&m, 10, 0.4), 0);
    CHECK_EQ_INT(m->n_triangles, 2 * (100 - 16));
    fct_mesh_area_volume(&a, &v, m);
    CHECK_NEAR(a, 4 - 0.64, 1e-12);
    fct_mesh_free(m);
    CHECK_EQ_INT(fct_gen_plate_bump(&m, 10, 0.5, 0.3), 0);
    CHECK_EQ_INT(m->n_triangles, 200);
    fct_mesh_free(m);
}

static void test_shuffle_keeps_shape(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_box(&m, 1, 1, 1, 3), 0);
    double a0, v0, a1, v1;
    fct_mesh_area_volume(&a0, &v0, m);
    CHECK_EQ_INT(fct_mesh_shuffle(m, 42), 0);
    fct_mesh_area_volume(&a1, &v1, m);
    CHECK_NEAR(a0, a1, 1e-12);
    CHECK_NEAR(v0, v1, 1e-12);
    fct_mesh_free(m);
}

FCT_TESTS(TEST(test_box_counts), TEST(test_sphere_torus), TEST(test_cylinder_cone),
          TEST(test_plates), TEST(test_shuffle_keeps_shape))
