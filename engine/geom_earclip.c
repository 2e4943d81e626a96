/* Polygons with holes in 2D, second step: ear clipping the bridged ring
 * (geom_bridge.c) into triangles (fcti_earclip).
 *
 * The input may be degenerate (collinear runs, repeated points, boundaries
 * touching themselves), so nothing here may fail or loop: every step
 * removes one ring vertex.  It takes, in this order, (1) the first true ear
 * (convex, no other vertex inside or on the triangle) or zero-area spike or
 * repeated point from the last clip on, (2) a straight corner in a
 * collinear run (a zero-area ear: it never changes the covered area, but
 * its triangle is a sliver; looked past within a budget of scan steps),
 * and only when neither exists (3) the convex-most vertex.  Cost: ears are
 * tested against an index of the ring's points (z order, a cell grid from
 * 4096 points), so clipping is near O(n) where the ears stay small (from
 * 4096 points the scan steps on after each clip to keep them small),
 * O(n^2) at worst in ear tests, and O(n^3) for self-overlapping rings. */
#include "geom_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Rings longer than this index their vertices in z-order (Morton code of the
 * position quantized over the ring's bounding box, as mapbox's earcut does):
 * a vertex inside or on a candidate ear lies in the ear's bounding box, so
 * its code lies between the codes of the box's corners, and the ear test
 * walks only that span of the z-sorted list instead of the whole ring. */
#define Z_MIN_RING 16u

/* Rings of this length and more use a cell grid instead: a Morton span
 * between the corners of a box that straddles a high-order boundary holds
 * most of the ring, and a bridged ring of many holes would spend most of
 * its clipping in such spans.  Cells of about one vertex each
 * hold every remaining ring position; an ear test looks at the cells of the
 * ear's bounding box.  Either index only says which positions to try, the
 * test (blocks) decides, so the triangulation is the same. */
#define GRID_MIN_RING 4096u
#define ZIGZAG_MIN_RING 4096u /* from this ring length the scan steps on after a clip */
static uint32_t grid_min_ring = GRID_MIN_RING;

void fcti_earclip_grid_threshold(uint32_t ring_len)
{
    grid_min_ring = ring_len ? ring_len : GRID_MIN_RING;
}

typedef struct clip_grid {
    uint32_t *head;      /* per cell: first remaining position, or UINT32_MAX */
    uint32_t *cnx, *cpv; /* per position: next / previous in its cell */
    uint32_t *cell;      /* per position: its cell */
    uint32_t rows, cols;
    double x0, y0, scale;
} clip_grid;

typedef struct clip_ring {
    const double *pts;
    const uint32_t *ring;  /* ring position -> point */
    uint32_t *nx, *pv;     /* ring order */
    uint32_t *z, *nz, *pz; /* Morton codes and z order, or NULL */
    double minx, miny, inv;
    clip_grid *g;          /* the cell grid instead of z order, or NULL */
    size_t work, work_max; /* ring points looked at by ear tests, and the cap on them */
} clip_ring;

static uint32_t spread16(uint32_t v)
{
    v = (v | (v << 8)) & 0x00FF00FFu;
    v = (v | (v << 4)) & 0x0F0F0F0Fu;
    v = (v | (v << 2)) & 0x33333333u;
    return (v | (v << 1)) & 0x55555555u;
}

/* Morton code of (x, y); monotone in x and in y (rounding is monotone). */
static inline uint32_t zcode(const clip_ring *r, double x, double y)
{
    double fx = (x - r->minx) * r->inv, fy = (y - r->miny) * r->inv;
    uint32_t ux = fx < 65535 ? (uint32_t)fx : 65535, uy = fy < 65535 ? (uint32_t)fy : 65535;
    return spread16(ux) | spread16(uy) << 1;
}

/* Sort k[0..n-1] by the high 32 bits (LSD radix, bytes; tmp holds n):
 * cheaper than qsort for the many rings of a few dozen vertices. */
