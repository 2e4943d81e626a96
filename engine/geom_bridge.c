/* Polygons with holes in 2D, first step: bridging the holes to the outer
 * loop into one ring (fcti_bridge_holes), which ear clipping then cuts into
 * triangles (geom_earclip.c).
 *
 * The input may be degenerate (collinear runs, repeated points, boundaries
 * touching themselves), so nothing here may fail on it.  Cost: O(n h) for
 * h < 64 holes, near O(n) beyond for spread-out holes (a linked ring indexed
 * by cells, below). */
#include "geom_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
    int left_out = fcti_orient_pt(pts, q, b, x, y) >= 0; /* left of q->b */
    int left_in = fcti_orient_pt(pts, a, q, x, y) >= 0;  /* left of a->q */
    if (fcti_orient(pts, a, q, b) >= 0) return left_out && left_in;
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
    if (qx < mx || qx > (px > hx ? px : hx) || q == p || fcti_same_pos(pts, q, p)) return 0;
    /* inside (or on) triangle m, (hx, my), p, either orientation */
    double d1 = (hx - mx) * (qy - my) - 0 * (qx - mx);
    double d2 = (px - hx) * (qy - my) - (py - my) * (qx - hx);
    double d3 = (mx - px) * (qy - py) - (my - py) * (qx - px);
    int neg = d1 < 0 || d2 < 0 || d3<0, pos = d1> 0 || d2 > 0 || d3 > 0;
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
        if ((ring[j] == pt || fcti_same_pos(pts, ring[j], pt)) &&
            locally_inside(pts, ring, len, j, m))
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
 * to make room: O(n h), seconds for tens of thousands of holes.  Here the ring is a doubly linked
 * list of nodes and the plane is cut into square cells, about one per point: every edge is listed
 * in the cells it crosses, every node in its cell.  The ray from m walks the cells of m's row
 * rightwards and stops one cell past its best hit; the points that may hide the hit lie in the
 * cells of the triangle (m, hit, p). So a hole costs a few cells' worth when holes are spread out
 * (whole rows would make it O(h sqrt(n))).  The tests are the array version's (ray_hit, hides,
 * wedge_inside); only ties between equal candidates are met in cell order instead of ring order,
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
    uint32_t *head; /* per cell: first entry, or UINT32_MAX */
    uint32_t *id;   /* entry -> node */
    uint32_t *next; /* entry -> next entry of the same cell */
    size_t n, cap;
} cell_list;

typedef struct lring {
    const double *pts;
    uint32_t *pt, *nx, *pv; /* node -> point, next node, previous node */
    uint32_t n_nodes;
    cell_list edges, nodes; /* edge from node a to nx[a]; node positions */
    uint32_t rows, cols;    /* cells: rows x cols, row-major */
    double x0, y0, scale;   /* cell size 1 / scale */
} lring;

static uint32_t row_of(const lring *r, double y)
{
    return fcti_cell_coord(y, r->y0, r->scale, r->rows);
}
static uint32_t col_of(const lring *r, double x)
{
    return fcti_cell_coord(x, r->x0, r->scale, r->cols);
}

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
        if ((r->pt[j] == pt || fcti_same_pos(pts, r->pt[j], pt)) && lring_inside(r, j, m)) return j;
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
    fcti_grid_size(x0, x1, y0, y1, cap, &r.scale, &r.rows, &r.cols);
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
