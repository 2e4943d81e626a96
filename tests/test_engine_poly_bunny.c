/* The Table I bunny (../shared/data/paper/bunny-34834v-69664f.off): our
 * #P, #v, P_s and C within 15 % of the paper's at eps 0.985, 0.945, 0.905,
 * |%dA| and |%dV| of the same order (< 10 %).  Skipped without the data. */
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
    if (fct_mesh_read(&m, path, FCT_FMT_AUTO)) FCT_SKIP("bunny not readable");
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
        CHECK_EQ_INT(fct_poly_report_get(p, &r), 0);
        fprintf(stderr, "bunny eps %.3f: #P %u (%u)  #v %u (%u)  P_s %u (%u)  C %.3f (%.2f)  "
                        "dA %.2f%% (%.2f)  dV %.2f%% (%.2f)  outer loops only: #v %u P_s %u\n",
                o.eps, r.n_polygons, paper[i].P, r.v_out, paper[i].v, r.polygon_space,
                paper[i].Ps, r.compression, paper[i].C, r.dA_pct, paper[i].dA, r.dV_pct,
                paper[i].dV, r.v_out_outer, r.polygon_space_outer);
        CHECK(r.polygon_space_outer <= r.polygon_space && r.v_out_outer <= r.v_out);
        CHECK_MSG(within(r.n_polygons, paper[i].P, 0.15), "#P %u vs %u", r.n_polygons,
                  paper[i].P);
        CHECK_MSG(within(r.v_out, paper[i].v, 0.15), "#v %u vs %u", r.v_out, paper[i].v);
        CHECK_MSG(within(r.polygon_space, paper[i].Ps, 0.15), "P_s %u vs %u", r.polygon_space,
                  paper[i].Ps);
        CHECK_MSG(within(r.compression, paper[i].C, 0.15), "C %g vs %g", r.compression,
                  paper[i].C);
        CHECK(fabs(r.dA_pct) < 10);
        CHECK(fabs(r.dV_pct) < 10);
        fct_poly_free(p);
    }
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

FCT_TESTS(TEST(test_bunny_table1))
