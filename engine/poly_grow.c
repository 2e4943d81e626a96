/* Phase 1 of the polygonization: breadth-first region growing (Saha &
 * Biswas, Algorithm 1, steps 1-24).
 *
 * Regions start at the first triangle without a region in triangle order;
 * the BFS queue is the region_tris array itself (every triangle is pushed
 * exactly once, when it joins), so after growth region_tris lists the
 * triangles grouped by region in BFS order.  A triangle is tested at most
 * once per region (see FCTI_UNASSIGNED); with the base-face rule a second test
 * could not change the answer.  Degenerate triangles (zero normal) pass the
 * angle test of any region that reaches them (they carry no direction and no
 * area); they never seed a region while a non-degenerate triangle is left, and
 * those never reached form regions of their own at the end. */
#include "poly_internal.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* The sums are of twice the areas (|c| and c, not |c|/2 and c/2): scaling by
 * two is exact in binary floating point, so halving once at the end gives
 * the same bits as halving every term, and the normal, centroid and mean
 * direction derived from them are ratios that do not see the factor. */
typedef struct grow_acc {
    double va[3]; /* sum of 2 x triangle vector areas (c) */
    double cn[3]; /* 2 x area-weighted sum of the compared normals (mean rule) */
    double area;  /* sum of 2 x triangle areas (|c|) */
    double ac[3]; /* 2 x area-weighted sum of triangle centroids (x 3) */
    double vol;   /* 6 x the divergence-theorem volume of the region's triangles */
    uint32_t n;
} grow_acc;

static int reserve_regions(fct_polygonization *p, uint32_t *cap, uint32_t need)
{
    if (need <= *cap) return FCT_OK;
    size_t nc = (size_t)*cap * 2;
    if (nc < need) nc = need;
    if (nc > p->n_triangles) nc = p->n_triangles;
    void *a;
#define GROW(field, per)                                                                           \
    a = realloc(p->field, (nc + 1) * (per) * sizeof *p->field);                                    \
    if (!a) return fct_error_set(FCT_ERR_NOMEM, "out of memory growing regions");                  \
    p->field = a;
    GROW(region_tri_offsets, 1)
    GROW(region_base, 1)
    GROW(region_size, 1)
    GROW(region_loops, 1)
    GROW(area, 1)
    GROW(normal, 3)
    GROW(centroid, 3)
#undef GROW
    *cap = (uint32_t)nc;
    return FCT_OK;
}

/* The geometry of one triangle, computed once per test. */
typedef struct tri_geo {
    const double *p, *q, *r;
    double c[3]; /* (q - p) x (r - p) */
    double len;  /* |c| = twice the area; 0 when degenerate or not finite */
    double n[3]; /* compared normal: cmp[t] or c / len; zero when degenerate */
} tri_geo;

/* What the sums need of triangle t: corners, cross product and its length
 * (both zero when degenerate or not finite); no normal. */
static inline void tri_geo_sums(tri_geo *g, const fct_mesh *m, uint32_t t)
{
    const uint32_t *v = m->triangles + 3 * (size_t)t;
    g->p = m->positions + 3 * (size_t)v[0];
    g->q = m->positions + 3 * (size_t)v[1];
    g->r = m->positions + 3 * (size_t)v[2];
    fcti_tri_cross_raw(g->c, m, t);
    double len = fcti_norm3(g->c);
    if (len > 0 && isfinite(len)) {
        g->len = len;
    } else {
        g->len = 0.0;
        g->c[0] = g->c[1] = g->c[2] = 0.0;
    }
}

