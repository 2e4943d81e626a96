/* Ear clipping of polygons with holes (engine/geom_earclip.c): every case
 * gives ring length - 2 triangles, counter-clockwise, covering exactly the
 * polygon's area, with every non-degenerate triangle inside the polygon. */
#include "fct_test.h"
#include "geom_internal.h"
#include "geom_test_util.h"

static poly P;

static void test_square_and_hole(void)
{
    memset(&P, 0, sizeof P);
    rect(&P, 0, 0, 1, 1, 1);
    check_clip(&P, 1, "square");
    memset(&P, 0, sizeof P);
    rect(&P, 0, 0, 3, 3, 0); /* clockwise outer: any orientation is accepted */
    rect(&P, 1, 1, 2, 2, 1);
    check_clip(&P, 1, "square with hole");
    uint32_t ring[16];
    int len = fcti_bridge_holes(ring, P.pts, P.off, P.n_loops);
    CHECK_EQ_INT(len, 10);
    int seen[8] = {0};
    for (int i = 0; i < len; i++) seen[ring[i]]++;
    for (int i = 0; i < 8; i++) CHECK(seen[i] >= 1);
    /* ring runs counter-clockwise */
    double s = 0;
    for (int i = 0; i < len; i++) {
        uint32_t a = ring[i], b = ring[(i + 1) % len];
        s += P.pts[2 * a] * P.pts[2 * b + 1] - P.pts[2 * b] * P.pts[2 * a + 1];
    }
    CHECK_NEAR(s / 2, 8, 1e-12);
}

static void test_l_and_comb(void)
{
    memset(&P, 0, sizeof P);
    begin_loop(&P);
    add_pt(&P, 0, 0), add_pt(&P, 2, 0), add_pt(&P, 2, 1), add_pt(&P, 1, 1), add_pt(&P, 1, 2),
        add_pt(&P, 0, 2);
    check_clip(&P, 1, "L shape");
    memset(&P, 0, sizeof P);
    begin_loop(&P);
    int teeth = 200;
    add_pt(&P, 0, 0);
    add_pt(&P, teeth, 0);
    for (int i = teeth; i > 0; i--) {
        add_pt(&P, i, 5);
        add_pt(&P, i - 0.5, 5);
        add_pt(&P, i - 0.5, 1);
        add_pt(&P, i - 1, 1);
    }
    check_clip(&P, 1, "comb");
}

static void test_collinear_repeated(void)
{
    memset(&P, 0, sizeof P);
    begin_loop(&P);
    for (int i = 0; i < 10; i++) add_pt(&P, i, 0);
    for (int i = 0; i < 10; i++) add_pt(&P, 10, i);
    add_pt(&P, 10, 10);
    add_pt(&P, 10, 10); /* repeated */
    for (int i = 10; i > 0; i--) add_pt(&P, i, 10);
    for (int i = 10; i > 0; i--) add_pt(&P, 0, i);
    check_clip(&P, 1, "collinear runs");
    memset(&P, 0, sizeof P);
    begin_loop(&P);
    for (int i = 0; i < 50; i++) add_pt(&P, i, 2 * i); /* zero area: must still terminate */
    check_clip(&P, 0, "all collinear");
    memset(&P, 0, sizeof P);
    begin_loop(&P);
    for (int i = 0; i < 20; i++) add_pt(&P, 1, 1); /* one point repeated */
    check_clip(&P, 0, "one point");
}

static void test_pinched(void)
{
    /* Two squares touching at (1,1), walked as one loop through it twice. */
    memset(&P, 0, sizeof P);
    begin_loop(&P);
    add_pt(&P, 0, 0), add_pt(&P, 1, 0), add_pt(&P, 1, 1), add_pt(&P, 2, 1), add_pt(&P, 2, 2);
    add_pt(&P, 1, 2), add_pt(&P, 1, 1), add_pt(&P, 0, 1);
    check_clip(&P, 1, "pinched");
    /* A hole touching the outer boundary at a vertex. */
    memset(&P, 0, sizeof P);
    rect(&P, 0, 0, 4, 4, 1);
    begin_loop(&P);
    add_pt(&P, 4, 2), add_pt(&P, 2, 1), add_pt(&P, 2, 3);
    check_clip(&P, 1, "hole touching outer");
}

