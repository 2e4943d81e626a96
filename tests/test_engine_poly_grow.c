/* Region growing (engine/poly_grow.c): the base and mean rules, the
 * distance bound and the angle threshold at its ends. */
#include "facet_engine.h"
#include "fct_test.h"
#include "poly_test_util.h"

/* Largest angle (cosine) between a triangle's normal and its region's
 * normal, and whether every triangle passes the base-face test. */
static void region_spread(const run *r, double eps, double *min_cos_mean, int *base_ok)
{
    const fct_mesh *m = r->m;
    double mc = 1.0;
    int ok = 1;
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        double n[3], nb[3];
        for (int w = 0; w < 2; w++) {
            uint32_t tt = w ? r->v.region_base[r->v.tri_region[t]] : t;
            const double *a = m->positions + 3 * m->triangles[3 * tt];
            const double *b = m->positions + 3 * m->triangles[3 * tt + 1];
            const double *c = m->positions + 3 * m->triangles[3 * tt + 2];
            double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
            double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
            double *o = w ? nb : n;
            o[0] = u[1] * v[2] - u[2] * v[1];
            o[1] = u[2] * v[0] - u[0] * v[2];
            o[2] = u[0] * v[1] - u[1] * v[0];
            double l = sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
            for (int k = 0; k < 3; k++) o[k] /= l;
        }
        const double *rn = r->v.normal + 3 * r->v.tri_region[t];
        double d = n[0] * rn[0] + n[1] * rn[1] + n[2] * rn[2];
        if (d < mc) mc = d;
        if (n[0] * nb[0] + n[1] * nb[1] + n[2] * nb[2] < eps) ok = 0;
    }
    *min_cos_mean = mc;
    *base_ok = ok;
}

static void test_base_vs_mean_rule(void)
{
    double eps = 0.985;
    run a, b;
    fct_poly_opts o = opts_eps(eps);
    CHECK_EQ_INT(run_poly(&a, noisy_sphere(40, 80, 0.0, 1), &o), 0);
    o.rule = FCT_GROW_MEAN;
    CHECK_EQ_INT(run_poly(&b, noisy_sphere(40, 80, 0.0, 1), &o), 0);
    double ca, cb;
    int oka, okb;
    region_spread(&a, eps, &ca, &oka);
    region_spread(&b, eps, &cb, &okb);
    CHECK(oka);  /* base rule: every triangle within acos(eps) of its base */
    CHECK(!okb); /* mean rule: the reference drifts away from the base face */
    CHECK(a.rep.n_polygons != b.rep.n_polygons);
    check_partition(&b);
    CHECK(output_closed(&b.v));
    run_free(&a);
    run_free(&b);
}

static void test_distance_bound(void)
{
    /* A cylinder side at eps = 0 merges into one region without a bound;
     * with dist the regions stay within dist of their planes. */
    run a, b;
    fct_mesh *m = NULL;
    fct_poly_opts o = opts_eps(0.5);
    CHECK_EQ_INT(fct_gen_cylinder(&m, 1, 2, 64, 4), 0);
    CHECK_EQ_INT(run_poly(&a, m, &o), 0);
    o.dist = 0.01;
    CHECK_EQ_INT(fct_gen_cylinder(&m, 1, 2, 64, 4), 0);
    CHECK_EQ_INT(run_poly(&b, m, &o), 0);
    CHECK(b.rep.n_polygons > a.rep.n_polygons);
    CHECK(b.rep.plane_dist_max < a.rep.plane_dist_max);
    CHECK(b.rep.plane_dist_max < 0.03);
    check_partition(&b);
    CHECK(output_closed(&b.v));
    run_free(&a);
    run_free(&b);
    /* Relative: a fraction of the bounding-box diagonal (sqrt(12) here). */
    o.dist = 0.01 / sqrt(12.0);
    o.dist_relative = 1;
    CHECK_EQ_INT(fct_gen_cylinder(&m, 1, 2, 64, 4), 0);
    CHECK_EQ_INT(run_poly(&a, m, &o), 0);
    CHECK_NEAR(a.rep.dist, 0.01, 1e-12);
    run_free(&a);
}

