/* Polygons with holes in 2D: bridging holes into one ring, then ear clipping.
 *
 * Used for input polygon faces (mesh.c) and for the polygonization's output
 * polygons.  The input may be degenerate (collinear runs, repeated points,
 * boundaries touching themselves), so nothing here may fail or loop: every
 * step removes one ring vertex.  It takes, in this order, (1) the first true
 * ear (convex, no other vertex inside or on the triangle) or zero-area spike
 * or repeated point from the last clip on, (2) a straight corner in a
 * collinear run (a zero-area ear: it never changes the covered area, but
 * its triangle is a sliver; looked past within a budget of scan steps),
 * and only when neither exists (3) the convex-most vertex.
 * Cost: O(n h) for bridging h < 64 holes, near O(n) beyond for spread-out
 * holes (cells, below); clipping tests ears against a grid of the ring's
 * points, so it is near O(n) where the ears stay small (from 4096 points
 * the scan steps on after each clip to keep them small), O(n^2) at worst
 * in ear tests, and O(n^3) for self-overlapping rings. */
#include "engine_internal.h"

#include <math.h>
#include <string.h>

#define PX(i) pts[2 * (size_t)(i)]
#define PY(i) pts[2 * (size_t)(i) + 1]

/* Twice the signed area of triangle (a, b, c): > 0 for a left turn. */
static double orient(const double *pts, uint32_t a, uint32_t b, uint32_t c)
{
    return (PX(b) - PX(a)) * (PY(c) - PY(a)) - (PY(b) - PY(a)) * (PX(c) - PX(a));
}

static double orient_pt(const double *pts, uint32_t a, uint32_t b, double x, double y)
{
    return (PX(b) - PX(a)) * (y - PY(a)) - (PY(b) - PY(a)) * (x - PX(a));
}

static int same_pos(const double *pts, uint32_t a, uint32_t b)
{
    return PX(a) == PX(b) && PY(a) == PY(b);
}

static double loop_area2(const double *pts, const uint32_t *idx, uint32_t n, uint32_t first)
{
    double s = 0;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t a = idx ? idx[i] : first + i, b = idx ? idx[(i + 1) % n] : first + (i + 1) % n;
        s += PX(a) * PY(b) - PX(b) * PY(a);
    }
    return s;
}

/* Is point m inside the interior wedge at q between a (before) and b
 * (after) on a CCW ring? */
static int wedge_inside(const double *pts, uint32_t a, uint32_t q, uint32_t b, uint32_t m)
{
    double x = PX(m), y = PY(m);
    int left_out = orient_pt(pts, q, b, x, y) >= 0; /* left of q->b */
    int left_in = orient_pt(pts, a, q, x, y) >= 0;  /* left of a->q */
    if (orient(pts, a, q, b) >= 0) return left_out && left_in;
    return left_out || left_in;
}

/* Is point m inside the interior wedge at ring position j (ring CCW)? */
static int locally_inside(const double *pts, const uint32_t *ring, uint32_t len, uint32_t j,
                          uint32_t m)
{
    return wedge_inside(pts, ring[(j + len - 1) % len], ring[j], ring[(j + 1) % len], m);
}

/* Where the ray from (mx, my) towards +x meets edge a -> b: returns 0 when
 * it does not; else sets *x and *end (0: a, 1: b), the end the bridge
 * candidate is taken from. */
static int ray_hit(const double *pts, uint32_t a, uint32_t b, double mx, double my, double *x,
                   int *end)
{
    double ay = PY(a), by = PY(b);
    if ((ay > my && by > my) || (ay < my && by < my)) return 0;
    if (ay == by) { /* horizontal edge on the ray: its nearer end ahead */
        double ax = PX(a), bx = PX(b);
        if (ax >= mx && (bx < mx || ax <= bx)) {
            *x = ax;
            *end = 0;
        } else if (bx >= mx) {
            *x = bx;
            *end = 1;
        } else {
            return 0;
        }
        return 1;
    }
    *x = PX(a) + (my - ay) * (PX(b) - PX(a)) / (by - ay);
    if (*x < mx) return 0;
    if (ay == my) *end = 0;
    else if (by == my) *end = 1;
    else *end = PX(a) >= PX(b) ? 0 : 1;
    return 1;
}