/* The sums' geometry and the compared normal. */
static inline void tri_geo_get(tri_geo *g, const fct_mesh *m, const double *cmp, uint32_t t)
{
    tri_geo_sums(g, m, t);
    if (g->len > 0) {
        if (cmp) {
            const double *n = cmp + 3 * (size_t)t;
            g->n[0] = n[0], g->n[1] = n[1], g->n[2] = n[2];
        } else {
            /* 1/len then products: one more rounding than division, far
             * inside the 4-ulp tolerance of eps = 1. */
            double inv = 1.0 / g->len;
            g->n[0] = g->c[0] * inv, g->n[1] = g->c[1] * inv, g->n[2] = g->c[2] * inv;
        }
    } else { /* degenerate: no area, no direction */
        g->n[0] = g->n[1] = g->n[2] = 0.0;
    }
}

/* Sums for the region (centroid sums are of p + q + r: divided by 3 at the
 * end); cn only for the mean rule. */
static inline void accumulate(grow_acc *g, const tri_geo *t, int mean_rule)
{
    double a = t->len;
    for (int k = 0; k < 3; k++) {
        double ctr3 = t->p[k] + t->q[k] + t->r[k];
        g->va[k] += t->c[k];
        g->ac[k] += a * ctr3;
    }
    if (mean_rule)
        for (int k = 0; k < 3; k++) g->cn[k] += a * t->n[k];
    g->area += a;
    /* Input volume, p . (q x r) / 6 = p . c / 6 (as fct_mesh_area_volume). */
    g->vol += t->p[0] * t->c[0] + t->p[1] * t->c[1] + t->p[2] * t->c[2];
    g->n++;
}

/* Does triangle u pass the distance bound of the region so far? */
static int within_dist(const grow_acc *g, const tri_geo *u, double dmax)
{
    double len = fcti_norm3(g->va);
    if (!(g->area > 0) || !(len > 0)) return 1;
    double n[3] = {g->va[0] / len, g->va[1] / len, g->va[2] / len};
    double c[3] = {g->ac[0] / (3 * g->area), g->ac[1] / (3 * g->area), g->ac[2] / (3 * g->area)};
    const double *xs[3] = {u->p, u->q, u->r};
    for (int k = 0; k < 3; k++) {
        const double *x = xs[k];
        double d = n[0] * (x[0] - c[0]) + n[1] * (x[1] - c[1]) + n[2] * (x[2] - c[2]);
        if (fabs(d) > dmax) return 0;
    }
    return 1;
}

/* Region r's sums become its area, normal and centroid.  A region of zero
 * area (degenerate triangles only) gets the plain mean of its triangles'
 * centroids, summed here since it is rare. */
static void finish_region(fct_polygonization *p, uint32_t r, const grow_acc *g)
{
    p->area[r] = 0.5 * g->area;
    /* One triangle (most regions on finely curved meshes): va is its cross
     * product (up to the sign of a zero) and area that product's length,
     * fcti_norm3 of the same terms (or 0 with va zeroed): no second root. */
    double l = g->n == 1 ? g->area : fcti_norm3(g->va);
    double uc[3] = {0.0, 0.0, 0.0};
    if (!(g->area > 0)) {
        const fct_mesh *m = p->mesh;
        for (uint32_t i = p->region_tri_offsets[r]; i < p->region_tri_offsets[r] + g->n; i++) {
            const uint32_t *v = m->triangles + 3 * (size_t)p->region_tris[i];
            for (int k = 0; k < 3; k++)
                uc[k] += m->positions[3 * (size_t)v[0] + k] + m->positions[3 * (size_t)v[1] + k] +
                         m->positions[3 * (size_t)v[2] + k];
        }
    }
    for (int k = 0; k < 3; k++) {
        p->normal[3 * (size_t)r + k] = l > 0 ? g->va[k] / l : 0.0;
        p->centroid[3 * (size_t)r + k] =
            g->area > 0 ? g->ac[k] / (3 * g->area) : uc[k] / (3.0 * g->n);
    }
}