/* Two triangles hinged on a shared edge, the second tilted so the cosine
 * between their normals is just above or just below eps: they form one
 * region exactly when the cosine is at least eps, for positive, zero and
 * negative eps, at unit size and at sizes whose squared cross products
 * leave double's normal range (growth's squared test and its exact
 * fallback), and with the second triangle seeding (order swapped). */
static void test_angle_threshold(void)
{
    const double epss[5] = {0.985, 0.905, 0.3, 0.0, -0.6};
    const double scales[3] = {1.0, 1e-80, 1e80};
    for (int ie = 0; ie < 5; ie++)
        for (int is = 0; is < 3; is++)
            for (int above = 0; above < 2; above++)
                for (int swap = 0; swap < 2; swap++) {
                    double eps = epss[ie];
                    /* 1e-7 in the angle moves the cosine by ~1e-7 sin: far beyond rounding. */
                    double phi = acos(eps) + (above ? -1e-7 : 1e-7);
                    double pos[12] = {0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -cos(phi), sin(phi)};
                    for (int k = 0; k < 12; k++) pos[k] *= scales[is];
                    uint32_t tri[6] = {0, 1, 2, 1, 0, 3};
                    if (swap) {
                        uint32_t t2[6] = {1, 0, 3, 0, 1, 2};
                        memcpy(tri, t2, sizeof tri);
                    }
                    fct_mesh *m = NULL;
                    CHECK_EQ_INT(fct_mesh_new_copy(&m, 4, pos, 2, NULL, tri, NULL), 0);
                    run r;
                    fct_poly_opts o = opts_eps(eps);
                    CHECK_EQ_INT(run_poly(&r, m, &o), 0);
                    CHECK_MSG(r.rep.n_polygons == (above ? 1u : 2u),
                              "eps %g scale %g cos %s eps (swap %d): %u polygons", eps, scales[is],
                              above ? "above" : "below", swap, r.rep.n_polygons);
                    run_free(&r);
                }
}

/* eps = -1 accepts every neighbour: each connected piece is one region.
 * Exactly opposite normals (a two-sided "pillow", rotated many ways) have a
 * cosine that rounds to a few ulps past -1; the squared test once refused
 * them, and a closed SHREC model came out in 5 regions. */
static void test_eps_minus_one(void)
{
    uint64_t rng = 5;
    int split = 0;
    for (int i = 0; i < 200; i++) {
        double pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
        for (int k = 0; k < 9; k++) pos[k] += 0.5 * (fct_rand_unit(&rng) - 0.5);
        double R[9], ax[3] = {fct_rand_unit(&rng) - 0.5, fct_rand_unit(&rng) - 0.5, 0.3};
        fct_rotation_axis_angle(R, ax, 6.28 * fct_rand_unit(&rng));
        const uint32_t tri[6] = {0, 1, 2, 0, 2, 1};
        fct_mesh *m = NULL;
        CHECK_EQ_INT(fct_mesh_new_copy(&m, 3, pos, 2, NULL, tri, NULL), 0);
        if (!m) continue;
        fct_mesh_transform(m, R, 1.0 + 1000 * fct_rand_unit(&rng), NULL);
        run r;
        fct_poly_opts o = opts_eps(-1.0);
        CHECK_EQ_INT(run_poly(&r, m, &o), 0);
        split += r.v.n_regions != 1;
        run_free(&r);
    }
    CHECK_MSG(split == 0, "%d of 200 pillows split at eps -1", split);
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_torus(&m, 2, 0.5, 24, 12), 0);
    if (m) {
        run r;
        fct_poly_opts o = opts_eps(-1.0);
        CHECK_EQ_INT(run_poly(&r, m, &o), 0);
        CHECK_EQ_INT(r.v.n_regions, 1);
        run_free(&r);
    }
}

FCT_TESTS(TEST(test_base_vs_mean_rule), TEST(test_distance_bound), TEST(test_eps_minus_one),
          TEST(test_angle_threshold))
