/* geom_test_util.h - what the polygon kernel tests share (tests/ only): a
 * polygon with holes under construction, and the check that a clipping
 * covers it exactly. */
#ifndef GEOM_TEST_UTIL_H
#define GEOM_TEST_UTIL_H

#include "fct_test.h"
#include "geom_internal.h"

typedef struct poly {
    double pts[2 * 8192];
    uint32_t off[64];
    uint32_t n_loops, n;
} poly;

static inline void begin_loop(poly *p)
{
    p->off[p->n_loops++] = p->n;
    p->off[p->n_loops] = p->n;
}

static inline void add_pt(poly *p, double x, double y)
{
    p->pts[2 * p->n] = x;
    p->pts[2 * p->n + 1] = y;
    p->n++;
    p->off[p->n_loops] = p->n;
}

static inline void rect(poly *p, double x0, double y0, double x1, double y1, int ccw)
{
    begin_loop(p);
    if (ccw) {
        add_pt(p, x0, y0), add_pt(p, x1, y0), add_pt(p, x1, y1), add_pt(p, x0, y1);
    } else {
        add_pt(p, x0, y0), add_pt(p, x0, y1), add_pt(p, x1, y1), add_pt(p, x1, y0);
    }
}

static inline double area2(const double *pts, uint32_t a, uint32_t b, uint32_t c)
{
    return (pts[2 * b] - pts[2 * a]) * (pts[2 * c + 1] - pts[2 * a + 1]) -
           (pts[2 * b + 1] - pts[2 * a + 1]) * (pts[2 * c] - pts[2 * a]);
}

/* |signed area| of loop 0 minus those of the others. */
static inline double poly_area(const poly *p)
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
static inline int inside(const poly *p, double x, double y)
{
    int in = 0;
    for (uint32_t l = 0; l < p->n_loops; l++)
        for (uint32_t i = p->off[l]; i < p->off[l + 1]; i++) {
            uint32_t j = i + 1 == p->off[l + 1] ? p->off[l] : i + 1;
            double xi = p->pts[2 * i], yi = p->pts[2 * i + 1], xj = p->pts[2 * j],
                   yj = p->pts[2 * j + 1];
            if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
        }
    return in;
}

/* Clip p and check the promises; `simple` = the polygon is simple (weakly),
 * so the triangles must tile it exactly. */
static inline void check_clip(const poly *p, int simple, const char *what)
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
        CHECK_MSG(fabs(sum - want) <= 1e-9 * (fabs(want) + scale * scale),
                  "%s: area %.17g, want %.17g", what, sum, want);
        CHECK_MSG(bad == 0, "%s: clockwise triangles of total area %g", what, bad);
        CHECK_MSG(outside == 0, "%s: %d triangles outside", what, outside);
    }
    free(tri);
}

/* Random non-overlapping holes (squares and diamonds, both orientations) in
 * a random star: bridges must never cross each other or other holes. */
/* A wobbly disc with up to 59 holes (squares and diamonds, either
 * orientation) on a jittered grid; returns the number of holes. */
static inline int random_holes_poly(poly *p, uint64_t *s)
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
            double cx = 1.9 * gx + 0.3 * (fct_rand_unit(s) - 0.5),
                   cy = 1.9 * gy + 0.3 * (fct_rand_unit(s) - 0.5);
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

/* A square plate with k x k square holes on a grid (jittered when `jitter`
 * so no two candidates tie), points in pts (2 per point), loop offsets in off. */
static inline uint32_t perforated(double *pts, uint32_t *off, int k, int jitter, uint64_t *s)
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

#endif