static void sort_by_code(uint64_t *k, uint64_t *tmp, uint32_t n)
{
    for (int shift = 32; shift < 64; shift += 8) {
        uint32_t cnt[256] = {0};
        for (uint32_t i = 0; i < n; i++) cnt[(k[i] >> shift) & 255]++;
        if (cnt[(k[0] >> shift) & 255] == n) continue; /* one digit: nothing to do */
        for (uint32_t d = 0, sum = 0; d < 256; d++) {
            uint32_t c = cnt[d];
            cnt[d] = sum;
            sum += c;
        }
        for (uint32_t i = 0; i < n; i++) tmp[cnt[(k[i] >> shift) & 255]++] = k[i];
        memcpy(k, tmp, (size_t)n * sizeof *k);
    }
}

/* Set up the z order of ring positions 0..L-1 (work: 2 L uint64).  Leaves z
 * NULL (plain scan) when a coordinate is not finite. */
static void z_index(clip_ring *r, uint32_t L, uint64_t *work)
{
    const double *pts = r->pts;
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (uint32_t i = 0; i < L; i++) {
        double x = PX(r->ring[i]), y = PY(r->ring[i]);
        if (!isfinite(x) || !isfinite(y)) {
            r->z = NULL;
            return;
        }
        x0 = x < x0 ? x : x0, x1 = x > x1 ? x : x1;
        y0 = y < y0 ? y : y0, y1 = y > y1 ? y : y1;
    }
    double span = x1 - x0 > y1 - y0 ? x1 - x0 : y1 - y0;
    r->minx = x0, r->miny = y0, r->inv = span > 0 ? 32767.0 / span : 0;
    for (uint32_t i = 0; i < L; i++) {
        r->z[i] = zcode(r, PX(r->ring[i]), PY(r->ring[i]));
        work[i] = (uint64_t)r->z[i] << 32 | i;
    }
    sort_by_code(work, work + L, L);
    for (uint32_t k = 0; k < L; k++) {
        uint32_t i = (uint32_t)work[k];
        r->pz[i] = k ? (uint32_t)work[k - 1] : UINT32_MAX;
        r->nz[i] = k + 1 < L ? (uint32_t)work[k + 1] : UINT32_MAX;
    }
}

/* Does ring position q (not a, i or c) spoil the ear a, i, c (cr > 0)?  A
 * strictly convex q never lies inside; positions at a corner's point do not
 * count. */
static inline int blocks(const clip_ring *r, uint32_t a, uint32_t i, uint32_t c, uint32_t q)
{
    const double *pts = r->pts;
    const uint32_t *ring = r->ring;
    uint32_t pq = ring[q];
    /* cheapest rejections first: most q lie outside the triangle */
    if (!(fcti_orient(pts, ring[a], ring[i], pq) >= 0 &&
          fcti_orient(pts, ring[i], ring[c], pq) >= 0 &&
          fcti_orient(pts, ring[c], ring[a], pq) >= 0))
        return 0;
    if (fcti_same_pos(pts, pq, ring[a]) || fcti_same_pos(pts, pq, ring[i]) ||
        fcti_same_pos(pts, pq, ring[c]))
        return 0;
    return !(fcti_orient(pts, ring[r->pv[q]], pq, ring[r->nx[q]]) > 0);
}

/* Is corner i (between a and c, cr its orientation) a point on the straight
 * segment from a to c, within a height of 1e-9 of the segment's length?
 * Clipping it would give a sliver: the clipper takes such a corner only
 * when no other ear is left (a collinear run of boundary points, common on
 * flat and CAD-like models, then joins the polygon's other points instead).
 * Spikes (a corner turning back) and repeated points are not straight:
 * they are clipped at once, which removes them. */
static int straight(const double *pts, uint32_t a, uint32_t i, uint32_t c, double cr)
{
    double ux = PX(i) - PX(a), uy = PY(i) - PY(a), vx = PX(c) - PX(i), vy = PY(c) - PY(i);
    if (!(ux * vx + uy * vy > 0)) return 0;
    double wx = PX(c) - PX(a), wy = PY(c) - PY(a), l2 = wx * wx + wy * wy; /* the longest side */
    return cr * cr <= 1e-18 * l2 * l2;
}

/* Put ring positions 0 .. L-1 in cells; -1 (no grid: z order is used) when
 * a coordinate is not finite or memory runs out. */