static void test_self_intersecting_terminates(void)
{
    memset(&P, 0, sizeof P);
    begin_loop(&P);
    add_pt(&P, 0, 0), add_pt(&P, 1, 1), add_pt(&P, 1, 0), add_pt(&P, 0, 1); /* bow tie */
    check_clip(&P, 0, "bow tie");
    memset(&P, 0, sizeof P);
    begin_loop(&P);
    for (int i = 0; i < 5; i++)
        add_pt(&P, cos(i * 4 * M_PI / 5), sin(i * 4 * M_PI / 5)); /* pentagram */
    check_clip(&P, 0, "pentagram");
}

/* The ear test's cell grid (rings of 4096 and more) and its z order give
 * the same triangles: they only choose which vertices to try. */
static void test_clip_grid_same(void)
{
    uint64_t s = 5;
    int same = 0, cases = 0;
    for (int round = 0; round < 8; round++) {
        int k = 4 + 5 * round, jitter = round % 2;
        uint32_t cap = 4 * (uint32_t)(k * k + 1);
        double *pts = malloc(sizeof(double) * 2 * cap);
        uint32_t *off = malloc(sizeof(uint32_t) * (uint32_t)(k * k + 2));
        uint32_t nl = perforated(pts, off, k, jitter, &s);
        uint32_t L = cap + 2 * (nl - 1);
        uint32_t *t1 = malloc(sizeof(uint32_t) * 3 * L), *t2 = malloc(sizeof(uint32_t) * 3 * L);
        fcti_earclip_grid_threshold(UINT32_MAX); /* z order */
        int n1 = fcti_earclip(t1, pts, off, nl);
        fcti_earclip_grid_threshold(16); /* the grid */
        int n2 = fcti_earclip(t2, pts, off, nl);
        fcti_earclip_grid_threshold(0);
        cases++;
        same += n1 == n2 && n1 > 0 && !memcmp(t1, t2, sizeof(uint32_t) * 3 * (size_t)n1);
        free(pts), free(off), free(t1), free(t2);
    }
    for (int round = 0; round < 40; round++) {
        random_holes_poly(&P, &s);
        uint32_t L = P.n + 2 * (P.n_loops - 1), t1[3 * 8192], t2[3 * 8192];
        fcti_earclip_grid_threshold(UINT32_MAX);
        int n1 = fcti_earclip(t1, P.pts, P.off, P.n_loops);
        fcti_earclip_grid_threshold(16);
        int n2 = fcti_earclip(t2, P.pts, P.off, P.n_loops);
        char what[64];
        snprintf(what, sizeof what, "grid: random holes round %d", round);
        check_clip(&P, 1, what);
        fcti_earclip_grid_threshold(0);
        cases++;
        same += n1 == n2 && n1 == (int)L - 2 && !memcmp(t1, t2, sizeof(uint32_t) * 3 * (size_t)n1);
    }
    CHECK_MSG(same == cases, "grid and z order agree on %d of %d polygons", same, cases);
}

static void test_large_star(void)
{
    memset(&P, 0, sizeof P);
    begin_loop(&P);
    uint64_t s = 7;
    int n = 4000;
    for (int i = 0; i < n; i++) {
        double r = 1 + 0.8 * fct_rand_unit(&s), a = 2 * M_PI * i / n;
        add_pt(&P, r * cos(a), r * sin(a));
    }
    begin_loop(&P);
    for (int i = 0; i < 500; i++) {
        double a = -2 * M_PI * i / 500;
        add_pt(&P, 0.5 * cos(a), 0.5 * sin(a));
    }
    double t0 = fct_time_now();
    check_clip(&P, 1, "star with hole");
    CHECK_MSG(fct_time_now() - t0 < 10, "took %.1f s", fct_time_now() - t0);
}

/* Triangles of height <= 1e-12 of their longest side (as facetdb check
 * counts degenerate faces) among nt triangles. */
static int slivers(const double *pts, const uint32_t *tri, int nt)
{
    int n = 0;
    for (int t = 0; t < nt; t++) {
        const uint32_t *v = tri + 3 * t;
        double l = 0;
        for (int e = 0; e < 3; e++) {
            double dx = pts[2 * v[(e + 1) % 3]] - pts[2 * v[e]];
            double dy = pts[2 * v[(e + 1) % 3] + 1] - pts[2 * v[e] + 1];
            if (dx * dx + dy * dy > l) l = dx * dx + dy * dy;
        }
        double a = area2(pts, v[0], v[1], v[2]);
        n += a * a <= 1e-24 * l * l;
    }
    return n;
}

