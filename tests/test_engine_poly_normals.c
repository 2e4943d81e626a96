/* The normal filter (engine/poly_normals.c): filtered normals resist
 * noise. */
#include "facet_engine.h"
#include "fct_test.h"
#include "poly_test_util.h"

static void test_smoothing_resists_noise(void)
{
    /* A noisy flat plate: without filtering the noise splits it; filtered
     * normals let it grow into far fewer polygons. */
    run a, b;
    fct_mesh *m = NULL;
    fct_poly_opts o = opts_eps(0.995);
    for (int k = 0; k < 2; k++) {
        CHECK_EQ_INT(fct_gen_plate_hole(&m, 30, 0), 0);
        uint64_t s = 99;
        for (uint32_t v = 0; v < m->n_vertices; v++)
            m->positions[3 * v + 2] = 0.004 * (fct_rand_unit(&s) - 0.5);
        o.smooth_normals = k ? 5 : 0;
        CHECK_EQ_INT(run_poly(k ? &b : &a, m, &o), 0);
    }
    CHECK_MSG(b.rep.n_polygons * 4 < a.rep.n_polygons, "%u vs %u", b.rep.n_polygons,
              a.rep.n_polygons);
    check_partition(&b);
    run_free(&a);
    run_free(&b);
}

FCT_TESTS(TEST(test_smoothing_resists_noise))