static int grid_build(clip_grid *g, const double *pts, const uint32_t *ring, uint32_t L)
{
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (uint32_t i = 0; i < L; i++) {
        double x = PX(ring[i]), y = PY(ring[i]);
        if (!isfinite(x) || !isfinite(y)) return -1;
        x0 = x < x0 ? x : x0, x1 = x > x1 ? x : x1;
        y0 = y < y0 ? y : y0, y1 = y > y1 ? y : y1;
    }
    fcti_grid_size(x0, x1, y0, y1, L, &g->scale, &g->rows, &g->cols);
    g->x0 = x0, g->y0 = y0;
    size_t n_cells = (size_t)g->rows * g->cols;
    g->head = fct_malloc_array(n_cells, sizeof(uint32_t));
    g->cnx = fct_malloc_array(L, 3 * sizeof(uint32_t));
    if (!g->head || !g->cnx) {
        free(g->head);
        free(g->cnx);
        memset(g, 0, sizeof *g);
        return -1;
    }
    g->cpv = g->cnx + L;
    g->cell = g->cnx + 2 * (size_t)L;
    memset(g->head, 0xff, n_cells * sizeof(uint32_t));
    for (uint32_t i = L; i-- > 0;) { /* pushed in reverse: each cell lists in ring order */
        uint32_t c = fcti_cell_coord(PY(ring[i]), y0, g->scale, g->rows) * g->cols +
                     fcti_cell_coord(PX(ring[i]), x0, g->scale, g->cols);
        g->cell[i] = c;
        g->cnx[i] = g->head[c];
        g->cpv[i] = UINT32_MAX;
        if (g->head[c] != UINT32_MAX) g->cpv[g->head[c]] = i;
        g->head[c] = i;
    }
    return 0;
}

/* Is the convex corner i (between a and c) an ear: no other remaining ring
 * position inside or on the triangle?  Once the ear tests have looked at
 * r->work_max ring points, every convex corner counts as one: only a ring
 * that overlaps itself over and over gets there (a face walking the same
 * four points thousands of times), and its triangles cannot be right
 * anyway; the clipping then ends in O(n). */
static int is_ear(clip_ring *r, uint32_t a, uint32_t i, uint32_t c)
{
    if (r->work > r->work_max) return 1;
    if (!r->z && !r->g) {
        for (uint32_t q = r->nx[c]; q != a; q = r->nx[q], r->work++)
            if (blocks(r, a, i, c, q)) return 0;
        return 1;
    }
    const double *pts = r->pts;
    uint32_t pa = r->ring[a], pi = r->ring[i], pc = r->ring[c];
    double x0 = PX(pa), x1 = x0, y0 = PY(pa), y1 = y0; /* finite: no fmin's NaN care */
    x0 = PX(pi) < x0 ? PX(pi) : x0, x1 = PX(pi) > x1 ? PX(pi) : x1;
    x0 = PX(pc) < x0 ? PX(pc) : x0, x1 = PX(pc) > x1 ? PX(pc) : x1;
    y0 = PY(pi) < y0 ? PY(pi) : y0, y1 = PY(pi) > y1 ? PY(pi) : y1;
    y0 = PY(pc) < y0 ? PY(pc) : y0, y1 = PY(pc) > y1 ? PY(pc) : y1;
    /* the code range also holds points outside the box: skip those cheaply */
#define IN_BOX(q)                                                                                  \
    (PX(r->ring[q]) >= x0 && PX(r->ring[q]) <= x1 && PY(r->ring[q]) >= y0 && PY(r->ring[q]) <= y1)
    if (r->g) {
        const clip_grid *g = r->g;
        uint32_t r0 = fcti_cell_coord(y0, g->y0, g->scale, g->rows);
        uint32_t r1 = fcti_cell_coord(y1, g->y0, g->scale, g->rows);
        uint32_t c0 = fcti_cell_coord(x0, g->x0, g->scale, g->cols);
        uint32_t c1 = fcti_cell_coord(x1, g->x0, g->scale, g->cols);
        for (uint32_t k = r0; k <= r1; k++)
            for (uint32_t cc = c0; cc <= c1; cc++)
                for (uint32_t q = g->head[k * g->cols + cc]; q != UINT32_MAX;
                     q = g->cnx[q], r->work++)
                    if (q != a && q != i && q != c && IN_BOX(q) && blocks(r, a, i, c, q)) return 0;
        return 1;
    }
    uint32_t zlo = zcode(r, x0, y0), zhi = zcode(r, x1, y1);
    for (uint32_t q = r->pz[i]; q != UINT32_MAX && r->z[q] >= zlo; q = r->pz[q], r->work++)
        if (q != a && q != c && IN_BOX(q) && blocks(r, a, i, c, q)) return 0;
    for (uint32_t q = r->nz[i]; q != UINT32_MAX && r->z[q] <= zhi; q = r->nz[q], r->work++)
        if (q != a && q != c && IN_BOX(q) && blocks(r, a, i, c, q)) return 0;
#undef IN_BOX
    return 1;
}

