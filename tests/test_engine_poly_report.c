/* The report (engine/poly_report.c): the paper's measures on a box. */
#include "facet_engine.h"
#include "fct_test.h"
#include "poly_test_util.h"

static void test_report_measures(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_box(&m, 1, 1, 1, 4), 0);
    run r;
    fct_poly_opts o = opts_eps(0.985);
    o.float_bytes = 8;
    o.int_bytes = 4;
    CHECK_EQ_INT(run_poly(&r, m, &o), 0);
    /* eq. 2 by hand: 8 + 12 * 3 boundary vertices, P_s 6 * 16; input 98
     * vertices, 192 triangles. */
    CHECK_EQ_INT(r.rep.v_in, 98);
    CHECK_EQ_INT(r.rep.f_in, 192);
    CHECK_EQ_INT(r.rep.v_out, 44);
    CHECK_EQ_INT(r.rep.polygon_space, 96);
    CHECK_NEAR(r.rep.compression, (44.0 * 3 * 8 + 96 * 4) / (98.0 * 3 * 8 + 192 * 3 * 4), 1e-15);
    CHECK_EQ_INT(r.rep.region_min, 32);
    CHECK_EQ_INT(r.rep.region_max, 32);
    CHECK_EQ_INT(r.rep.region_median, 32);
    CHECK_NEAR(r.rep.region_mean, 32, 0);
    CHECK(r.rep.t_grow >= 0 && r.rep.t_place >= 0);
    run_free(&r);
}

FCT_TESTS(TEST(test_report_measures))