/* The base rule's angle test of triangle u against the unit base normal nb,
 * decided on u's cross product c itself: cos >= thr is c.nb >= thr |c|,
 * compared squared, so no square root or division lies between the loads
 * and the branch (they were most of the test's latency).  Only when |c|^2 is
 * in double's normal range, where this answers as the unit-normal test does
 * up to its rounding; returns 0 otherwise (tiny, huge, degenerate or not
 * finite: the caller's exact path), else sets *ok and returns 1. */
static inline int base_test(const fct_mesh *m, uint32_t u, const double nb[3], double thr,
                            double thr2, int *ok)
{
    double c[3];
    fcti_tri_cross_raw(c, m, u);
    double ss = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    if (!(ss >= DBL_MIN && ss <= DBL_MAX)) return 0;
    double dot = c[0] * nb[0] + c[1] * nb[1] + c[2] * nb[2];
    /* |dot| <= |c|: dot^2 overflows only when cos is 1 within rounding. */
    *ok = thr >= 0 ? dot >= 0 && dot * dot >= thr2 * ss : dot >= 0 || dot * dot <= thr2 * ss;
    return 1;
}

typedef struct grow_state {
    uint32_t cap, nr, tail;
    size_t n_border;
    double area_in, vol_in;
    double t_walk; /* seconds spent walking loops (phase 2) */
    fcti_walk walk;
} grow_state;

/* Regions are handed to the loop walk once this many triangles' worth has
 * grown: their twins and border bits are then still in L2. */
#define WALK_BATCH 8192u

/* The breadth-first growth.  `inline_sums` is a compile-time constant at
 * both call sites: the mean rule and the distance bound need each region's
 * running sums while it grows; the paper's base rule does not, and then
 * the loop only tests normals and the sums are taken afterwards in the same
 * (queue) order, so the results are bit for bit those of summing inline.
 * The split halves the live state of the hot loop (the sums no longer
 * spill to the stack).
 * It is long on purpose: it is the polygonization's hot loop (every
 * triangle is queued, tested and summed here), kept in one body so the
 * queue, the region's state and the angle test stay in registers. */
