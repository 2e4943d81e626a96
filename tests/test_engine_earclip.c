/* Ear clipping of polygons with holes: every case gives ring length - 2
 * triangles, counter-clockwise, covering exactly the polygon's area, with
 * every non-degenerate triangle inside the polygon. */
#include "geom_internal.h"
#include "fct_test.h"

typedef struct poly {
    double pts[2 * 8192];
    uint32_t off[64];
    uint32_t n_loops, n;
} poly;

static void begin_loop(poly *p)
{
    p->off[p->n_loops++] = p->n;
    p->off[p->n_loops] = p->n;
}

static void add_pt(poly *p, double x, double y)
{
    p->pts[2 * p->n] = x;
    p->pts[2 * p->n + 1] = y;
    p->n++;
    p->off[p->n_loops] = p->n;
}

static void rect(poly *p, double x0, double y0, double x1, double y1, int ccw)
{
    begin_loop(p);
    if (ccw) {
        add_pt(p, x0, y0), add_pt(p, x1, y0), add_pt(p, x1, y1), add_pt(p, x0, y1);
    } else {
        add_pt(p, x0, y0), add_pt(p, x0, y1), add_pt(p, x1, y1), add_pt(p, x1, y0);
    }
}

static double area2(const double *pts, uint32_t a, uint32_t b, uint32_t c)
{
    return (pts[2 * b] - pts[2 * a]) * (pts[2 * c + 1] - pts[2 * a + 1]) -
           (pts[2 * b + 1] - pts[2 * a + 1]) * (pts[2 * c] - pts[2 * a]);
}

/* |signed area| of loop 0 minus those of the others. */
static double poly_area(const poly *p)
{
    double total = 0;
    for (uint32_t l = 0; l < p->n_loops; l++) {
        double s = 0;
        for (uint32_t i = p->off[l]; i < p->off[l + 1]; i++) {
            uint32_t j = i + 1 == p->off[l + 1] ? p->off[l] : i + 1;
            s += p->pts[2 * i] * p->pts[2 * j + 1] - p->pts[2 * j] * p->pts[2 * i + 1];
        }
        total += (l == 0 ? 1 : -1) * fabs(s) / 2;
    }
    return total;
}

/* Even-odd point in polygon (all loops). */
static int inside(const poly *p, double x, double y)
{
    int in = 0;
    for (uint32_t l = 0; l < p->n_loops; l++)
        for (uint32_t i = p->off[l]; i < p->off[l + 1]; i++) {
            uint32_t j = i + 1 == p->off[l + 1] ? p->off[l] : i + 1;
            double xi = p->pts[2 * i], yi = p->pts[2 * i + 1], xj = p->pts[2 * j], yj = p->pts[2 * j + 1];
            if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
        }
    return in;
}

/* Clip p and check the promises; `simple` = the polygon is simple (weakly),
 * so the triangles must tile it exactly. */
static void check_clip(const poly *p, int simple, const char *what)
{
    uint32_t L = p->n + 2 * (p->n_loops - 1);
    uint32_t *tri = malloc(sizeof(uint32_t) * 3 * (L + 2));
    int nt = fcti_earclip(tri, p->pts, p->off, p->n_loops);
    CHECK_MSG(nt == (int)L - 2, "%s: %d triangles for ring %u", what, nt, L);
    double sum = 0, bad = 0, scale = 0;
    int outside = 0;
    for (uint32_t i = 0; i < p->n; i++) {
        double a = fabs(p->pts[2 * i]) + fabs(p->pts[2 * i + 1]);
        if (a > scale) scale = a;
    }
    for (int t = 0; t < nt; t++) {
        const uint32_t *v = tri + 3 * t;
        CHECK_MSG(v[0] < p->n && v[1] < p->n && v[2] < p->n, "%s: index out of range", what);
        double a = area2(p->pts, v[0], v[1], v[2]) / 2;
        sum += a;
        if (a < -1e-12 * scale * scale) bad += -a;
        if (a > 1e-9 * scale * scale) {
            double cx = (p->pts[2 * v[0]] + p->pts[2 * v[1]] + p->pts[2 * v[2]]) / 3;
            double cy = (p->pts[2 * v[0] + 1] + p->pts[2 * v[1] + 1] + p->pts[2 * v[2] + 1]) / 3;
            if (!inside(p, cx, cy)) outside++;
        }
    }
    if (simple) {
        double want = poly_area(p);
        CHECK_MSG(fabs(sum - want) <= 1e-9 * (fabs(want) + scale * scale), "%s: area %.17g, want %.17g", what, sum, want);
        CHECK_MSG(bad == 0, "%s: clockwise triangles of total area %g", what, bad);
        CHECK_MSG(outside == 0, "%s: %d triangles outside", what, outside);
    }
    free(tri);
}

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

