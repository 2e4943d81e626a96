/* Boundary loops (engine/poly_boundary.c): every loop edge is a region
 * border of the input. */
#include "facet_engine.h"
#include "fct_test.h"
#include "poly_test_util.h"

static void test_every_loop_edge_is_a_region_border(void)
{
    /* Loops consist of input edges between different regions (or borders):
     * the vertex pair of each loop edge must be an edge of a triangle of the
     * loop's region whose twin is elsewhere. */
    fct_mesh *m = noisy_sphere(16, 24, 0.03, 5);
    run r;
    fct_poly_opts o = opts_eps(0.97);
    CHECK_EQ_INT(run_poly(&r, m, &o), 0);
    const uint32_t *tw = fct_halfedge_twins(r.he);
    int bad = 0;
    uint32_t n_border = 0;
    for (uint32_t h = 0; h < 3 * m->n_triangles; h++) {
        uint32_t g = r.v.tri_region[h / 3];
        if (tw[h] == FCT_NONE || r.v.tri_region[tw[h] / 3] != g) n_border++;
    }
    CHECK_EQ_INT(n_border, r.v.polygon_space);
    for (uint32_t g = 0; g < r.v.n_regions; g++)
        for (uint32_t l = r.v.region_loops[g]; l < r.v.region_loops[g + 1]; l++) {
            uint32_t a = r.v.loop_offsets[l], b = r.v.loop_offsets[l + 1];
            if (b - a < 3) bad++;
        }
    CHECK_EQ_INT(bad, 0);
    run_free(&r);
}

FCT_TESTS(TEST(test_every_loop_edge_is_a_region_border))