/* Eberly's refinement: may point q hide p from m, the ray having hit at
 * (hx, my)?  Then *t is its angle measure (smaller: nearer the ray) and *dd
 * its distance along x. */
static int hides(const double *pts, uint32_t q, uint32_t p, uint32_t m, double hx, double *t,
                 double *dd)
{
    double mx = PX(m), my = PY(m), px = PX(p), py = PY(p), qx = PX(q), qy = PY(q);
    if (qx < mx || qx > (px > hx ? px : hx) || q == p || same_pos(pts, q, p)) return 0;
    /* inside (or on) triangle m, (hx, my), p, either orientation */
    double d1 = (hx - mx) * (qy - my) - 0 * (qx - mx);
    double d2 = (px - hx) * (qy - my) - (py - my) * (qx - hx);
    double d3 = (mx - px) * (qy - py) - (my - py) * (qx - px);
    int neg = d1 < 0 || d2 < 0 || d3 < 0, pos = d1 > 0 || d2 > 0 || d3 > 0;
    if (neg && pos) return 0;
    if (qx == mx && qy == my) return 0;
    *t = fabs(qy - my) / (qx - mx > 0 ? qx - mx : 1e-300);
    *dd = qx - mx;
    return 1;
}

typedef struct hole_key {
    double maxx;
    uint32_t loop;
} hole_key;

static int cmp_hole(const void *x, const void *y)
{
    const hole_key *a = x, *b = y;
    if (a->maxx != b->maxx) return a->maxx > b->maxx ? -1 : 1;
    return a->loop < b->loop ? -1 : a->loop > b->loop;
}

/* Ring position to which hole point m is bridged.  Casts a ray from m
 * towards +x, takes the nearest edge hit, then the vertex of the ring inside
 * the triangle (m, hit, edge end) closest in angle to the ray (Eberly). */
static uint32_t find_bridge(const double *pts, const uint32_t *ring, uint32_t len, uint32_t m)
{
    double mx = PX(m), my = PY(m), best_x = INFINITY;
    uint32_t best = UINT32_MAX;
    for (uint32_t j = 0; j < len; j++) {
        double x;
        int end;
        if (!ray_hit(pts, ring[j], ring[(j + 1) % len], mx, my, &x, &end)) continue;
        if (x < best_x) {
            best_x = x;
            best = end ? (j + 1) % len : j;
        }
    }
    if (best == UINT32_MAX) {
        /* No edge to the right (degenerate or hole outside): nearest vertex. */
        double bd = INFINITY;
        for (uint32_t j = 0; j < len; j++) {
            double dx = PX(ring[j]) - mx, dy = PY(ring[j]) - my, d = dx * dx + dy * dy;
            if (d < bd) {
                bd = d;
                best = j;
            }
        }
        if (best == UINT32_MAX) return 0;
    } else if (!(PY(ring[best]) == my && PX(ring[best]) == best_x)) {
        /* Hit inside an edge: a ring vertex inside triangle (m, hit, p) may
         * hide p; take the one nearest in angle to the ray. */
        uint32_t p = ring[best];
        double tmin = INFINITY, dmin = INFINITY, t, dd;
        for (uint32_t j = 0; j < len; j++)
            if (hides(pts, ring[j], p, m, best_x, &t, &dd) &&
                (t < tmin || (t == tmin && dd < dmin)) && locally_inside(pts, ring, len, j, m)) {
                tmin = t;
                dmin = dd;
                best = j;
            }
    }
    /* Among ring positions holding the same point (bridges made earlier,
     * pinches), use one whose interior wedge contains m. */
    uint32_t pt = ring[best];
    if (locally_inside(pts, ring, len, best, m)) return best;
    for (uint32_t j = 0; j < len; j++)
        if ((ring[j] == pt || same_pos(pts, ring[j], pt)) && locally_inside(pts, ring, len, j, m))
            return j;
    return best;
}

/* Hole loop o .. o + n: whether it is walked backwards (holes run clockwise
 * inside a counter-clockwise ring) into *rev, the position of its rightmost
 * point in walking order into *mi; returns that point. */
