/* Ear clipping of long rings, where fcti_earclip tests ears against a
 * z-order index of the ring: on large degenerate rings (snapped to a grid,
 * repeated and collinear points, pinches, self-intersections, holes, a NaN)
 * it must give exactly the triangles of the plain rule (every remaining ring
 * position checked), written out here as the reference, and always ring
 * length - 2 of them. */
#include "fct_test.h"
#include "geom_internal.h"

static double orient(const double *p, uint32_t a, uint32_t b, uint32_t c)
{
    return (p[2 * b] - p[2 * a]) * (p[2 * c + 1] - p[2 * a + 1]) -
           (p[2 * b + 1] - p[2 * a + 1]) * (p[2 * c] - p[2 * a]);
}

static int same(const double *p, uint32_t a, uint32_t b)
{
    return p[2 * a] == p[2 * b] && p[2 * a + 1] == p[2 * b + 1];
}

/* A straight corner: a, i, c distinct and in that order on a line, within
 * a height of 1e-9 of |ac|. */
static int straight(const double *p, uint32_t a, uint32_t i, uint32_t c, double cr)
{
    double ux = p[2 * i] - p[2 * a], uy = p[2 * i + 1] - p[2 * a + 1];
    double vx = p[2 * c] - p[2 * i], vy = p[2 * c + 1] - p[2 * i + 1];
    double wx = p[2 * c] - p[2 * a], wy = p[2 * c + 1] - p[2 * a + 1];
    return ux * vx + uy * vy > 0 && cr * cr <= 1e-18 * (wx * wx + wy * wy) * (wx * wx + wy * wy);
}

/* The clipping rule of engine/geom_earclip.c with a full scan per ear test:
 * first corner from `cur` (the last clip's successor; on rings of 4096 or
 * more the corner after it) that is zero-area or a convex ear no non-convex
 * ring point lies inside or on (points at a corner's position excepted) and
 * not straight; else the first straight one of those (looking on past it
 * within a budget of 8 L + 64 steps in all); none: the most convex corner.
 * Returns the triangle count. */
static int reference_clip(uint32_t *tri, const double *p, const uint32_t *off, uint32_t n_loops)
{
    uint32_t cap = off[n_loops] + 2 * (n_loops - 1);
    uint32_t *ring = malloc(3 * sizeof(uint32_t) * cap), *nx = ring + cap, *pv = ring + 2 * cap;
    int len = fcti_bridge_holes(ring, p, off, n_loops), k = 0;
    if (len < 3) {
        free(ring);
        return len < 0 ? len : 0;
    }
    uint32_t L = (uint32_t)len, left = L, cur = 0;
    size_t budget = 8 * (size_t)L + 64; /* steps spent looking past straight corners */
    for (uint32_t i = 0; i < L; i++) nx[i] = (i + 1) % L, pv[i] = (i + L - 1) % L;
    while (left > 3) {
        uint32_t found = UINT32_MAX, flat = UINT32_MAX, i = cur;
        for (uint32_t s = 0; s < left && found == UINT32_MAX; s++, i = nx[i]) {
            if (flat != UINT32_MAX) {
                if (!budget) break;
                budget--;
            }
            uint32_t a = pv[i], c = nx[i];
            double cr = orient(p, ring[a], ring[i], ring[c]);
            int is_flat = straight(p, ring[a], ring[i], ring[c], cr);
            if (cr == 0 && is_flat && flat == UINT32_MAX) flat = i;
            if (cr == 0 && !is_flat) found = i;
            if (!(cr > 0)) continue;
            int ear = 1;
            for (uint32_t q = nx[c]; q != a && ear; q = nx[q]) {
                uint32_t pq = ring[q];
                if (same(p, pq, ring[a]) || same(p, pq, ring[i]) || same(p, pq, ring[c])) continue;
                if (orient(p, ring[pv[q]], pq, ring[nx[q]]) > 0) continue;
                if (orient(p, ring[a], ring[i], pq) >= 0 && orient(p, ring[i], ring[c], pq) >= 0 &&
                    orient(p, ring[c], ring[a], pq) >= 0)
                    ear = 0;
            }
            if (ear && !is_flat) found = i;
            if (ear && is_flat && flat == UINT32_MAX) flat = i;
        }
        if (found == UINT32_MAX) found = flat;
        if (found == UINT32_MAX) {
            double best = -INFINITY;
            i = cur;
            for (uint32_t s = 0; s < left; s++, i = nx[i]) {
                double cr = orient(p, ring[pv[i]], ring[i], ring[nx[i]]);
                if (cr > best || found == UINT32_MAX) best = cr, found = i;
            }
        }
        uint32_t a = pv[found], c = nx[found];
        tri[3 * k] = ring[a], tri[3 * k + 1] = ring[found], tri[3 * k + 2] = ring[c];
        k++;
        nx[a] = c, pv[c] = a, left--, cur = L >= 4096 ? nx[c] : c; /* ZIGZAG_MIN_RING */
    }
    tri[3 * k] = ring[pv[cur]], tri[3 * k + 1] = ring[cur], tri[3 * k + 2] = ring[nx[cur]];
    free(ring);
    return k + 1;
}

static double pts[2 * 20000];
static uint32_t off[300], n_loops, n_pts;

static void start(void) { n_loops = 0, n_pts = 0, off[0] = 0; }
static void loop_begin(void) { off[++n_loops] = n_pts; }
static void pt(double x, double y)
{
    pts[2 * n_pts] = x, pts[2 * n_pts + 1] = y;
    off[n_loops] = ++n_pts;
}