/* Collinear runs of boundary points (a flat face's boundary on a grid, the
 * common case on CAD-like models) are joined to the polygon's other points,
 * not cut off as zero-area ears: a square with k points on each side, the
 * same with noise of 1e-15 across its sides (as vertex placement leaves
 * them), an L with points along its edges, and a square hole in a square,
 * both with points on their sides. */
static void test_collinear_runs_no_slivers(void)
{
    for (int k = 1; k <= 40; k += 13)
        for (int noisy = 0; noisy < 2; noisy++) {
            memset(&P, 0, sizeof P);
            begin_loop(&P);
            uint64_t s = 5;
            for (int side = 0; side < 4; side++)
                for (int i = 0; i <= k; i++) {
                    double t = (double)i / (k + 1),
                           e = noisy ? 1e-15 * (fct_rand_unit(&s) - 0.5) : 0;
                    double x = side == 0 ? t : side == 1 ? 1 + e : side == 2 ? 1 - t : e;
                    double y = side == 0 ? e : side == 1 ? t : side == 2 ? 1 + e : 1 - t;
                    add_pt(&P, x, y);
                }
            char what[64];
            snprintf(what, sizeof what, "square, %d points a side%s", k, noisy ? ", noisy" : "");
            check_clip(&P, 1, what);
            uint32_t tri[3 * 512];
            int nt = fcti_earclip(tri, P.pts, P.off, P.n_loops);
            CHECK_MSG(slivers(P.pts, tri, nt) == 0, "%s: %d slivers", what,
                      slivers(P.pts, tri, nt));
        }
    memset(&P, 0, sizeof P);
    begin_loop(&P);
    for (int i = 0; i < 20; i++) add_pt(&P, i, 0);
    for (int i = 0; i < 10; i++) add_pt(&P, 20, i);
    for (int i = 20; i > 10; i--) add_pt(&P, i, 10);
    for (int i = 10; i < 20; i++) add_pt(&P, 10, i);
    for (int i = 10; i > 0; i--) add_pt(&P, i, 20);
    for (int i = 20; i > 0; i--) add_pt(&P, 0, i);
    check_clip(&P, 1, "L with collinear edges");
    uint32_t tri[3 * 512];
    int nt = fcti_earclip(tri, P.pts, P.off, P.n_loops);
    CHECK_MSG(slivers(P.pts, tri, nt) == 0, "L: %d slivers", slivers(P.pts, tri, nt));
    memset(&P, 0, sizeof P);
    begin_loop(&P);
    for (int i = 0; i < 12; i++) add_pt(&P, i, 0);
    for (int i = 0; i < 12; i++) add_pt(&P, 12, i);
    for (int i = 12; i > 0; i--) add_pt(&P, i, 12);
    for (int i = 12; i > 0; i--) add_pt(&P, 0, i);
    begin_loop(&P); /* the hole, clockwise */
    for (int i = 4; i < 8; i++) add_pt(&P, 4, i);
    for (int i = 4; i < 8; i++) add_pt(&P, i, 8);
    for (int i = 8; i > 4; i--) add_pt(&P, 8, i);
    for (int i = 8; i > 4; i--) add_pt(&P, i, 4);
    check_clip(&P, 1, "square hole, collinear sides");
    nt = fcti_earclip(tri, P.pts, P.off, P.n_loops);
    CHECK_MSG(slivers(P.pts, tri, nt) == 0, "square hole: %d slivers", slivers(P.pts, tri, nt));
}

/* A ring walking the same square 2000 times (a garbage face) still gives
 * ring length - 2 triangles;
 * the ear tests' work cap keeps it near linear (bench, not timed here). */
static void test_ring_overlapping_itself(void)
{
    memset(&P, 0, sizeof P);
    begin_loop(&P);
    for (int k = 0; k < 2000; k++)
        add_pt(&P, 0, 0), add_pt(&P, 1, 0), add_pt(&P, 1, 1), add_pt(&P, 0, 1);
    check_clip(&P, 0, "square walked 2000 times");
}

FCT_TESTS(TEST(test_square_and_hole), TEST(test_l_and_comb), TEST(test_collinear_repeated),
          TEST(test_pinched), TEST(test_self_intersecting_terminates), TEST(test_clip_grid_same),
          TEST(test_large_star), TEST(test_collinear_runs_no_slivers),
          TEST(test_ring_overlapping_itself))
