/* Bridging holes (engine/geom_bridge.c): many holes, random holes, and the
 * cell-indexed search against the plain one.  Every case is then clipped:
 * ring length - 2 triangles covering exactly the polygon's area. */
#include "fct_test.h"
#include "geom_internal.h"
#include "geom_test_util.h"

static poly P;

static void test_many_holes(void)
{
    memset(&P, 0, sizeof P);
    rect(&P, 0, 0, 10, 10, 1);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            rect(&P, 1 + 2.2 * i, 1 + 2.2 * j, 2 + 2.2 * i, 2.5 + 2.2 * j, (i + j) & 1);
    check_clip(&P, 1, "grid of 16 holes");
    /* holes sharing an x coordinate with the outer's vertices and each other */
    memset(&P, 0, sizeof P);
    rect(&P, 0, 0, 4, 4, 1);
    rect(&P, 1, 1, 2, 2, 1);
    rect(&P, 1, 2.5, 2, 3.5, 1);
    rect(&P, 2.5, 1, 3, 3, 0);
    check_clip(&P, 1, "aligned holes");
}

static void test_random_holes(void)
{
    uint64_t s = 2024;
    for (int round = 0; round < 40; round++) {
        int nh = random_holes_poly(&P, &s);
        char what[64];
        snprintf(what, sizeof what, "random holes round %d (%d holes)", round, nh);
        check_clip(&P, 1, what);
    }
}

/* The cell-indexed bridging (64 holes and more) gives the plain search's ring
 * where no two candidates tie, and a valid ring where they do (a regular
 * grid: equal x everywhere), whose ear clipping covers the plate's area. */
static void test_bridge_index(void)
{
    uint64_t s = 99;
    for (int round = 0; round < 6; round++) {
        int k = 3 + 4 * round, jitter = round % 3 != 2;
        uint32_t cap = 4 * (uint32_t)(k * k + 1);
        double *pts = malloc(sizeof(double) * 2 * cap);
        uint32_t *off = malloc(sizeof(uint32_t) * (uint32_t)(k * k + 2));
        uint32_t nl = perforated(pts, off, k, jitter, &s);
        uint32_t L = cap + 2 * (nl - 1);
        uint32_t *r1 = malloc(sizeof(uint32_t) * L), *r2 = malloc(sizeof(uint32_t) * L);
        uint32_t *tri = malloc(sizeof(uint32_t) * 3 * L);
        fcti_bridge_index_threshold(UINT32_MAX); /* plain */
        int n1 = fcti_bridge_holes(r1, pts, off, nl);
        fcti_bridge_index_threshold(1); /* cells, whatever the count */
        int n2 = fcti_bridge_holes(r2, pts, off, nl);
        int nt = fcti_earclip(tri, pts, off, nl);
        fcti_bridge_index_threshold(0);
        CHECK_EQ_INT(n1, (int)L);
        CHECK_EQ_INT(n2, (int)L);
        if (jitter && n1 == n2)
            CHECK_MSG(memcmp(r1, r2, sizeof(uint32_t) * L) == 0, "k %d: cells ring differs", k);
        /* every point once per loop visit, holes' points each n + 1 times in all */
        CHECK_EQ_INT(nt, (int)L - 2);
        double a = 0, want = 0;
        for (int t = 0; t < nt; t++)
            a += area2(pts, tri[3 * t], tri[3 * t + 1], tri[3 * t + 2]) / 2;
        for (uint32_t l = 0; l < nl; l++) {
            double sl = 0;
            for (uint32_t i = off[l]; i < off[l + 1]; i++) {
                uint32_t j = i + 1 == off[l + 1] ? off[l] : i + 1;
                sl += pts[2 * i] * pts[2 * j + 1] - pts[2 * j] * pts[2 * i + 1];
            }
            want += (l ? -1 : 1) * fabs(sl) / 2;
        }
        CHECK_MSG(fabs(a - want) < 1e-9 * want, "k %d jitter %d: clipped area %.12g, polygon %.12g",
                  k, jitter, a, want);
        free(pts), free(off), free(r1), free(r2), free(tri);
    }
    /* The random discs of test_random_holes through the cells path: the
     * clipping checks hold, and the ring is the plain one (ties could part
     * them; with this seed none does). */
    s = 2024;
    int same = 0;
    for (int round = 0; round < 40; round++) {
        int nh = random_holes_poly(&P, &s);
        uint32_t L = P.n + 2 * (P.n_loops - 1), r1[8192], r2[8192];
        fcti_bridge_index_threshold(UINT32_MAX);
        int n1 = fcti_bridge_holes(r1, P.pts, P.off, P.n_loops);
        fcti_bridge_index_threshold(1);
        int n2 = fcti_bridge_holes(r2, P.pts, P.off, P.n_loops);
        char what[64];
        snprintf(what, sizeof what, "cells: random holes round %d (%d holes)", round, nh);
        check_clip(&P, 1, what);
        fcti_bridge_index_threshold(0);
        CHECK(n1 == (int)L && n2 == (int)L);
        same += n1 == n2 && !memcmp(r1, r2, sizeof(uint32_t) * L);
    }
    CHECK_MSG(same == 40,
              "cells ring equal to the plain one in %d of 40 discs (all 40 with this seed)", same);
    /* Garbage through the cells path: 65-164 loops of 0-6 points on a coarse
     * lattice (ties, repeats, empty and crossing loops, holes outside):
     * indices in range, ring length n + 2 (non-empty holes), len - 2
     * triangles. */
    s = 4242;
    int bad = 0;
    for (int round = 0; round < 300; round++) {
        memset(&P, 0, sizeof P);
        int nl = 65 + (int)(fct_rand_next(&s) % 100), q = 1 + (int)(fct_rand_next(&s) % 8);
        uint32_t off[200], want = 0;
        double *pts = P.pts;
        uint32_t n = 0;
        for (int l = 0; l < nl; l++) {
            off[l] = n;
            int k = l ? (int)(fct_rand_next(&s) % 7) : 3 + (int)(fct_rand_next(&s) % 8);
            for (int i = 0; i < k; i++, n++) {
                int rep = n && fct_rand_next(&s) % 10 == 0;
                pts[2 * n] = rep ? pts[2 * n - 2] : (double)(fct_rand_next(&s) % (10u * q)) / q;
                pts[2 * n + 1] = rep ? pts[2 * n - 1] : (double)(fct_rand_next(&s) % (10u * q)) / q;
            }
            want += l && k ? (uint32_t)k + 2 : (uint32_t)k;
        }
        off[nl] = n;
        uint32_t ring[8192], tri[3 * 8192];
        fcti_bridge_index_threshold(1);
        int len = fcti_bridge_holes(ring, pts, off, (uint32_t)nl);
        int nt = fcti_earclip(tri, pts, off, (uint32_t)nl);
        fcti_bridge_index_threshold(0);
        bad += len != (int)want || nt != len - 2;
        for (int i = 0; i < len && len > 0; i++) bad += ring[i] >= n;
        for (int i = 0; i < 3 * nt && nt > 0; i++) bad += tri[i] >= n;
    }
    CHECK_EQ_INT(bad, 0);
}

FCT_TESTS(TEST(test_many_holes), TEST(test_random_holes), TEST(test_bridge_index))