static uint32_t hole_start(const double *pts, uint32_t o, uint32_t n, int oriented, int *rev,
                           uint32_t *mi)
{
    int hrev = !oriented && loop_area2(pts, NULL, n, o) > 0;
    uint32_t best = 0;
    for (uint32_t i = 1; i < n; i++) {
        uint32_t a = o + (hrev ? n - 1 - i : i), b = o + (hrev ? n - 1 - best : best);
        if (PX(a) > PX(b) || (PX(a) == PX(b) && PY(a) > PY(b))) best = i;
    }
    *rev = hrev;
    *mi = best;
    return o + (hrev ? n - 1 - best : best);
}

/* ---- many holes: the same search on a linked ring indexed by cells --------
 *
 * The array version scans the whole ring twice per hole and moves its tail
 * to make room: O(n h).  A plate with 40000 holes (240k triangles) took 9 s
 * to bridge.  Here the ring is a doubly linked list of nodes and the plane
 * is cut into square cells, about one per point: every edge is listed in
 * the cells it crosses, every node in its cell.  The ray from m walks the
 * cells of m's row rightwards and stops one cell past its best hit; the
 * points that may hide the hit lie in the cells of the triangle (m, hit, p).
 * So a hole costs a few cells' worth when holes are spread out (a first
 * version with whole rows was O(h sqrt(n)): 7.9 s for 160000 holes).  The
 * tests are the array version's (ray_hit, hides, wedge_inside); only ties
 * between equal candidates are met in cell order instead of ring order,
 * which can choose another of several equally valid bridges. */
#define INDEX_MIN_HOLES 64u
static uint32_t bridge_index_min = INDEX_MIN_HOLES;

void fcti_bridge_index_threshold(uint32_t holes)
{
    bridge_index_min = holes ? holes : INDEX_MIN_HOLES;
}

static int finite_points(const double *pts, const uint32_t *loop_offsets, uint32_t n_loops)
{
    for (uint32_t i = loop_offsets[0]; i < loop_offsets[n_loops]; i++)
        if (!isfinite(PX(i)) || !isfinite(PY(i))) return 0;
    return 1;
}

typedef struct cell_list {
    uint32_t *head;  /* per cell: first entry, or UINT32_MAX */
    uint32_t *id;    /* entry -> node */
    uint32_t *next;  /* entry -> next entry of the same cell */
    size_t n, cap;
} cell_list;

typedef struct lring {
    const double *pts;
    uint32_t *pt, *nx, *pv; /* node -> point, next node, previous node */
    uint32_t n_nodes;
    cell_list edges, nodes; /* edge from node a to nx[a]; node positions */
    uint32_t rows, cols;   /* cells: rows x cols, row-major */
    double x0, y0, scale;  /* cell size 1 / scale */
} lring;

static uint32_t cell_coord(double v, double v0, double scale, uint32_t n)
{
    double f = (v - v0) * scale;
    if (!(f > 0)) return 0;
    return f < (double)(n - 1) ? (uint32_t)f : n - 1;
}

/* Square cells over [x0, x1] x [y0, y1], about one per point of `count`;
 * the longer side gets at most 4 sqrt(count) of them (a thin box: rows or
 * columns only), so there are never many more cells than points.  scale 0
 * (one cell) when the box has no extent or is not finite. */
static void grid_size(double x0, double x1, double y0, double y1, size_t count, double *scale,
                      uint32_t *rows, uint32_t *cols)
{
    double w = x1 - x0, hgt = y1 - y0, side = w > hgt ? w : hgt;
    double nmax = 4 * sqrt((double)count) + 1, cell = sqrt(w * hgt / (double)count);
    if (!(cell >= side / nmax)) cell = side / nmax;
    double sc = cell > 0 ? 1.0 / cell : 0;
    if (!(sc < INFINITY)) sc = 0;
    *scale = sc;
    *rows = sc > 0 ? (uint32_t)(hgt * sc) + 1 : 1;
    *cols = sc > 0 ? (uint32_t)(w * sc) + 1 : 1;
}

