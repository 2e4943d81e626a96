/* The polygon-size signature and the poly / combo descriptors on generated
 * solids whose polygons are known. */
#include "facet_descriptor.h"
#include "fct_test.h"

static fct_polygonization *polygonize(const fct_mesh *m, fct_halfedge **he, double eps)
{
    fct_polygonization *p = NULL;
    fct_poly_opts o;
    fct_poly_opts_default(&o);
    o.eps = eps;
    if (fct_halfedge_new(he, m) || fct_poly_new(&p, m, *he, &o)) return NULL;
    return p;
}

/* A 1 x 2 x 3 box: six rectangles.  Largest: the two 2 x 3 sides (share
 * 6/22 each), compactness 4 pi 6 / 10^2, elongation 1 - 2/3 (a rectangle's
 * variances along its sides are L^2/12, so sqrt(l2/l1) = short/long). */
static void test_signature_box(void)
{
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    CHECK_EQ_INT(fct_gen_box(&m, 1, 2, 3, 3), 0);
    fct_polygonization *p = polygonize(m, &he, 0.985);
    CHECK(p != NULL);
    if (!p) goto done;
    fct_sig_polygon s[8];
    CHECK_EQ_INT(fct_desc_signature(NULL, 0, p), 6);
    CHECK_EQ_INT(fct_desc_signature(s, 8, p), 6);
    double sum = 0;
    for (int i = 0; i < 6; i++) {
        sum += s[i].area_share;
        CHECK_EQ_INT(s[i].rank, i);
        if (i) CHECK(s[i].area <= s[i - 1].area);
        CHECK_EQ_INT(s[i].n_holes, 0);
        CHECK_EQ_INT(s[i].n_triangles, 18);
        CHECK(s[i].n_vertices >= 4);
    }
    CHECK_NEAR(sum, 1, 1e-12);
    CHECK_NEAR(s[0].area, 6, 1e-9);
    CHECK_NEAR(s[0].area_share, 6.0 / 22, 1e-12);
    CHECK_NEAR(s[0].perimeter, 10, 1e-9);
    CHECK_NEAR(s[0].compactness, 4 * M_PI * 6 / 100, 1e-9);
    CHECK_NEAR(s[0].elongation, 1 - 2.0 / 3, 1e-9);
    CHECK_NEAR(fabs(s[0].normal[0]), 1, 1e-12); /* the 2 x 3 sides face x */
    CHECK_NEAR(fabs(s[0].centroid[0]), 0.5, 1e-12);
    CHECK_NEAR(s[5].area, 2, 1e-9); /* 1 x 2 */
    CHECK_NEAR(s[5].elongation, 0.5, 1e-9);
    /* a short buffer gets the largest ones */
    fct_sig_polygon two[2];
    CHECK_EQ_INT(fct_desc_signature(two, 2, p), 6);
    CHECK(two[0].region == s[0].region && two[1].region == s[1].region);
done:
    fct_poly_free(p);
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

/* The first k of a short buffer are the first k of the full order (the
 * partial selection path), on a sphere with hundreds of polygons. */
static void test_signature_partial(void)
{
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    CHECK_EQ_INT(fct_gen_sphere(&m, 1, 24, 48), 0);
    CHECK_EQ_INT(fct_mesh_shuffle(m, 3), 0);
    fct_polygonization *p = polygonize(m, &he, 0.985);
    uint32_t R = p ? fct_desc_signature(NULL, 0, p) : 0;
    CHECK(R > 100);
    fct_sig_polygon *all = calloc(R + 1, sizeof *all);
    fct_sig_polygon some[37];
    if (R > 100 && all) {
        CHECK_EQ_INT(fct_desc_signature(all, R, p), R);
        for (uint32_t i = 1; i < R; i++)
            CHECK(all[i].area < all[i - 1].area ||
                  (all[i].area == all[i - 1].area && all[i].region > all[i - 1].region));
        for (uint32_t k = 1; k <= 37; k += 12) {
            CHECK_EQ_INT(fct_desc_signature(some, k, p), R);
            for (uint32_t i = 0; i < k; i++) CHECK_EQ_INT(some[i].region, all[i].region);
        }
    }
    free(all);
    fct_poly_free(p);
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

static int describe(float *out, fct_desc_kind k, const fct_desc_params *prm, const fct_mesh *m)
{
    fct_halfedge *he = NULL;
    fct_polygonization *poly[FCT_DESC_MAX_EPS] = {0};
    int rc = fct_halfedge_new(&he, m);
    for (uint32_t e = 0; rc == 0 && e < prm->n_eps; e++) {
        fct_poly_opts o;
        fct_poly_opts_default(&o);
        o.eps = prm->eps[e];
        rc = fct_poly_new(&poly[e], m, he, &o);
    }
    fct_desc_input in = {m, he, prm->n_eps, (const fct_polygonization *const *)poly};
    if (rc == 0) rc = fct_desc_compute(out, 2048, k, prm, &in);
    for (uint32_t e = 0; e < prm->n_eps; e++) fct_poly_free(poly[e]);
    fct_halfedge_free(he);
    return rc;
}

/* Rotating, scaling, moving (and with `shuffle` re-ordering) mesh m moves
 * its vector much less (below `ratio` of the distance) than changing it for
 * `other`; the same input gives the same vector.  Consumes m. */
static void check_invariance(const fct_desc_params *prm, fct_desc_kind k, fct_mesh *m,
                             const fct_mesh *other, int shuffle, double ratio)
{
    static float a[2048], b[2048], c[2048], d[2048];
    int dim = describe(a, k, prm, m);
    CHECK_EQ_INT(dim, (int)fct_desc_dim(k, prm));
    if (dim <= 0) goto done;
    CHECK_EQ_INT(describe(b, k, prm, m), dim);
    CHECK(!memcmp(a, b, sizeof(float) * (size_t)dim));
    double R[9], t[3] = {1, 2, 3}, ax[3] = {0.3, -1, 0.5};
    fct_rotation_axis_angle(R, ax, 1.1);
    fct_mesh_transform(m, R, 0.25, t);
    if (shuffle) CHECK_EQ_INT(fct_mesh_shuffle(m, 7), 0);
    CHECK_EQ_INT(describe(c, k, prm, m), dim);
    CHECK_EQ_INT(describe(d, k, prm, other), dim);
    double same = fct_desc_distance(k, a, c, (uint32_t)dim);
    double diff = fct_desc_distance(k, a, d, (uint32_t)dim);
    CHECK_MSG(same < ratio * diff,
              "%s smooth %u rule %u taubin %u shuffle %d: moved copy %g, other %g",
              fct_desc_kind_name(k), (unsigned)prm->smooth, (unsigned)prm->rule,
              (unsigned)prm->taubin, shuffle, same, diff);
done:
    fct_mesh_free(m);
}

/* Rigid motion of a faceted cylinder against a cone, and a shuffled box
 * against the same cone.  A shuffled cylinder is not checked: its side has
 * no preferred strip partition, so face order legitimately moves it (the
 * camel below checks re-ordering on a real model). */
static void generated_case(const fct_desc_params *p, fct_desc_kind k)
{
    fct_mesh *cyl = NULL, *cone = NULL, *box = NULL;
    uint32_t sl = getenv("FCT_SANITIZED") ? 24 : 48;
    CHECK_EQ_INT(fct_gen_cylinder(&cyl, 1, 3, sl, 6), 0);
    CHECK_EQ_INT(fct_gen_cone(&cone, 1, 3, sl, 6), 0);
    CHECK_EQ_INT(fct_gen_box(&box, 1, 2, 3, 6), 0);
    if (cyl && cone && box) {
        check_invariance(p, k, cyl, cone, 0, 0.2);
        check_invariance(p, k, box, cone, 1, 0.2);
    } else {
        fct_mesh_free(cyl);
        fct_mesh_free(box);
    }
    fct_mesh_free(cone);
}

static void test_poly_invariance(void)
{
    fct_desc_params p;
    fct_desc_params_default(&p);
    if (getenv("FCT_SANITIZED")) p.d2_samples = 1u << 14;
    generated_case(&p, FCT_DESC_POLY);
    generated_case(&p, FCT_DESC_COMBO);
    p.smooth = 0; /* paper-mode polygonizations from the input */
    p.rule = 0;
    p.taubin = 0;
    generated_case(&p, FCT_DESC_POLY);
    p.smooth = 10; /* engine filtering only */
    p.rule = 1;
    generated_case(&p, FCT_DESC_POLY);
}

/* A real model (CGAL's camel, ~20k faces) re-ordered, against the elephant,
 * another quadruped: the re-ordered copy must stay at most half as far. */
static void test_poly_invariance_real(void)
{
    const char *dir = fct_t_shared_data();
    if (!dir) FCT_SKIP("no shared data");
    if (getenv("FCT_SANITIZED")) FCT_SKIP("large meshes under sanitizers");
    char pa[4096], pb[4096];
    snprintf(pa, sizeof pa, "%s/cgal/camel.off", dir);
    snprintf(pb, sizeof pb, "%s/cgal/elephant.off", dir);
    if (!fct_t_data_file(pa) || !fct_t_data_file(pb)) FCT_SKIP("camel or elephant absent");
    fct_desc_params p;
    fct_desc_params_default(&p);
    for (int mode = 0; mode < 3; mode++) {
        fct_mesh *a = NULL, *b = NULL;
        if (fct_mesh_read(&a, pa, FCT_FMT_AUTO) || fct_mesh_read(&b, pb, FCT_FMT_AUTO)) {
            CHECK_MSG(0, "camel/elephant: %s", fct_last_error());
            fct_mesh_free(a);
            fct_mesh_free(b);
            return;
        }
        if (mode == 1) p.smooth = 10, p.rule = 1, p.taubin = 0;
        if (mode == 2) p.smooth = 0, p.rule = 0, p.taubin = 0;
        check_invariance(&p, FCT_DESC_POLY, a, b, 1, 0.5);
        fct_mesh_free(b);
    }
}

/* Scale-free results keep their bits under scaling by a power of two (the
 * scaling itself is exact), up to the ends of the coordinate range: at
 * 2^150 the d2 distances overflowed their floats, at 2^320 d2 failed with
 * "mesh has no area" and the elongations were NaN. */
static void scaled_case(const fct_desc_params *prm, const fct_mesh *orig, const char *what)
{
    static float a[2048], b[2048];
    static fct_sig_polygon sa[64], sb[64];
    const fct_desc_kind kinds[3] = {FCT_DESC_POLY, FCT_DESC_D2, FCT_DESC_COMBO};
    const double scales[4] = {0x1p150, 0x1p-150, 0x1p320, 0x1p-320};
    for (int is = 0; is < 4; is++) {
        fct_mesh *m = NULL;
        CHECK_EQ_INT(fct_mesh_new_copy(&m, orig->n_vertices, orig->positions, orig->n_triangles,
                                       NULL, orig->triangles, NULL),
                     0);
        if (!m) return;
        fct_mesh_transform(m, NULL, scales[is], NULL);
        for (int k = 0; k < 3; k++) {
            int da = describe(a, kinds[k], prm, orig), db = describe(b, kinds[k], prm, m);
            CHECK_MSG(da > 0 && da == db && !memcmp(a, b, sizeof(float) * (size_t)da),
                      "%s %s at scale %a: %d / %d, %s", what, fct_desc_kind_name(kinds[k]),
                      scales[is], da, db, da > 0 && db > 0 ? "vectors differ" : fct_last_error());
        }
        fct_halfedge *ha = NULL, *hb = NULL;
        fct_polygonization *pa = polygonize(orig, &ha, 0.945), *pb = polygonize(m, &hb, 0.945);
        CHECK(pa && pb);
        if (pa && pb) {
            uint32_t na = fct_desc_signature(sa, 64, pa), nb = fct_desc_signature(sb, 64, pb);
            CHECK_EQ_INT(na, nb);
            for (uint32_t i = 0; i < na && i < 64 && i < nb; i++)
                CHECK_MSG(sa[i].region == sb[i].region && sa[i].compactness == sb[i].compactness &&
                              sa[i].elongation == sb[i].elongation &&
                              sa[i].area_share == sb[i].area_share,
                          "%s signature %u at scale %a: elongation %.17g / %.17g", what, i,
                          scales[is], sa[i].elongation, sb[i].elongation);
        }
        fct_poly_free(pa);
        fct_poly_free(pb);
        fct_halfedge_free(ha);
        fct_halfedge_free(hb);
        fct_mesh_free(m);
    }
}

static void test_power_of_two_scales(void)
{
    fct_desc_params p;
    fct_desc_params_default(&p);
    if (getenv("FCT_SANITIZED")) p.d2_samples = 1u << 14;
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_cylinder(&m, 1, 3, 24, 6), 0);
    if (m) scaled_case(&p, m, "cylinder");
    fct_mesh_free(m);
    m = NULL;
    const char *dir = fct_t_shared_data();
    if (!dir || getenv("FCT_SANITIZED")) return;
    char path[4096];
    snprintf(path, sizeof path, "%s/cgal/camel.off", dir);
    if (fct_mesh_read(&m, path, FCT_FMT_AUTO)) return;
    scaled_case(&p, m, "camel");
    fct_mesh_free(m);
}

static void test_poly_input_checks(void)
{
    fct_desc_params p;
    fct_desc_params_default(&p);
    p.smooth = 0;
    p.rule = 0;
    p.taubin = 0;
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    CHECK_EQ_INT(fct_gen_box(&m, 1, 1, 1, 2), 0);
    fct_polygonization *one = polygonize(m, &he, 0.985);
    const fct_polygonization *arr[1] = {one};
    fct_desc_input in = {m, he, 1, arr};
    static float out[2048];
    CHECK(fct_desc_compute(out, 2048, FCT_DESC_POLY, &p, &in) == FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "expect 3");
    p.n_eps = 1;
    int dim = fct_desc_compute(out, 2048, FCT_DESC_POLY, &p, &in);
    CHECK_EQ_INT(dim, (int)fct_desc_dim(FCT_DESC_POLY, &p));
    CHECK(fct_desc_compute(out, 5, FCT_DESC_POLY, &p, &in) == FCT_ERR_LIMIT);
    /* A polygonization at another eps, or of another mesh, is refused, not
     * turned into a vector. */
    p.eps[0] = 0.5;
    CHECK_EQ_INT(fct_desc_compute(out, 2048, FCT_DESC_POLY, &p, &in), FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "at eps 0.985, parameters expect 0.5");
    p.eps[0] = 0.985;
    fct_mesh *m2 = NULL;
    CHECK_EQ_INT(fct_gen_box(&m2, 1, 1, 1, 2), 0);
    fct_desc_input other = {m2, NULL, 1, arr};
    CHECK_EQ_INT(fct_desc_compute(out, 2048, FCT_DESC_POLY, &p, &other), FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "of another mesh");
    fct_mesh_free(m2);
    /* One declared, no array: said so (it read "1 given, parameters expect 1"). */
    fct_desc_input no_array = {m, he, 1, NULL};
    CHECK_EQ_INT(fct_desc_compute(out, 2048, FCT_DESC_POLY, &p, &no_array), FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "1 polygonizations declared but no array given");
    /* Parameters out of range are refused before anything is written.  A
     * d2_bins that wrapped the combo dimension to 10 once let the poly
     * blocks write 282 floats into a 10-float buffer (ASan); 40 thresholds
     * read past eps[8]. */
    fct_desc_params bad;
    fct_desc_params_default(&bad);
    bad.d2_bins = 0u - 282u + 10u;
    CHECK_EQ_INT(fct_desc_dim(FCT_DESC_COMBO, &bad), 0);
    float *small = malloc(10 * sizeof *small);
    CHECK_EQ_INT(
        fct_desc_compute(small, 10, FCT_DESC_COMBO, &bad, &(fct_desc_input){m, NULL, 0, NULL}),
        FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "d2_bins");
    free(small);
    fct_desc_params_default(&bad);
    bad.n_eps = 40;
    CHECK_EQ_INT(fct_desc_compute(out, 2048, FCT_DESC_POLY, &bad, &in), FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "40 thresholds");
    fct_desc_params_default(&bad);
    bad.d2_bins = 0;
    CHECK_EQ_INT(fct_desc_compute(out, 2048, FCT_DESC_D2, &bad, &in), FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "d2_bins 0");
    fct_desc_params_default(&bad);
    bad.rule = 5;
    CHECK_EQ_INT(fct_desc_params_check(&bad), FCT_ERR_INVALID);
    bad.rule = 1;
    bad.eps[1] = bad.eps[2] = NAN;
    CHECK_EQ_INT(fct_desc_params_check(&bad), FCT_ERR_INVALID);
    bad.eps[1] = 0.945, bad.eps[2] = 0.945;
    CHECK_EQ_INT(fct_desc_params_check(&bad), FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "given twice");
    CHECK(fct_desc_params_parse(&bad, "eps=0.9,0.9") == FCT_ERR_PARSE);
    fct_desc_params_default(&bad);
    CHECK_EQ_INT(fct_desc_params_check(&bad), 0);
    fct_desc_params_default(&p); /* own polygonizations: poly[] not needed, he optional */
    fct_desc_input bare = {m, NULL, 0, NULL};
    CHECK_EQ_INT(fct_desc_compute(out, 2048, FCT_DESC_POLY, &p, &bare),
                 (int)fct_desc_dim(FCT_DESC_POLY, &p));
    fct_poly_free(one);
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

FCT_TESTS(TEST(test_signature_box), TEST(test_signature_partial), TEST(test_poly_invariance),
          TEST(test_poly_invariance_real), TEST(test_power_of_two_scales),
          TEST(test_poly_input_checks))
