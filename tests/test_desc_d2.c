/* Descriptor parameters, kinds and the D2 baseline. */
#include "facet_descriptor.h"
#include "fct_test.h"

static void test_params_roundtrip(void)
{
    fct_desc_params p, q;
    fct_desc_params_default(&p);
    char buf[512];
    CHECK_EQ_INT(fct_desc_params_format(buf, sizeof buf, &p), 0);
    CHECK_STR_CONTAINS(buf, "eps=0.985,0.945,0.905;");
    memset(&q, 0xff, sizeof q);
    CHECK_EQ_INT(fct_desc_params_parse(&q, buf), 0);
    CHECK(!memcmp(&p, &q, sizeof p));
    /* an awkward double survives */
    p.eps[1] = 0.1 + 0.2;
    p.n_eps = 2;
    p.seed = 18446744073709551615ull;
    CHECK_EQ_INT(fct_desc_params_format(buf, sizeof buf, &p), 0);
    CHECK_EQ_INT(fct_desc_params_parse(&q, buf), 0);
    CHECK(q.eps[1] == p.eps[1] && q.n_eps == 2 && q.seed == p.seed);
    CHECK(fct_desc_params_format(buf, 10, &p) == FCT_ERR_LIMIT);
    CHECK(fct_desc_params_parse(&q, "eps=0.9;colour=red") == FCT_ERR_PARSE);
    CHECK_STR_CONTAINS(fct_last_error(), "'colour'");
    CHECK(fct_desc_params_parse(&q, "d2_bins=x") == FCT_ERR_PARSE);
    CHECK(fct_desc_params_parse(&q, "eps=") == FCT_ERR_PARSE);
    CHECK(fct_desc_params_parse(&q, "eps=2") == FCT_ERR_PARSE);
    CHECK_EQ_INT(fct_desc_params_parse(&q, "eps=0.95"), 0);
    CHECK(q.n_eps == 1 && q.eps[0] == 0.95);
    CHECK_EQ_INT(fct_desc_params_parse(&q, "smooth=3;rule=0;taubin=7"), 0);
    CHECK(q.smooth == 3 && q.rule == 0 && q.taubin == 7);
    CHECK(fct_desc_params_parse(&q, "rule=2") == FCT_ERR_PARSE);
}

static void test_kinds(void)
{
    fct_desc_kind k;
    fct_desc_params p;
    fct_desc_params_default(&p);
    for (int i = 1; i <= FCT_DESC_N_KINDS; i++) {
        const char *name = fct_desc_kind_name((fct_desc_kind)i);
        CHECK(name != NULL);
        CHECK_EQ_INT(fct_desc_kind_parse(&k, name), 0);
        CHECK_EQ_INT(k, i);
        CHECK(fct_desc_version(k) > 0);
        CHECK(fct_desc_dim(k, &p) > 0);
    }
    CHECK(fct_desc_kind_name((fct_desc_kind)99) == NULL);
    CHECK(fct_desc_kind_parse(&k, "shape") == FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "'shape'");
    CHECK_EQ_INT(fct_desc_dim(FCT_DESC_D2, &p), p.d2_bins);
    CHECK_EQ_INT(fct_desc_dim(FCT_DESC_COMBO, &p),
                 fct_desc_dim(FCT_DESC_POLY, &p) + fct_desc_dim(FCT_DESC_D2, &p));
    const float a[3] = {1, 2, 3}, b[3] = {0, 4, 3};
    CHECK_NEAR(fct_desc_distance(FCT_DESC_POLY, a, b, 3), 3, 1e-6);
}

static int d2_of(float *out, const fct_mesh *m, const fct_desc_params *p)
{
    fct_desc_input in = {m, NULL, 0, NULL};
    return fct_desc_compute(out, 4096, FCT_DESC_D2, p, &in);
}

static double l1(const float *a, const float *b, uint32_t n)
{
    return fct_desc_distance(FCT_DESC_D2, a, b, n);
}

static void test_d2_invariance(void)
{
    fct_desc_params p;
    fct_desc_params_default(&p);
    if (getenv("FCT_SANITIZED")) p.d2_samples = 1u << 14;
    fct_mesh *m = NULL, *box = NULL;
    CHECK_EQ_INT(fct_gen_sphere(&m, 1, 24, 48), 0);
    CHECK_EQ_INT(fct_gen_box(&box, 1, 2, 3, 4), 0);
    static float a[4096], b[4096], c[4096], e[4096];
    int dim = d2_of(a, m, &p);
    CHECK_EQ_INT(dim, (int)p.d2_bins);
    if (dim <= 0) goto done;
    double s = 0;
    for (int i = 0; i < dim; i++) s += a[i];
    CHECK_NEAR(s, 1, 1e-5);
    /* same input, same vector */
    CHECK_EQ_INT(d2_of(b, m, &p), dim);
    CHECK(!memcmp(a, b, sizeof(float) * (size_t)dim));
    /* rotated, scaled, moved: the same points scaled, so nearly identical */
    double R[9], t[3] = {5, -2, 7}, ax[3] = {1, 2, 3};
    fct_rotation_axis_angle(R, ax, 0.7);
    fct_mesh_transform(m, R, 3.5, t);
    CHECK_EQ_INT(d2_of(b, m, &p), dim);
    CHECK(l1(a, b, (uint32_t)dim) < 1e-3);
    /* shuffled faces: another sample of the same distribution */
    CHECK_EQ_INT(fct_mesh_shuffle(m, 42), 0);
    CHECK_EQ_INT(d2_of(c, m, &p), dim);
    CHECK_EQ_INT(d2_of(e, box, &p), dim);
    double d_same = l1(a, c, (uint32_t)dim), d_other = l1(a, e, (uint32_t)dim);
    CHECK_MSG(d_same < 0.1 && d_other > 3 * d_same, "shuffled %g, box %g", d_same, d_other);
    /* a seed change is a different but close sample */
    p.seed++;
    CHECK_EQ_INT(d2_of(c, m, &p), dim);
    CHECK(l1(a, c, (uint32_t)dim) < 0.1);
    CHECK(fct_desc_compute(a, 3, FCT_DESC_D2, &p, &(fct_desc_input){m, NULL, 0, NULL}) ==
          FCT_ERR_LIMIT);
done:
    fct_mesh_free(m);
    fct_mesh_free(box);
}

FCT_TESTS(TEST(test_params_roundtrip), TEST(test_kinds), TEST(test_d2_invariance))