static uint32_t row_of(const lring *r, double y) { return cell_coord(y, r->y0, r->scale, r->rows); }
static uint32_t col_of(const lring *r, double x) { return cell_coord(x, r->x0, r->scale, r->cols); }

static int cell_add(cell_list *l, uint32_t cell, uint32_t id)
{
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 1024;
        uint32_t *a = fct_realloc_array(l->id, cap, sizeof *a);
        if (!a) return FCT_ERR_NOMEM;
        l->id = a;
        a = fct_realloc_array(l->next, cap, sizeof *a);
        if (!a) return FCT_ERR_NOMEM;
        l->next = a;
        l->cap = cap;
    }
    l->id[l->n] = id;
    l->next[l->n] = l->head[cell];
    l->head[cell] = (uint32_t)l->n++;
    return FCT_OK;
}

/* List node a's point in its cell and the edge a -> nx[a] in the cells it
 * crosses: per row of its y-span, the columns of its x-range within that
 * row's band, one more on each side for rounding.  O(rows + columns) cells
 * per edge, so long diagonal edges do not fill whole rectangles. */
static int lring_index(lring *r, uint32_t a)
{
    const double *pts = r->pts;
    double xa = PX(r->pt[a]), ya = PY(r->pt[a]);
    double xb = PX(r->pt[r->nx[a]]), yb = PY(r->pt[r->nx[a]]);
    int rc = cell_add(&r->nodes, row_of(r, ya) * r->cols + col_of(r, xa), a);
    double ylo = ya < yb ? ya : yb, yhi = ya < yb ? yb : ya;
    uint32_t r0 = row_of(r, ylo), r1 = row_of(r, yhi);
    for (uint32_t k = r0; k <= r1 && !rc; k++) {
        double xl = xa < xb ? xa : xb, xh = xa < xb ? xb : xa;
        if (ya != yb && r->scale > 0 && r0 != r1) {
            /* the segment's x at the band's ends (clipped to the segment) */
            double b0 = r->y0 + (double)k / r->scale, b1 = r->y0 + (double)(k + 1) / r->scale;
            b0 = b0 < ylo ? ylo : b0, b1 = b1 > yhi ? yhi : b1;
            double u0 = xa + (b0 - ya) * (xb - xa) / (yb - ya);
            double u1 = xa + (b1 - ya) * (xb - xa) / (yb - ya);
            xl = u0 < u1 ? u0 : u1, xh = u0 < u1 ? u1 : u0;
        }
        uint32_t c0 = col_of(r, xl), c1 = col_of(r, xh);
        c0 = c0 > 0 ? c0 - 1 : 0, c1 = c1 + 1 < r->cols ? c1 + 1 : c1;
        for (uint32_t c = c0; c <= c1 && !rc; c++) rc = cell_add(&r->edges, k * r->cols + c, a);
    }
    return rc;
}

static int lring_inside(const lring *r, uint32_t j, uint32_t m)
{
    return wedge_inside(r->pts, r->pt[r->pv[j]], r->pt[j], r->pt[r->nx[j]], m);
}

