/* Polygons with holes in 2D: bridging holes into one ring, then ear clipping.
 *
 * Used for input polygon faces (mesh.c) and for the polygonization's output
 * polygons.  The input may be degenerate (collinear runs, repeated points,
 * boundaries touching themselves), so nothing here may fail or loop: every
 * step removes one ring vertex, preferring (1) zero-area ears, which never
 * change the covered area, (2) true ears (convex, no other vertex inside or
 * on the triangle), and only when neither exists (3) the convex-most vertex.
 * Cost: O(n h) for bridging h holes, O(n^2) typical and O(n^3) worst for
 * clipping, with a cheap test for convex vertices. */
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

/* Is point m inside the interior wedge at ring position j (ring CCW)? */
static int locally_inside(const double *pts, const uint32_t *ring, uint32_t len, uint32_t j,
                          uint32_t m)
{
    uint32_t a = ring[(j + len - 1) % len], q = ring[j], b = ring[(j + 1) % len];
    double x = PX(m), y = PY(m);
    int left_out = orient_pt(pts, q, b, x, y) >= 0; /* left of q->b */
    int left_in = orient_pt(pts, a, q, x, y) >= 0;  /* left of a->q */
    if (orient(pts, a, q, b) >= 0) return left_out && left_in;
    return left_out || left_in;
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
        uint32_t a = ring[j], b = ring[(j + 1) % len];
        double ay = PY(a), by = PY(b);
        if ((ay > my && by > my) || (ay < my && by < my)) continue;
        double x;
        uint32_t cand;
        if (ay == by) { /* horizontal edge on the ray: its nearer end ahead */
            double ax = PX(a), bx = PX(b);
            if (ax >= mx && (bx < mx || ax <= bx)) {
                x = ax;
                cand = j;
            } else if (bx >= mx) {
                x = bx;
                cand = (j + 1) % len;
            } else {
                continue;
            }
        } else {
            x = PX(a) + (my - ay) * (PX(b) - PX(a)) / (by - ay);
            if (x < mx) continue;
            if (ay == my) cand = j;
            else if (by == my) cand = (j + 1) % len;
            else cand = PX(a) >= PX(b) ? j : (j + 1) % len;
        }
        if (x < best_x) {
            best_x = x;
            best = cand;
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
        double px = PX(p), py = PY(p), tmin = INFINITY, dmin = INFINITY;
        for (uint32_t j = 0; j < len; j++) {
            uint32_t q = ring[j];
            double qx = PX(q), qy = PY(q);
            if (qx < mx || qx > (px > best_x ? px : best_x) || q == p || same_pos(pts, q, p))
                continue;
            /* inside (or on) triangle m, (best_x, my), p, either orientation */
            double d1 = (best_x - mx) * (qy - my) - 0 * (qx - mx);
            double d2 = (px - best_x) * (qy - my) - (py - my) * (qx - best_x);
            double d3 = (mx - px) * (qy - py) - (my - py) * (qx - px);
            int neg = d1 < 0 || d2 < 0 || d3 < 0, pos = d1 > 0 || d2 > 0 || d3 > 0;
            if (neg && pos) continue;
            if (qx == mx && qy == my) continue;
            double t = fabs(qy - my) / (qx - mx > 0 ? qx - mx : 1e-300);
            double dd = qx - mx;
            if ((t < tmin || (t == tmin && dd < dmin)) && locally_inside(pts, ring, len, j, m)) {
                tmin = t;
                dmin = dd;
                best = j;
            }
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

int fcti_bridge_holes(uint32_t *ring, const double *pts, const uint32_t *loop_offsets,
                      uint32_t n_loops)
{
    if (n_loops == 0) return 0;
    uint32_t o0 = loop_offsets[0], n0 = loop_offsets[1] - loop_offsets[0];
    int rev = loop_area2(pts, NULL, n0, o0) < 0;
    for (uint32_t i = 0; i < n0; i++) ring[i] = rev ? o0 + n0 - 1 - i : o0 + i;
    uint32_t len = n0;
    if (n_loops == 1) return (int)len;
    hole_key *keys = fcti_malloc_array(n_loops - 1, sizeof *keys);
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
    for (uint32_t h = 0; h < nh; h++) {
        uint32_t l = keys[h].loop, o = loop_offsets[l], n = loop_offsets[l + 1] - o;
        /* holes run clockwise inside a counter-clockwise ring */
        int hrev = loop_area2(pts, NULL, n, o) > 0;
        uint32_t mi = 0; /* position (in hole order) of the rightmost point */
        for (uint32_t i = 1; i < n; i++) {
            uint32_t a = o + (hrev ? n - 1 - i : i), b = o + (hrev ? n - 1 - mi : mi);
            if (PX(a) > PX(b) || (PX(a) == PX(b) && PY(a) > PY(b))) mi = i;
        }
        uint32_t m = o + (hrev ? n - 1 - mi : mi);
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

int fcti_earclip(uint32_t *tri, const double *pts, const uint32_t *loop_offsets, uint32_t n_loops)
{
    if (n_loops == 0) return 0;
    size_t n = loop_offsets[n_loops] - loop_offsets[0];
    size_t cap = n + 2 * (size_t)(n_loops - 1);
    uint32_t *ring = fcti_malloc_array(cap ? cap : 1, 3 * sizeof(uint32_t));
    if (!ring) return FCT_ERR_NOMEM;
    uint32_t *nx = ring + cap, *pv = ring + 2 * cap;
    int len = fcti_bridge_holes(ring, pts, loop_offsets, n_loops);
    if (len < 0) {
        free(ring);
        return len;
    }
    if (len < 3) {
        free(ring);
        return 0;
    }
    uint32_t L = (uint32_t)len;
    for (uint32_t i = 0; i < L; i++) {
        nx[i] = (i + 1) % L;
        pv[i] = (i + L - 1) % L;
    }
#define P(i) ring[i]
    uint32_t remaining = L, cur = 0, k = 0;
    while (remaining > 3) {
        uint32_t found = UINT32_MAX, i = cur;
        for (uint32_t step = 0; step < remaining; step++, i = nx[i]) {
            uint32_t a = pv[i], c = nx[i];
            double cr = orient(pts, P(a), P(i), P(c));
            if (cr == 0) {
                found = i;
                break;
            }
            if (!(cr > 0)) continue;
            int ear = 1;
            for (uint32_t q = nx[c]; q != a && ear; q = nx[q]) {
                uint32_t pq = P(q);
                if (same_pos(pts, pq, P(a)) || same_pos(pts, pq, P(i)) ||
                    same_pos(pts, pq, P(c)))
                    continue;
                if (orient(pts, P(pv[q]), pq, P(nx[q])) > 0) continue; /* convex: never inside */
                if (orient(pts, P(a), P(i), pq) >= 0 && orient(pts, P(i), P(c), pq) >= 0 &&
                    orient(pts, P(c), P(a), pq) >= 0)
                    ear = 0;
            }
            if (ear) {
                found = i;
                break;
            }
        }
        if (found == UINT32_MAX) {
            /* No ear (self-intersecting or numerically odd input): clip the
             * most convex corner so that we still terminate. */
            double best = -INFINITY;
            i = cur;
            for (uint32_t step = 0; step < remaining; step++, i = nx[i]) {
                double cr = orient(pts, P(pv[i]), P(i), P(nx[i]));
                if (cr > best || found == UINT32_MAX) {
                    best = cr;
                    found = i;
                }
            }
        }
        uint32_t a = pv[found], c = nx[found];
        tri[3 * k] = P(a);
        tri[3 * k + 1] = P(found);
        tri[3 * k + 2] = P(c);
        k++;
        nx[a] = c;
        pv[c] = a;
        remaining--;
        cur = c;
    }
    tri[3 * k] = P(pv[cur]);
    tri[3 * k + 1] = P(cur);
    tri[3 * k + 2] = P(nx[cur]);
    k++;
#undef P
    free(ring);
    return (int)k;
}