static inline __attribute__((always_inline)) int grow(fct_polygonization *p, const double *cmp,
                                                      const int inline_sums, double thr,
                                                      double dmax, grow_state *st)
{
    const fct_mesh *m = p->mesh;
    const uint32_t *twins = fct_halfedge_twins(p->he);
    const uint32_t nt = p->n_triangles;
    const int mean_rule = p->opts.rule == FCT_GROW_MEAN;
    uint32_t *region = p->tri_region, *queue = p->region_tris;
    uint64_t *border = p->he_border;
    uint32_t nr = st->nr, tail = st->tail;
    const double thr2 = thr * thr;
    size_t n_border = 0;
    int rc = FCT_OK;
    /* The marks are listed too, in BFS order, for the loop walk (a
     * region's marks are final once its BFS is done). */
    uint32_t *marks = NULL;
    size_t cap_marks = nt / 2 + 1024, walk_mark = 0;
    uint32_t walk_tail = tail;
    if (!(marks = fct_malloc_array(cap_marks, sizeof *marks))) {
        rc = FCT_ERR_NOMEM;
        goto done;
    }
#define MARK(h)                                                                                    \
    do {                                                                                           \
        if (n_border == cap_marks) {                                                               \
            uint32_t *a_ = fct_realloc_array(marks, 2 * cap_marks, sizeof *marks);                 \
            if (!a_) {                                                                             \
                rc = FCT_ERR_NOMEM;                                                                \
                goto done;                                                                         \
            }                                                                                      \
            marks = a_;                                                                            \
            cap_marks *= 2;                                                                        \
        }                                                                                          \
        border[(h) >> 6] |= (uint64_t)1 << ((h)&63);                                               \
        marks[n_border++] = (h);                                                                   \
    } while (0)
    size_t n_skipped = 0; /* degenerate seeds left for the second pass */
    for (int pass = 0; pass < 2 && (pass == 0 || n_skipped); pass++)
        for (uint32_t seed = 0; seed < nt; seed++) {
            if (!(region[seed] & FCTI_UNASSIGNED)) continue;
            tri_geo gs;
            tri_geo_get(&gs, m, cmp, seed);
            int degen = gs.n[0] == 0 && gs.n[1] == 0 && gs.n[2] == 0;
            if (pass == 0 && degen) {
                n_skipped++;
                continue;
            }
            /* The capacity test inline: most regions are a triangle or two,
             * and a call per region cost more than their sums. */
            if (nr + 1 > st->cap && (rc = reserve_regions(p, &st->cap, nr + 1))) goto done;
            uint32_t r = nr++;
            const double nb[3] = {gs.n[0], gs.n[1], gs.n[2]};
            grow_acc g;
            memset(&g, 0, sizeof g);
            uint32_t head = tail;
            p->region_tri_offsets[r] = head;
            p->region_base[r] = seed;
            region[seed] = r;
            queue[tail++] = seed;
            if (inline_sums) accumulate(&g, &gs, mean_rule);
            /* Every half-edge of a region triangle is classified exactly
             * once, when the triangle is dequeued: its neighbour is then in
             * the region, accepted now, or never in it (another region, or
             * rejected and tagged), so border marks are final. */
            while (head < tail) {
                uint32_t t = queue[head++];
#if defined(__GNUC__)
                /* The queue says which triangles come next: start loading
                 * their twins and corners (BFS is memory bound). */
                if (head + 6 < tail) {
                    uint32_t f = queue[head + 6];
                    __builtin_prefetch(twins + 3 * (size_t)f);
                    __builtin_prefetch(m->triangles + 3 * (size_t)f);
                }
#endif
                for (uint32_t k = 0; k < 3; k++) {
                    uint32_t h = 3 * t + k;
                    uint32_t tw = twins[h];
                    if (tw == FCT_NONE) {
                        MARK(h);
                        continue;
                    }
                    uint32_t u = fct_halfedge_face(tw);
                    uint32_t ru = region[u];
                    if (ru == r) continue;
                    if (!(ru & FCTI_UNASSIGNED) || ru == (r | FCTI_UNASSIGNED)) {
                        MARK(h);
                        continue;
                    }
                    int ok = 1;
                    tri_geo gu;
                    if (inline_sums || cmp || !base_test(m, u, nb, thr, thr2, &ok)) {
                        tri_geo_get(&gu, m, cmp, u);
                        const double *nu = gu.n;
                        if (nu[0] != 0 || nu[1] != 0 || nu[2] != 0) {
                            double d;
                            if (inline_sums && mean_rule) {
                                double l = fcti_norm3(g.cn);
                                d = l > 0
                                        ? (nu[0] * g.cn[0] + nu[1] * g.cn[1] + nu[2] * g.cn[2]) / l
                                        : 0.0;
                            } else {
                                d = nu[0] * nb[0] + nu[1] * nb[1] + nu[2] * nb[2];
                            }
                            ok = d >= thr;
                        }
                        if (inline_sums && ok && dmax > 0) ok = within_dist(&g, &gu, dmax);
                    }
                    if (!ok) {
                        region[u] = r | FCTI_UNASSIGNED;
                        MARK(h);
                        continue;
                    }
                    region[u] = r;
                    queue[tail++] = u;
                    if (inline_sums) accumulate(&g, &gu, mean_rule);
                }
            }
            if (!inline_sums) {
                /* Same triangles, same order, same arithmetic as inline.
                 * The seed's sums come from gs (its cross product, area and
                 * corners do not depend on cmp): one geometry fewer per
                 * region, which on the smallest regions is a third. */
                accumulate(&g, &gs, 0);
                for (uint32_t i = p->region_tri_offsets[r] + 1; i < tail; i++) {
                    tri_geo gt;
                    tri_geo_sums(&gt, m, queue[i]);
                    accumulate(&g, &gt, 0);
                }
            }
            p->region_size[r] = tail - p->region_tri_offsets[r];
            st->area_in += 0.5 * g.area;
            st->vol_in += g.vol / 6.0;
            finish_region(p, r, &g);
            if (tail - walk_tail >= WALK_BATCH) {
                double t0 = fct_time_now();
                rc = fcti_walk_loops(p, &st->walk, marks + walk_mark, n_border - walk_mark);
                st->t_walk += fct_time_now() - t0;
                if (rc) goto done;
                walk_mark = n_border;
                walk_tail = tail;
            }
        }
#undef MARK
    {
        double t0 = fct_time_now();
        rc = fcti_walk_loops(p, &st->walk, marks + walk_mark, n_border - walk_mark);
        st->t_walk += fct_time_now() - t0;
    }
done:
    free(marks);
    st->nr = nr;
    st->tail = tail;
    st->n_border = n_border;
    return rc;
}