/* find_bridge on the linked ring: the node after which hole point m goes. */
static uint32_t lring_bridge(const lring *r, uint32_t m)
{
    const double *pts = r->pts;
    double mx = PX(m), my = PY(m), best_x = INFINITY;
    uint32_t best = UINT32_MAX;
    /* Cells of m's row from m's column rightwards, until a cell starts
     * beyond the best hit: a nearer hit would lie in a cell already seen.
     * (Cell starts are computed as the mapping's inverse, so stop one cell
     * late rather than early.) */
    const uint32_t row = row_of(r, my) * r->cols, cm = col_of(r, mx);
    for (uint32_t c = cm > 0 ? cm - 1 : 0; c < r->cols; c++) {
        if (c > 0 && r->scale > 0 && r->x0 + (double)(c - 1) / r->scale > best_x) break;
        for (uint32_t e = r->edges.head[row + c]; e != UINT32_MAX; e = r->edges.next[e]) {
            uint32_t a = r->edges.id[e];
            double x;
            int end;
            if (!ray_hit(pts, r->pt[a], r->pt[r->nx[a]], mx, my, &x, &end)) continue;
            if (x < best_x) {
                best_x = x;
                best = end ? r->nx[a] : a;
            }
        }
    }
    if (best == UINT32_MAX) { /* nothing to the right: nearest vertex (rare) */
        double bd = INFINITY;
        for (uint32_t j = 0; j < r->n_nodes; j++) {
            double dx = PX(r->pt[j]) - mx, dy = PY(r->pt[j]) - my, d = dx * dx + dy * dy;
            if (d < bd) {
                bd = d;
                best = j;
            }
        }
        if (best == UINT32_MAX) return 0;
    } else if (!(PY(r->pt[best]) == my && PX(r->pt[best]) == best_x)) {
        uint32_t p = r->pt[best];
        double px = PX(p), py = PY(p), tmin = INFINITY, dmin = INFINITY, t, dd;
        uint32_t k0 = row_of(r, py < my ? py : my), k1 = row_of(r, py < my ? my : py);
        uint32_t c0 = col_of(r, mx), c1 = col_of(r, px > best_x ? px : best_x);
        for (uint32_t k = k0; k <= k1; k++)
            for (uint32_t c = c0; c <= c1; c++)
                for (uint32_t e = r->nodes.head[k * r->cols + c]; e != UINT32_MAX;
                     e = r->nodes.next[e]) {
                    uint32_t j = r->nodes.id[e];
                    if (hides(pts, r->pt[j], p, m, best_x, &t, &dd) &&
                        (t < tmin || (t == tmin && dd < dmin)) && lring_inside(r, j, m)) {
                        tmin = t;
                        dmin = dd;
                        best = j;
                    }
                }
    }
    uint32_t pt = r->pt[best];
    if (lring_inside(r, best, m)) return best;
    for (uint32_t e = r->nodes.head[row_of(r, PY(pt)) * r->cols + col_of(r, PX(pt))];
         e != UINT32_MAX; e = r->nodes.next[e]) {
        uint32_t j = r->nodes.id[e];
        if ((r->pt[j] == pt || same_pos(pts, r->pt[j], pt)) && lring_inside(r, j, m)) return j;
    }
    return best;
}

/* fcti_bridge_holes for many holes, the outer loop (n0 > 0 points, CCW
 * order in ring[0 .. n0)) already in ring; keys sorted.  Returns the ring
 * length, or a negative status. */