static void test_many_holes(void)
{
    memset(&P, 0, sizeof P);
    rect(&P, 0, 0, 10, 10, 1);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) rect(&P, 1 + 2.2 * i, 1 + 2.2 * j, 2 + 2.2 * i, 2.5 + 2.2 * j, (i + j) & 1);
    check_clip(&P, 1, "grid of 16 holes");
    /* holes sharing an x coordinate with the outer's vertices and each other */
    memset(&P, 0, sizeof P);
    rect(&P, 0, 0, 4, 4, 1);
    rect(&P, 1, 1, 2, 2, 1);
    rect(&P, 1, 2.5, 2, 3.5, 1);
    rect(&P, 2.5, 1, 3, 3, 0);
    check_clip(&P, 1, "aligned holes");
}

static void test_l_and_comb(void)
{
    memset(&P, 0, sizeof P);
    begin_loop(&P);
    add_pt(&P, 0, 0), add_pt(&P, 2, 0), add_pt(&P, 2, 1), add_pt(&P, 1, 1), add_pt(&P, 1, 2), add_pt(&P, 0, 2);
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
    for (int i = 0; i < 5; i++) add_pt(&P, cos(i * 4 * M_PI / 5), sin(i * 4 * M_PI / 5)); /* pentagram */
    check_clip(&P, 0, "pentagram");
}

/* Random non-overlapping holes (squares and diamonds, both orientations) in
 * a random star: bridges must never cross each other or other holes. */
/* A wobbly disc with up to 59 holes (squares and diamonds, either
 * orientation) on a jittered grid; returns the number of holes. */