int fcti_earclip(uint32_t *tri, const double *pts, const uint32_t *loop_offsets, uint32_t n_loops)
{
    return fcti_earclip_opts(tri, pts, loop_offsets, n_loops, NULL);
}

/* The clipping loop.  It is long on purpose: it is the hot loop of
 * triangulation (every ring vertex is tested and clipped here, in the three
 * passes the top of the file describes), kept in one body so the ring, its
 * index and the scan position stay in locals; the ear test and the indexes
 * are the helpers above. */
int fcti_earclip_opts(uint32_t *tri, const double *pts, const uint32_t *loop_offsets,
                      uint32_t n_loops, const fcti_clip_opts *o)
{
    if (n_loops == 0) return 0;
    int (*avoid)(void *, uint32_t, uint32_t) = o ? o->avoid : NULL;
    size_t n = loop_offsets[n_loops] - loop_offsets[0];
    size_t cap = n + 2 * (size_t)(n_loops - 1);
    int big = cap >= Z_MIN_RING;
    /* ring, nx, pv; for big rings also z, nz, pz and the sort's 2 cap uint64 */
    uint32_t *ring = fct_malloc_array(cap ? cap : 1, (big ? 10 : 3) * sizeof(uint32_t));
    if (!ring) return FCT_ERR_NOMEM;
    clip_ring r = {pts, ring, ring + cap, ring + 2 * cap, NULL, NULL, NULL, 0, 0, 0, NULL, 0, 0};
    uint32_t *nx = r.nx, *pv = r.pv;
    int len = fcti_bridge_holes_oriented(ring, pts, loop_offsets, n_loops, o && o->oriented);
    if (len < 0) {
        free(ring);
        return len;
    }
    if (len < 3) {
        free(ring);
        return 0;
    }
    uint32_t L = (uint32_t)len;
    /* A generous cap: the 240k-point ring of a 40000-hole plate looks at
     * fewer than 4 points per ring point. */
    r.work_max = 256 * (size_t)L + 4000000;
    for (uint32_t i = 0; i < L; i++) {
        nx[i] = (i + 1) % L;
        pv[i] = (i + L - 1) % L;
    }
    if (o && (o->took || (avoid && o->repeated)) && n_loops > 1) {
        /* Bridges: ring steps between loops (each is walked both ways; the
         * hole's points are contiguous, so the loop changes only there).
         * They are edges of the result like the diagonals. */
        for (uint32_t i = 0; i < L; i++) {
            uint32_t a = ring[i], b = ring[(i + 1) % L], lo = 0, hi = n_loops;
            while (hi - lo > 1) { /* loop of a: loop_offsets[lo] <= a < loop_offsets[lo + 1] */
                uint32_t mid = lo + (hi - lo) / 2;
                if (a >= loop_offsets[mid]) lo = mid;
                else hi = mid;
            }
            if (b >= loop_offsets[lo] && b < loop_offsets[lo + 1]) continue;
            if (a > b) continue;
            if (avoid && o->repeated && avoid(o->ctx, a, b)) o->repeated(o->ctx, a, b);
            if (o->took) o->took(o->ctx, a, b);
        }
    }
    clip_grid grid;
    memset(&grid, 0, sizeof grid);
    if (big && L >= grid_min_ring && grid_build(&grid, pts, ring, L) == 0) {
        r.g = &grid;
        r.z = NULL;
    } else if (big && L >= Z_MIN_RING) {
        r.z = ring + 3 * cap, r.nz = ring + 4 * cap, r.pz = ring + 5 * cap;
        z_index(&r, L, (uint64_t *)(void *)(ring + 6 * cap));
    }
#define P(i) ring[i]
    uint32_t remaining = L, cur = 0, k = 0;
    /* Looking past straight corners for a true ear costs scan steps; a ring
     * of long collinear runs (a plate of many square holes: 240k points)
     * would take O(n^2) of them, so they are budgeted, and once the budget
     * is spent a straight corner is clipped where it is found. */
    size_t budget = 8 * (size_t)L + 64;
    while (remaining > 3) {
        uint32_t found = UINT32_MAX, flat = UINT32_MAX, avoided = UINT32_MAX, i = cur;
        for (uint32_t step = 0; step < remaining; step++, i = nx[i]) {
            if (flat != UINT32_MAX) {
                if (!budget) break;
                budget--;
            }
            uint32_t a = pv[i], c = nx[i];
            double cr = fcti_orient(pts, P(a), P(i), P(c));
            if (cr == 0 || (cr > 0 && is_ear(&r, a, i, c))) {
                if (avoid && avoid(o->ctx, P(a), P(c))) {
                    if (avoided == UINT32_MAX) avoided = i;
                    continue;
                }
                if (straight(pts, P(a), P(i), P(c), cr)) {
                    if (flat == UINT32_MAX) flat = i;
                    continue;
                }
                found = i;
                break;
            }
        }
        if (found == UINT32_MAX) found = flat;
        if (found == UINT32_MAX && avoided != UINT32_MAX) {
            found = avoided;
            if (o->repeated) o->repeated(o->ctx, P(pv[found]), P(nx[found]));
        }
        if (found == UINT32_MAX) {
            /* No ear (self-intersecting or numerically odd input): clip the
             * most convex corner so that we still terminate; one whose
             * diagonal is not to be avoided if there is one. */
            double best = -INFINITY, best_ok = -INFINITY;
            uint32_t found_ok = UINT32_MAX;
            i = cur;
            for (uint32_t step = 0; step < remaining; step++, i = nx[i]) {
                double cr = fcti_orient(pts, P(pv[i]), P(i), P(nx[i]));
                if (cr > best || found == UINT32_MAX) {
                    best = cr;
                    found = i;
                }
                if (avoid && (cr > best_ok || found_ok == UINT32_MAX) &&
                    !avoid(o->ctx, P(pv[i]), P(nx[i]))) {
                    best_ok = cr;
                    found_ok = i;
                }
            }
            if (avoid) {
                if (found_ok != UINT32_MAX) found = found_ok;
                else if (o->repeated) o->repeated(o->ctx, P(pv[found]), P(nx[found]));
            }
        }
        uint32_t a = pv[found], c = nx[found];
        if (o && o->took) o->took(o->ctx, P(a), P(c));
        tri[3 * k] = P(a);
        tri[3 * k + 1] = P(found);
        tri[3 * k + 2] = P(c);
        k++;
        nx[a] = c;
        pv[c] = a;
        if (r.z) {
            if (r.pz[found] != UINT32_MAX) r.nz[r.pz[found]] = r.nz[found];
            if (r.nz[found] != UINT32_MAX) r.pz[r.nz[found]] = r.pz[found];
        }
        if (r.g) {
            clip_grid *g = r.g;
            if (g->cpv[found] != UINT32_MAX) g->cnx[g->cpv[found]] = g->cnx[found];
            else g->head[g->cell[found]] = g->cnx[found];
            if (g->cnx[found] != UINT32_MAX) g->cpv[g->cnx[found]] = g->cpv[found];
        }
        remaining--;
        /* From c each next ear shares the corner a: a fan.  On a long ring
         * its triangles grow until one spans the polygon and every ear
         * test looks at the whole ring (quadratic), so there the scan goes
         * on from the corner after c, clipping every other corner in a
         * round, each ear small.  Short rings keep the fan, which finds true
         * ears past collinear runs sooner and so leaves fewer slivers. */
        cur = L >= ZIGZAG_MIN_RING ? nx[c] : c;
    }
    tri[3 * k] = P(pv[cur]);
    tri[3 * k + 1] = P(cur);
    tri[3 * k + 2] = P(nx[cur]);
    k++;
#undef P
    free(ring);
    free(grid.head);
    free(grid.cnx);
    return (int)k;
}