static int bridge_indexed(uint32_t *ring, const double *pts, const uint32_t *loop_offsets,
                          uint32_t n_loops, uint32_t n0, const hole_key *keys, uint32_t nh,
                          int oriented)
{
    size_t cap = (size_t)loop_offsets[n_loops] - loop_offsets[0] + 2 * (size_t)(n_loops - 1);
    lring r;
    memset(&r, 0, sizeof r);
    r.pts = pts;
    int rc = FCT_OK;
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (uint32_t i = loop_offsets[0]; i < loop_offsets[n_loops]; i++) {
        x0 = PX(i) < x0 ? PX(i) : x0;
        x1 = PX(i) > x1 ? PX(i) : x1;
        y0 = PY(i) < y0 ? PY(i) : y0;
        y1 = PY(i) > y1 ? PY(i) : y1;
    }
    grid_size(x0, x1, y0, y1, cap, &r.scale, &r.rows, &r.cols);
    r.x0 = x0, r.y0 = y0;
    size_t n_cells = (size_t)r.rows * r.cols;
    r.pt = fct_malloc_array(cap, 3 * sizeof(uint32_t));
    r.edges.head = fct_malloc_array(n_cells, sizeof(uint32_t));
    r.nodes.head = fct_malloc_array(n_cells, sizeof(uint32_t));
    if (!r.pt || !r.edges.head || !r.nodes.head) {
        rc = FCT_ERR_NOMEM;
        goto done;
    }
    r.nx = r.pt + cap;
    r.pv = r.pt + 2 * cap;
    memset(r.edges.head, 0xff, n_cells * sizeof(uint32_t));
    memset(r.nodes.head, 0xff, n_cells * sizeof(uint32_t));
    for (uint32_t i = 0; i < n0; i++) {
        r.pt[i] = ring[i];
        r.nx[i] = (i + 1) % n0;
        r.pv[i] = (i + n0 - 1) % n0;
    }
    r.n_nodes = n0;
    uint32_t head = 0, len = n0;
    for (uint32_t i = 0; i < n0 && !rc; i++) rc = lring_index(&r, i);
    for (uint32_t h = 0; h < nh && !rc; h++) {
        uint32_t l = keys[h].loop, o = loop_offsets[l], n = loop_offsets[l + 1] - o, mi;
        int hrev;
        uint32_t m = hole_start(pts, o, n, oriented, &hrev, &mi);
        uint32_t p = lring_bridge(&r, m);
        /* ... w, p, x ...  becomes  ... w, p2, m, hole ..., m, p, x ...: the
         * new copy p2 of p's point comes first, so p keeps its edge to x and
         * w's edge ends at the same coordinates: no listed edge changes. */
        uint32_t w = r.pv[p], p2 = r.n_nodes++;
        r.pt[p2] = r.pt[p];
        r.nx[w] = p2;
        r.pv[p2] = w;
        uint32_t prev = p2;
        for (uint32_t i = 0; i <= n; i++) {
            uint32_t k = (mi + i) % n, c = r.n_nodes++;
            r.pt[c] = o + (hrev ? n - 1 - k : k);
            r.nx[prev] = c;
            r.pv[c] = prev;
            prev = c;
        }
        r.nx[prev] = p;
        r.pv[p] = prev;
        if (p == head) head = p2;
        len += n + 2;
        for (uint32_t c = p2; c < r.n_nodes && !rc; c++) rc = lring_index(&r, c);
    }
    if (!rc)
        for (uint32_t i = 0, c = head; i < len; i++, c = r.nx[c]) ring[i] = r.pt[c];
done:
    free(r.pt);
    free(r.edges.head);
    free(r.edges.id);
    free(r.edges.next);
    free(r.nodes.head);
    free(r.nodes.id);
    free(r.nodes.next);
    return rc ? rc : (int)len;
}

int fcti_bridge_holes(uint32_t *ring, const double *pts, const uint32_t *loop_offsets,
                      uint32_t n_loops)
{
    return fcti_bridge_holes_oriented(ring, pts, loop_offsets, n_loops, 0);
}

int fcti_bridge_holes_oriented(uint32_t *ring, const double *pts, const uint32_t *loop_offsets,
                               uint32_t n_loops, int oriented)
{
    if (n_loops == 0) return 0;
    uint32_t o0 = loop_offsets[0], n0 = loop_offsets[1] - loop_offsets[0];
    int rev = !oriented && loop_area2(pts, NULL, n0, o0) < 0;
    for (uint32_t i = 0; i < n0; i++) ring[i] = rev ? o0 + n0 - 1 - i : o0 + i;
    uint32_t len = n0;
    if (n_loops == 1) return (int)len;
    hole_key *keys = fct_malloc_array(n_loops - 1, sizeof *keys);
    if (!keys) return FCT_ERR_NOMEM;
    uint32_t nh = 0;
    for (uint32_t l = 1; l < n_loops; l++) {
        uint32_t o = loop_offsets[l], n = loop_offsets[l + 1] - o;
        if (n == 0) continue;
        double mx = -INFINITY;
        for (uint32_t i = 0; i < n; i++)
            if (PX(o + i) > mx) mx = PX(o + i);
        keys[nh].maxx = mx;
        keys[nh++].loop = l;
    }
    qsort(keys, nh, sizeof *keys, cmp_hole);
    if (nh >= bridge_index_min && len > 0 && finite_points(pts, loop_offsets, n_loops)) {
        int r = bridge_indexed(ring, pts, loop_offsets, n_loops, len, keys, nh, oriented);
        free(keys);
        return r;
    }
    for (uint32_t h = 0; h < nh; h++) {
        uint32_t l = keys[h].loop, o = loop_offsets[l], n = loop_offsets[l + 1] - o, mi;
        int hrev;
        uint32_t m = hole_start(pts, o, n, oriented, &hrev, &mi);
        if (len == 0) { /* no outer loop: keep the points, nothing to bridge */
            for (uint32_t i = 0; i <= n + 1; i++) ring[len++] = m;
            continue;
        }
        uint32_t j = find_bridge(pts, ring, len, m);
        memmove(ring + j + 1 + n + 2, ring + j + 1, (size_t)(len - j - 1) * sizeof *ring);
        for (uint32_t i = 0; i <= n; i++) {
            uint32_t k = (mi + i) % n;
            ring[j + 1 + i] = o + (hrev ? n - 1 - k : k);
        }
        ring[j + 1 + n + 1] = ring[j];
        len += n + 2;
    }
    free(keys);
    return (int)len;
}