#if FCT_DEBUG_CHECKS_ON
/* Debug builds: every triangle is in exactly one region, listed once in
 * that region's block of region_tris. */
static void assert_cover(const fct_polygonization *p)
{
    const uint32_t nt = p->n_triangles, nr = p->n_regions;
    uint8_t *seen = calloc(nt ? nt : 1, 1);
    FCT_ASSERT(seen != NULL);
    FCT_ASSERT(p->region_tri_offsets[0] == 0 && p->region_tri_offsets[nr] == nt);
    for (uint32_t r = 0; r < nr; r++) {
        uint32_t a = p->region_tri_offsets[r], b = p->region_tri_offsets[r + 1];
        FCT_ASSERT(a < b && p->region_size[r] == b - a);
        for (uint32_t i = a; i < b; i++) {
            uint32_t t = p->region_tris[i];
            FCT_ASSERT(t < nt && !seen[t] && p->tri_region[t] == r);
            seen[t] = 1;
        }
    }
    free(seen);
}

/* Debug builds: every loop closes on the boundary of its region.  Each
 * pair of consecutive loop vertices, the last and the first included, is a
 * boundary half-edge (origin, end) of the region, and the loops hold every
 * boundary half-edge once.  Loop vertices are still input vertex ids.  A
 * hash set of the boundary half-edges keyed by (origin, end, region). */
static void assert_loops_closed(const fct_polygonization *p)
{
    const uint32_t *tris = p->mesh->triangles;
    const size_t nh = 3 * (size_t)p->n_triangles;
    size_t cap = 16;
    while (cap < 2 * (size_t)p->polygon_space + 16) cap *= 2;
    uint64_t *key = calloc(cap, sizeof *key);
    uint32_t *reg = calloc(cap, sizeof *reg);
    FCT_ASSERT(key && reg);
#define EDGE_KEY(a, b) (((uint64_t)(a) << 32 | (b)) + 1) /* 0 marks an empty slot */
    size_t n_border = 0;
    for (size_t h = 0; h < nh; h++) {
        if (!((p->he_border[h >> 6] >> (h & 63)) & 1u)) continue;
        uint64_t k = EDGE_KEY(tris[h], tris[fct_halfedge_next((uint32_t)h)]);
        uint32_t r = p->tri_region[h / 3];
        size_t i = (size_t)(k * 0x9E3779B97F4A7C15ull) & (cap - 1);
        while (key[i] && !(key[i] == k && reg[i] == r)) i = (i + 1) & (cap - 1);
        key[i] = k, reg[i] = r;
        n_border++;
    }
    FCT_ASSERT(p->loop_offsets[p->n_loops] == n_border && n_border == p->polygon_space);
    for (uint32_t r = 0; r < p->n_regions; r++)
        for (uint32_t l = p->region_loops[r]; l < p->region_loops[r + 1]; l++) {
            uint32_t a = p->loop_offsets[l], b = p->loop_offsets[l + 1];
            FCT_ASSERT(a < b);
            for (uint32_t j = a; j < b; j++) {
                uint64_t k = EDGE_KEY(p->loop_verts[j], p->loop_verts[j + 1 < b ? j + 1 : a]);
                size_t i = (size_t)(k * 0x9E3779B97F4A7C15ull) & (cap - 1);
                while (key[i] && !(key[i] == k && reg[i] == r)) i = (i + 1) & (cap - 1);
                FCT_ASSERT(key[i] == k);
            }
        }
#undef EDGE_KEY
    free(key);
    free(reg);
}
#else
#define assert_cover(p) ((void)0)
#define assert_loops_closed(p) ((void)0)
#endif