static void compare(const char *what)
{
    uint32_t L = n_pts + 2 * (n_loops - 1);
    uint32_t *want = malloc(3 * sizeof(uint32_t) * L), *got = malloc(3 * sizeof(uint32_t) * L);
    int nw = reference_clip(want, pts, off, n_loops);
    int ng = fcti_earclip(got, pts, off, n_loops);
    CHECK_MSG(ng == (int)L - 2, "%s: %d triangles for ring %u", what, ng, L);
    CHECK_MSG(ng == nw && !memcmp(got, want, 3 * sizeof(uint32_t) * (size_t)(ng > 0 ? ng : 0)),
              "%s: triangles differ from the plain rule (%d vs %d)", what, ng, nw);
    free(want);
    free(got);
}

static void test_snapped_circles(void)
{
    uint64_t s = 11;
    for (int round = 0; round < 6; round++) {
        int n = 200 << round % 4;
        double grid = round < 3 ? 40 : 400;
        start();
        loop_begin();
        for (int i = 0; i < n; i++) {
            double a = 2 * M_PI * i / n, r = 1 + 0.3 * sin(9 * a) + 0.1 * fct_rand_unit(&s);
            pt(floor(r * cos(a) * grid) / grid, floor(r * sin(a) * grid) / grid);
        }
        char what[64];
        snprintf(what, sizeof what, "snapped circle n=%d grid=%g", n, grid);
        compare(what);
    }
    /* Rings from 4096 on, where the scan steps on after each clip. */
    for (int round = 0; round < 2; round++) {
        int n = round ? 6000 : 4096;
        start();
        loop_begin();
        for (int i = 0; i < n; i++) {
            double a = 2 * M_PI * i / n, r = round ? 1 + 0.3 * sin(9 * a) : 1;
            pt(floor(r * cos(a) * 4000) / 4000, floor(r * sin(a) * 4000) / 4000);
        }
        char what[64];
        snprintf(what, sizeof what, "long ring n=%d", n);
        compare(what);
    }
}

static void test_stars_and_combs(void)
{
    start();
    loop_begin();
    for (int i = 0; i < 2000; i++) {
        double a = 2 * M_PI * i / 2000, r = i % 2 ? 1 : 0.3;
        pt(r * cos(a), r * sin(a));
    }
    compare("star of 1000 spikes");
    start();
    loop_begin();
    pt(0, 0), pt(300, 0);
    for (int i = 300; i > 0; i--) pt(i, 5), pt(i - 0.5, 5), pt(i - 0.5, 1), pt(i - 1, 1);
    compare("comb of 300 teeth");
}

static void test_degenerate(void)
{
    start();
    loop_begin();
    for (int i = 0; i < 300; i++) pt(i, 3 * i);
    compare("300 collinear points");
    start();
    loop_begin();
    for (int i = 0; i < 100; i++) pt(2, 2);
    compare("one point 100 times");
    start();
    loop_begin();
    for (int i = 0; i < 100; i++) pt(i, 0), pt(i, 0); /* every point twice */
    for (int i = 100; i > 0; i--) pt(i, 100);
    compare("doubled points");
    /* two 200-gons touching at one point, walked as one loop */
    start();
    loop_begin();
    for (int i = 0; i < 200; i++) {
        double a = M_PI + 2 * M_PI * i / 200;
        pt(1 + cos(a), sin(a));
    }
    for (int i = 0; i < 200; i++) {
        double a = M_PI + 2 * M_PI * i / 200;
        pt(3 + cos(a), sin(a));
    }
    compare("pinched pair");
    /* self-intersecting: star polygon {301/150} */
    start();
    loop_begin();
    for (int i = 0; i < 301; i++) {
        double a = 2 * M_PI * 150 * i / 301;
        pt(cos(a), sin(a));
    }
    compare("star polygon 301/150");
    /* a NaN (the plain scan is kept): still terminates with L - 2 */
    start();
    loop_begin();
    for (int i = 0; i < 100; i++) {
        double a = 2 * M_PI * i / 100;
        pt(cos(a), i == 40 ? NAN : sin(a));
    }
    compare("ring with a NaN");
}

static void test_holes(void)
{
    uint64_t s = 5;
    for (int round = 0; round < 4; round++) {
        start();
        loop_begin();
        int n = 400;
        for (int i = 0; i < n; i++) {
            double a = 2 * M_PI * i / n, r = 20 + 2 * fct_rand_unit(&s);
            pt(r * cos(a), r * sin(a));
        }
        for (int gx = -6; gx <= 6; gx++)
            for (int gy = -6; gy <= 6; gy++) {
                if (gx * gx + gy * gy > 30 || fct_rand_unit(&s) < 0.2) continue;
                loop_begin();
                double h = 0.5 + fct_rand_unit(&s);
                int m = 4 + (int)(fct_rand_next(&s) % 12);
                for (int k = 0; k < m; k++) { /* clockwise, axis-snapped corners share x */
                    double a = -2 * M_PI * k / m;
                    pt(round & 1 ? 3 * gx + floor(h * cos(a) * 4) / 4 : 3 * gx + h * cos(a),
                       3 * gy + h * sin(a));
                }
            }
        char what[64];
        snprintf(what, sizeof what, "disc with %u holes, round %d", n_loops - 1, round);
        compare(what);
    }
}

FCT_TESTS(TEST(test_snapped_circles), TEST(test_stars_and_combs), TEST(test_degenerate),
          TEST(test_holes))
