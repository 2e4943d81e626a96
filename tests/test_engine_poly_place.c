/* Vertex placement (engine/poly_place.c): the least-squares placement
 * against the paper's average. */
#include "facet_engine.h"
#include "fct_test.h"
#include "poly_test_util.h"

static void test_lsq_flatter_than_average(void)
{
    run a, b;
    fct_poly_opts o = opts_eps(0.945);
    CHECK_EQ_INT(run_poly(&a, noisy_sphere(30, 50, 0.02, 3), &o), 0);
    o.place = FCT_PLACE_LSQ;
    o.lsq_weight = 0.01;
    CHECK_EQ_INT(run_poly(&b, noisy_sphere(30, 50, 0.02, 3), &o), 0);
    CHECK_EQ_INT(a.rep.n_polygons, b.rep.n_polygons);
    CHECK_MSG(b.rep.plane_dist_mean < a.rep.plane_dist_mean, "lsq %g vs average %g",
              b.rep.plane_dist_mean, a.rep.plane_dist_mean);
    CHECK_MSG(b.rep.plane_dist_max < a.rep.plane_dist_max, "lsq %g vs average %g",
              b.rep.plane_dist_max, a.rep.plane_dist_max);
    run_free(&a);
    run_free(&b);
}

FCT_TESTS(TEST(test_lsq_flatter_than_average))