int fcti_grow_regions(fct_polygonization *p, const double *cmp)
{
    const fct_mesh *m = p->mesh;
    const uint32_t nt = p->n_triangles;
    const fct_poly_opts *o = &p->opts;
    /* eps = 1 means "exactly coplanar": the dot product of two unit normals
     * of coplanar triangles computed in double lands within a few ulps of 1.
     * At the other end, eps = -1 means "any neighbour": every cosine is at
     * least -1, but one of exactly opposite normals can land a few ulps below
     * it (or its squared form above), so the threshold is put out of reach. */
    const double thr = o->eps >= 1.0 ? 1.0 - 4.0 * DBL_EPSILON : o->eps <= -1.0 ? -2.0 : o->eps;
    double dmax = 0.0;
    if (o->dist > 0) {
        dmax = o->dist;
        if (o->dist_relative) {
            double lo[3], hi[3];
            fct_mesh_bbox(lo, hi, m);
            double dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
            dmax *= sqrt(dx * dx + dy * dy + dz * dz);
        }
    }
    p->dist_abs = dmax;
    uint32_t *region = p->tri_region;
    memset(region, 0xff, (size_t)nt * sizeof *region); /* FCT_NONE: FCTI_UNASSIGNED | all ones */
    grow_state st;
    memset(&st, 0, sizeof st);
    int rc = reserve_regions(p, &st.cap, nt < 1024 ? nt : nt / 64 + 1024);
    if (rc) return rc;
    if ((rc = fcti_walk_begin(p, &st.walk))) {
        free(st.walk.seen);
        return rc;
    }
    if (o->rule == FCT_GROW_MEAN || dmax > 0) rc = grow(p, cmp, 1, thr, dmax, &st);
    else rc = grow(p, cmp, 0, thr, 0.0, &st);
    if (rc) {
        free(st.walk.seen);
        return rc;
    }
    const uint32_t nr = st.nr, tail = st.tail;
    const size_t n_border = st.n_border;
    const double area_in = st.area_in, vol_in = st.vol_in;
    p->polygon_space = (uint32_t)n_border;
    /* Twinless half-edges are exactly these three kinds (he_build.c). */
    fct_halfedge_counts hc;
    fct_halfedge_counts_get(&hc, p->he);
    p->input_closed = !hc.border_edges && !hc.misoriented_edges && !hc.nonmanifold_edges;
    p->area_in = area_in;
    p->volume_in = vol_in;
    p->region_tri_offsets[nr] = tail;
    p->n_regions = nr;
    fcti_walk_end(p, &st.walk);
    p->t_boundary = st.t_walk;
    /* Shrink to the final count (never fails in practice; keep the old
     * block if it does). */
    void *a;
#define SHRINK(field, per)                                                                         \
    a = realloc(p->field, ((size_t)nr + 1) * (per) * sizeof *p->field);                            \
    if (a) p->field = a;
    SHRINK(region_tri_offsets, 1)
    SHRINK(region_base, 1)
    SHRINK(region_size, 1)
    SHRINK(region_loops, 1)
    SHRINK(area, 1)
    SHRINK(normal, 3)
    SHRINK(centroid, 3)
#undef SHRINK
    assert_cover(p);
    assert_loops_closed(p);
    return FCT_OK;
}
