/* Polygon faces of a mesh (engine/mesh_faces.c): non-convex faces are
 * triangulated inside their outline. */
#include "fct_test.h"
#include "geom_internal.h"
#include "geom_test_util.h"

static void test_mesh_polygon_faces(void)
{
    /* A non-convex planar polygon face (an arrow) through the mesh API:
     * its triangles stay inside, so the area is the polygon's. */
    double pos[] = {0, 0, 0, 4, 0, 0, 4, 3, 0, 2, 1, 0, 0, 3, 0};
    uint32_t sizes[] = {5}, idx[] = {0, 1, 2, 3, 4};
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 5, pos, 1, sizes, idx, NULL), 0);
    CHECK_EQ_INT(m->n_triangles, 3);
    double a;
    fct_mesh_area_volume(&a, NULL, m);
    CHECK_NEAR(a, 12 - 0.5 * 4 * 2, 1e-12); /* 4x3 box minus the notch triangle */
    for (uint32_t t = 0; t < m->n_triangles; t++) CHECK_EQ_INT(m->tri_face[t], 0);
    /* triangles keep the face's orientation (+z) */
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        const uint32_t *v = m->triangles + 3 * t;
        CHECK(area2((double[]){pos[3 * v[0]], pos[3 * v[0] + 1], pos[3 * v[1]], pos[3 * v[1] + 1],
                               pos[3 * v[2]], pos[3 * v[2] + 1]},
                    0, 1, 2) > 0);
    }
    fct_mesh_free(m);
    /* a non-convex quad (dart) in a tilted plane */
    double q[] = {0, 0, 0, 2, 0, 2, 1, 0.5, 1, 0, 2, 0};
    uint32_t s4[] = {4}, i4[] = {1, 2, 3, 0}; /* fan from vertex 1 would leave the face */
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 4, q, 1, s4, i4, NULL), 0);
    CHECK_EQ_INT(m->n_triangles, 2);
    fct_mesh_area_volume(&a, NULL, m);
    /* the plane's area factor: the face lies in x = z, scaled by sqrt(2) */
    CHECK_NEAR(a, sqrt(2.0) * (0.5 * 2 * 0.5 + 0.5 * 2 * 1.0) / 1.0 * 1.0, 1e-9);
    fct_mesh_free(m);
}

FCT_TESTS(TEST(test_mesh_polygon_faces))