/* ---- ear clipping ------------------------------------------------------------ */

/* Rings longer than this index their vertices in z-order (Morton code of the
 * position quantized over the ring's bounding box, as mapbox's earcut does):
 * a vertex inside or on a candidate ear lies in the ear's bounding box, so
 * its code lies between the codes of the box's corners, and the ear test
 * walks only that span of the z-sorted list instead of the whole ring. */
#define Z_MIN_RING 16u

/* Rings of this length and more use a cell grid instead: a Morton span
 * between the corners of a box that straddles a high-order boundary holds
 * most of the ring, and the bridged ring of a plate with 40000 holes spent
 * most of its 0.6 s clipping in such spans.  Cells of about one vertex each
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
    uint32_t *head;          /* per cell: first remaining position, or UINT32_MAX */
    uint32_t *cnx, *cpv;     /* per position: next / previous in its cell */
    uint32_t *cell;          /* per position: its cell */
    uint32_t rows, cols;
    double x0, y0, scale;
} clip_grid;

typedef struct clip_ring {
    const double *pts;
    const uint32_t *ring; /* ring position -> point */
    uint32_t *nx, *pv;    /* ring order */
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
    if (!(orient(pts, ring[a], ring[i], pq) >= 0 && orient(pts, ring[i], ring[c], pq) >= 0 &&
          orient(pts, ring[c], ring[a], pq) >= 0))
        return 0;
    if (same_pos(pts, pq, ring[a]) || same_pos(pts, pq, ring[i]) || same_pos(pts, pq, ring[c]))
        return 0;
    return !(orient(pts, ring[r->pv[q]], pq, ring[r->nx[q]]) > 0);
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
    grid_size(x0, x1, y0, y1, L, &g->scale, &g->rows, &g->cols);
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
        uint32_t c = cell_coord(PY(ring[i]), y0, g->scale, g->rows) * g->cols +
                     cell_coord(PX(ring[i]), x0, g->scale, g->cols);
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
 * four points 30000 times took 34 s), and its triangles cannot be right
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
#define IN_BOX(q) (PX(r->ring[q]) >= x0 && PX(r->ring[q]) <= x1 && PY(r->ring[q]) >= y0 && PY(r->ring[q]) <= y1)
    if (r->g) {
        const clip_grid *g = r->g;
        uint32_t r0 = cell_coord(y0, g->y0, g->scale, g->rows);
        uint32_t r1 = cell_coord(y1, g->y0, g->scale, g->rows);
        uint32_t c0 = cell_coord(x0, g->x0, g->scale, g->cols);
        uint32_t c1 = cell_coord(x1, g->x0, g->scale, g->cols);
        for (uint32_t k = r0; k <= r1; k++)
            for (uint32_t cc = c0; cc <= c1; cc++)
                for (uint32_t q = g->head[k * g->cols + cc]; q != UINT32_MAX; q = g->cnx[q], r->work++)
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
            if (b >= loop_offsets[lo] && b < loop_offsets[lo + 1])
                continue;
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
            double cr = orient(pts, P(a), P(i), P(c));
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
                double cr = orient(pts, P(pv[i]), P(i), P(nx[i]));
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
         * test looks at the whole ring (a convex 160000-gon took 14 s), so
         * there the scan goes on from the corner after c, clipping every
         * other corner in a round, each ear small (0.1 s).  Short rings
         * keep the fan, which finds true ears past collinear runs sooner
         * (the SHREC models' re-triangulations: 3452 slivers left, against
         * 81216 stepping on). */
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