static int random_holes_poly(poly *p, uint64_t *s)
{
    memset(p, 0, sizeof *p);
    begin_loop(p);
    int n = 8 + (int)(fct_rand_next(s) % 60);
    for (int i = 0; i < n; i++) {
        double r = 8 + 2 * fct_rand_unit(s), a = 2 * M_PI * i / n;
        add_pt(p, r * cos(a), r * sin(a));
    }
    int nh = 0;
    for (int gx = -3; gx <= 3 && p->n_loops < 60; gx++)
        for (int gy = -3; gy <= 3 && p->n_loops < 60; gy++) {
            if (gx * gx + gy * gy > 8 || fct_rand_unit(s) < 0.3) continue;
            double cx = 1.9 * gx + 0.3 * (fct_rand_unit(s) - 0.5), cy = 1.9 * gy + 0.3 * (fct_rand_unit(s) - 0.5);
            double h = 0.3 + 0.4 * fct_rand_unit(s);
            int cw = (int)(fct_rand_next(s) & 1), diamond = (int)(fct_rand_next(s) & 1);
            begin_loop(p);
            for (int k = 0; k < 4; k++) {
                int kk = cw ? 3 - k : k;
                double a = M_PI / 2 * kk + (diamond ? 0 : M_PI / 4);
                /* axis-aligned squares share x coordinates: the hard case */
                add_pt(p, cx + h * (diamond ? cos(a) : (cos(a) > 0 ? 1 : -1)),
                       cy + h * (diamond ? sin(a) : (sin(a) > 0 ? 1 : -1)));
            }
            nh++;
        }
    return nh;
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

/* A square plate with k x k square holes on a grid (jittered when `jitter`
 * so no two candidates tie), points in pts (2 per point), loop offsets in off. */
static uint32_t perforated(double *pts, uint32_t *off, int k, int jitter, uint64_t *s)
{
    uint32_t n = 0, l = 0;
    double size = 2.0 * k + 1;
    off[l++] = n;
    const double outer[4][2] = {{0, 0}, {size, 0}, {size, size}, {0, size}};
    for (int i = 0; i < 4; i++) pts[2 * n] = outer[i][0], pts[2 * n + 1] = outer[i][1], n++;
    for (int gy = 0; gy < k; gy++)
        for (int gx = 0; gx < k; gx++) {
            off[l++] = n;
            double cx = 2.0 * gx + 1.5, cy = 2.0 * gy + 1.5, h = 0.4;
            double jx = jitter ? 0.2 * (fct_rand_unit(s) - 0.5) : 0;
            double jy = jitter ? 0.2 * (fct_rand_unit(s) - 0.5) : 0;
            const double c[4][2] = {{-h, -h}, {-h, h}, {h, h}, {h, -h}}; /* clockwise */
            for (int i = 0; i < 4; i++) {
                double e = jitter ? 0.05 * (fct_rand_unit(s) - 0.5) : 0;
                pts[2 * n] = cx + jx + c[i][0] + e, pts[2 * n + 1] = cy + jy + c[i][1] - e, n++;
            }
        }
    off[l] = n;
    return l;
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
        for (int t = 0; t < nt; t++) a += area2(pts, tri[3 * t], tri[3 * t + 1], tri[3 * t + 2]) / 2;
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
    CHECK_MSG(same == 40, "cells ring equal to the plain one in %d of 40 discs (all 40 with this seed)", same);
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

static void test_mesh_polygon_faces(void)
{
    /* A non-convex planar polygon face (an arrow) through the mesh API:
     * its triangles stay inside, so the area is the polygon's. */
    double pos[] = {0, 0, 0, 4, 0, 0, 4, 3, 0, 2, 1, 0, 0, 3, 0};
    uint32_t sizes[] = {5}, idx[] = {0, 1, 2, 3, 4};
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 5, pos, 1, sizes, idx, NULL), 0);
    CHECK_EQ_INT(m->n_triangles, 3);
    double a;
    fct_mesh_area_volume(&a, NULL, m);
    CHECK_NEAR(a, 12 - 0.5 * 4 * 2, 1e-12); /* 4x3 box minus the notch triangle */
    for (uint32_t t = 0; t < m->n_triangles; t++) CHECK_EQ_INT(m->tri_face[t], 0);
    /* triangles keep the face's orientation (+z) */
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        const uint32_t *v = m->triangles + 3 * t;
        CHECK(area2((double[]){pos[3 * v[0]], pos[3 * v[0] + 1], pos[3 * v[1]], pos[3 * v[1] + 1],
                               pos[3 * v[2]], pos[3 * v[2] + 1]},
                    0, 1, 2) > 0);
    }
    fct_mesh_free(m);
    /* a non-convex quad (dart) in a tilted plane */
    double q[] = {0, 0, 0, 2, 0, 2, 1, 0.5, 1, 0, 2, 0};
    uint32_t s4[] = {4}, i4[] = {1, 2, 3, 0}; /* fan from vertex 1 would leave the face */
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 4, q, 1, s4, i4, NULL), 0);
    CHECK_EQ_INT(m->n_triangles, 2);
    fct_mesh_area_volume(&a, NULL, m);
    /* the plane's area factor: the face lies in x = z, scaled by sqrt(2) */
    CHECK_NEAR(a, sqrt(2.0) * (0.5 * 2 * 0.5 + 0.5 * 2 * 1.0) / 1.0 * 1.0, 1e-9);
    fct_mesh_free(m);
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
                    double t = (double)i / (k + 1), e = noisy ? 1e-15 * (fct_rand_unit(&s) - 0.5) : 0;
                    double x = side == 0 ? t : side == 1 ? 1 + e : side == 2 ? 1 - t : e;
                    double y = side == 0 ? e : side == 1 ? t : side == 2 ? 1 + e : 1 - t;
                    add_pt(&P, x, y);
                }
            char what[64];
            snprintf(what, sizeof what, "square, %d points a side%s", k, noisy ? ", noisy" : "");
            check_clip(&P, 1, what);
            uint32_t tri[3 * 512];
            int nt = fcti_earclip(tri, P.pts, P.off, P.n_loops);
            CHECK_MSG(slivers(P.pts, tri, nt) == 0, "%s: %d slivers", what, slivers(P.pts, tri, nt));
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
    for (int k = 0; k < 2000; k++) add_pt(&P, 0, 0), add_pt(&P, 1, 0), add_pt(&P, 1, 1), add_pt(&P, 0, 1);
    check_clip(&P, 0, "square walked 2000 times");
}

FCT_TESTS(TEST(test_square_and_hole), TEST(test_many_holes), TEST(test_l_and_comb),
          TEST(test_collinear_repeated), TEST(test_pinched), TEST(test_self_intersecting_terminates),
          TEST(test_random_holes), TEST(test_bridge_index), TEST(test_clip_grid_same), TEST(test_large_star), TEST(test_mesh_polygon_faces),
          TEST(test_collinear_runs_no_slivers), TEST(test_ring_overlapping_itself))
