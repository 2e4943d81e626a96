/* The re-triangulation's edges (FCT_POLYMESH_TRIANGULATE): the set of
 * edges the output already has, the ear-clipping callbacks that keep a
 * diagonal from repeating one where another ear allows, and the repair of
 * those it could not avoid: repeated diagonals flipped where a neighbour
 * allows, folded pairs dropped (poly_mesh.h). */
#include "poly_mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Two polygons sharing a nearly straight boundary run a-b-c can both clip
 * the ear at b: triangles (a,b,c) and (c,b,a) of different polygons, which
 * would make a-c non-manifold.  The clipper avoids the second (a-c is then
 * an edge already), so this is left only where it had no other ear and no
 * flip could undo it.  The pair covers no area together (opposite
 * orientations: their vector areas and volumes cancel), so both are
 * removed; the rest of the two polygons then meet along a-c and the surface
 * stays closed.  Hash on the sorted vertex triple, O(triangles).  Compacts
 * idx/col in place; returns the new triangle count (or a negative status). */
static int64_t drop_folded_pairs(uint32_t *idx, uint8_t *col, const uint32_t *region_of, size_t nt)
{
    size_t cap = 16;
    while (cap < 2 * nt) cap *= 2;
    uint32_t *slot = fct_malloc_array(cap, sizeof(uint32_t));
    uint8_t *drop = fct_calloc_array(nt ? nt : 1, 1);
    if (!slot || !drop) {
        free(slot);
        free(drop);
        return FCT_ERR_NOMEM;
    }
    for (size_t i = 0; i < cap; i++) slot[i] = FCT_NONE;
    for (size_t t = 0; t < nt; t++) {
        uint32_t a = idx[3 * t], b = idx[3 * t + 1], c = idx[3 * t + 2];
        uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
        uint32_t mid = c < lo ? lo : c > hi ? hi : c;
        lo = c < lo ? c : lo;
        hi = c > hi ? c : hi;
        uint64_t h = ((uint64_t)lo * 0x9E3779B97F4A7C15ull) ^
                     ((uint64_t)mid * 0xC2B2AE3D27D4EB4Full) ^
                     ((uint64_t)hi * 0x165667B19E3779F9ull);
        h ^= h >> 29;
        for (size_t k = (size_t)h & (cap - 1);; k = (k + 1) & (cap - 1)) {
            uint32_t u = slot[k];
            if (u == FCT_NONE) {
                slot[k] = (uint32_t)t;
                break;
            }
            if (u == FCT_NONE - 1) continue; /* tombstone */
            const uint32_t *q = idx + 3 * (size_t)u;
            int same_set = (q[0] == lo || q[1] == lo || q[2] == lo) &&
                           (q[0] == mid || q[1] == mid || q[2] == mid) &&
                           (q[0] == hi || q[1] == hi || q[2] == hi);
            if (!same_set) continue;
            /* Opposite orientation: (a,b,c) is (q1,q0,..) rotated. */
            int opposite =
                (q[0] == b && q[1] == a) || (q[1] == b && q[2] == a) || (q[2] == b && q[0] == a);
            if (opposite && !drop[u] && region_of[u] != region_of[t]) {
                drop[u] = drop[t] = 1;
                slot[k] = FCT_NONE - 1; /* tombstone: keeps later probes going */
            }
            if (drop[t]) break;
        }
    }
    size_t k = 0;
    for (size_t t = 0; t < nt; t++) {
        if (drop[t]) continue;
        if (k != t) {
            memmove(idx + 3 * k, idx + 3 * t, 3 * sizeof(uint32_t));
            if (col) memcpy(col + 4 * k, col + 4 * t, 4);
        }
        k++;
    }
    free(slot);
    free(drop);
    return (int64_t)k;
}

static uint64_t edge_key(uint32_t a, uint32_t b)
{
    return a < b ? (uint64_t)a << 32 | b : (uint64_t)b << 32 | a;
}

static uint64_t filter_bit(uint32_t v)
{
    return (uint64_t)1 << (((uint64_t)v * 0x9E3779B97F4A7C15ull) >> 58);
}

/* For edges between vertices below n_vertices; room for `hint` edges to
 * start with. */
static int edge_set_init(fcti_edge_set *s, uint32_t n_vertices, size_t hint)
{
    memset(s, 0, sizeof *s);
    s->cap = hint > 8 ? 2 * hint : 16;
    s->filter = fct_calloc_array((size_t)n_vertices + 1, sizeof *s->filter);
    s->deg = fct_calloc_array((size_t)n_vertices + 1, sizeof *s->deg);
    s->head = fct_malloc_array((size_t)n_vertices + 1, sizeof *s->head);
    s->other = fct_malloc_array(s->cap, sizeof *s->other);
    s->next = fct_malloc_array(s->cap, sizeof *s->next);
    if (!s->filter || !s->deg || !s->head || !s->other || !s->next) return FCT_ERR_NOMEM;
    memset(s->head, 0xff, ((size_t)n_vertices + 1) * sizeof *s->head);
    return FCT_OK;
}

void fcti_edge_set_free(fcti_edge_set *s)
{
    free(s->filter);
    free(s->deg);
    free(s->head);
    free(s->other);
    free(s->next);
}

static int edge_set_has(const fcti_edge_set *s, uint32_t a, uint32_t b)
{
    if (a == b || !(s->filter[a] & filter_bit(b)) || !(s->filter[b] & filter_bit(a))) return 0;
    if (s->deg[b] < s->deg[a]) {
        uint32_t t = a;
        a = b, b = t;
    }
    for (uint32_t k = s->head[a]; k != UINT32_MAX; k = s->next[k])
        if (s->other[k] == b) return 1;
    return 0;
}

static void edge_set_add(fcti_edge_set *s, uint32_t a, uint32_t b)
{
    if (a == b || edge_set_has(s, a, b)) return;
    if (s->n + 2 > s->cap) {
        size_t cap = 2 * s->cap;
        uint32_t *o = cap <= UINT32_MAX ? fct_realloc_array(s->other, cap, sizeof *o) : NULL;
        if (o) s->other = o;
        uint32_t *nx = o ? fct_realloc_array(s->next, cap, sizeof *nx) : NULL;
        if (nx) s->next = nx;
        if (!o || !nx) {
            s->nomem = 1;
            return;
        }
        s->cap = cap;
    }
    const uint32_t ends[2] = {a, b};
    for (int j = 0; j < 2; j++) {
        uint32_t v = ends[j], w = ends[1 - j];
        s->other[s->n] = w;
        s->next[s->n] = s->head[v];
        s->head[v] = (uint32_t)s->n++;
        s->deg[v]++;
        s->filter[v] |= filter_bit(w);
    }
}

static int avoid_edge(void *ctx, uint32_t a, uint32_t b)
{
    const fcti_avoid_ctx *c = ctx;
    return edge_set_has(c->set, c->ids[a], c->ids[b]);
}

typedef struct edge_use {
    uint64_t key;
    uint32_t tri;
    uint32_t up; /* the triangle runs the edge from its smaller vertex */
} edge_use;

static int cmp_edge_use(const void *x, const void *y)
{
    const edge_use *a = x, *b = y;
    if (a->key != b->key) return a->key < b->key ? -1 : 1;
    return a->tri < b->tri ? -1 : a->tri > b->tri;
}

/* Where triangle t runs a -> b, rotate it to (a, b, third); 0 if it does not. */
static int rotate_to(uint32_t *t, uint32_t a, uint32_t b)
{
    for (int j = 0; j < 3; j++)
        if (t[j] == a && t[(j + 1) % 3] == b) {
            uint32_t c = t[(j + 2) % 3];
            t[0] = a, t[1] = b, t[2] = c;
            return 1;
        }
    return 0;
}

/* Is triangle (a, b, c) of output vertices turned along n? */
static int faces_along(const double *pos, uint32_t a, uint32_t b, uint32_t c, const double *n)
{
    const double *x = pos + 3 * (size_t)a, *y = pos + 3 * (size_t)b, *z = pos + 3 * (size_t)c;
    double u[3] = {y[0] - x[0], y[1] - x[1], y[2] - x[2]};
    double w[3] = {z[0] - x[0], z[1] - x[1], z[2] - x[2]};
    return (u[1] * w[2] - u[2] * w[1]) * n[0] + (u[2] * w[0] - u[0] * w[2]) * n[1] +
               (u[0] * w[1] - u[1] * w[0]) * n[2] >
           0;
}

/* The clipper repeats an edge the mesh already has when no other ear is
 * left in a polygon, and a hole's bridge can land on one: that edge then
 * has four triangles.  Flip it inside one polygon that has it as a
 * diagonal: triangles (u, v, b1) and (v, u, b2) become (u, b2, b1) and
 * (b2, v, b1), provided b1-b2 is a new edge and, when `strict`, neither new
 * triangle turns against the polygon's plane.  (A flip across a non-convex
 * quad folds the two triangles over each other but keeps their vector
 * area, the volume and the orientation: the non-strict pass prefers that
 * to a non-manifold edge.)  The candidates are the triangles `cand` (n)
 * that had a repeated edge in `rep` (a flip moves edges only between its
 * two triangles, both candidates, and its new edge is new); `e` has room
 * for their 3 n edge uses.  One pass; *n_flips says whether it did
 * anything.  Returns the number of edges still repeated. */
static size_t flip_pass(uint32_t *idx, const uint32_t *region_of, const uint32_t *cand, size_t n,
                        const fct_polygonization *p, fcti_edge_set *es, const fcti_edge_set *rep,
                        edge_use *e, int strict, size_t *n_flips)
{
    size_t ne = 0, left = 0;
    *n_flips = 0;
    for (size_t c = 0; c < n; c++)
        for (int j = 0; j < 3; j++) {
            uint32_t a = idx[3 * (size_t)cand[c] + j], b = idx[3 * (size_t)cand[c] + (j + 1) % 3];
            if (!edge_set_has(rep, a, b)) continue;
            e[ne].key = edge_key(a, b);
            e[ne].tri = cand[c];
            e[ne++].up = a < b;
        }
    qsort(e, ne, sizeof *e, cmp_edge_use);
    for (size_t i = 0; i < ne;) {
        size_t j = i + 1;
        while (j < ne && e[j].key == e[i].key) j++;
        size_t uses = j - i;
        /* Pair each up-use with a down-use of the same polygon. */
        for (size_t x = i; x < j && uses > 2; x++) {
            if (!e[x].up) continue;
            for (size_t y = i; y < j; y++) {
                if (e[y].up || region_of[e[y].tri] != region_of[e[x].tri]) continue;
                uint32_t u = (uint32_t)(e[i].key >> 32), v = (uint32_t)e[i].key;
                uint32_t *t1 = idx + 3 * (size_t)e[x].tri, *t2 = idx + 3 * (size_t)e[y].tri;
                if (!rotate_to(t1, u, v) || !rotate_to(t2, v, u)) continue; /* flipped already */
                uint32_t b1 = t1[2], b2 = t2[2];
                const double *nr = p->plane + 4 * (size_t)region_of[e[x].tri];
                if (b1 == b2 || edge_set_has(es, b1, b2) ||
                    (strict && (!faces_along(p->vertices, u, b2, b1, nr) ||
                                !faces_along(p->vertices, b2, v, b1, nr))))
                    continue;
                t1[0] = u, t1[1] = b2, t1[2] = b1;
                t2[0] = b2, t2[1] = v, t2[2] = b1;
                edge_set_add(es, b1, b2);
                ++*n_flips;
                uses -= 2;
                break;
            }
        }
        if (uses > 2) left++;
        i = j;
    }
    return left;
}

/* Flip passes (strict first) over the triangles holding one of the n_rep
 * edges `rep_keys` until none is repeated or a pass changes nothing.
 * O(t) to find the candidates, then O(c log c) per pass.  Returns the
 * number of edges still repeated, or a negative status. */
static int64_t flip_repeated_diagonals(uint32_t *idx, const uint32_t *region_of, size_t nt,
                                       const fct_polygonization *p, fcti_edge_set *es,
                                       const uint64_t *rep_keys, size_t n_rep)
{
    fcti_edge_set rep;
    uint32_t *cand = NULL;
    edge_use *e = NULL;
    size_t n = 0, cap = 64;
    int64_t left = -1;
    int rc_rep = edge_set_init(&rep, p->n_vout, n_rep);
    if (rc_rep || !(cand = fct_malloc_array(cap, sizeof *cand))) {
        left = FCT_ERR_NOMEM;
        goto done;
    }
    for (size_t i = 0; i < n_rep; i++)
        edge_set_add(&rep, (uint32_t)(rep_keys[i] >> 32), (uint32_t)rep_keys[i]);
    if (rep.nomem) {
        left = FCT_ERR_NOMEM;
        goto done;
    }
    for (size_t t = 0; t < nt; t++) {
        const uint32_t *q = idx + 3 * t;
        if (!edge_set_has(&rep, q[0], q[1]) && !edge_set_has(&rep, q[1], q[2]) &&
            !edge_set_has(&rep, q[2], q[0]))
            continue;
        if (n == cap) {
            uint32_t *g = fct_realloc_array(cand, 2 * cap, sizeof *cand);
            if (!g) {
                left = FCT_ERR_NOMEM;
                goto done;
            }
            cand = g;
            cap *= 2;
        }
        cand[n++] = (uint32_t)t;
    }
    if (!(e = fct_malloc_array(3 * n + 1, sizeof *e))) {
        left = FCT_ERR_NOMEM;
        goto done;
    }
    left = (int64_t)n_rep;
    for (int strict = 1; left > 0 && strict >= 0; strict--)
        for (int pass = 0; pass < 8 && left > 0; pass++) {
            size_t n_flips;
            left = (int64_t)flip_pass(idx, region_of, cand, n, p, es, &rep, e, strict, &n_flips);
            if (!n_flips) break;
        }
done:
    fcti_edge_set_free(&rep);
    free(cand);
    free(e);
    return left;
}

static void note_taken(void *ctx, uint32_t a, uint32_t b)
{
    fcti_avoid_ctx *c = ctx;
    edge_set_add(c->set, c->ids[a], c->ids[b]);
}

static void note_repeated(void *ctx, uint32_t a, uint32_t b)
{
    fcti_avoid_ctx *c = ctx;
    if (c->n_rep == c->cap_rep) {
        size_t cap = c->cap_rep ? 2 * c->cap_rep : 64;
        uint64_t *r = fct_realloc_array(c->rep, cap, sizeof *r);
        if (!r) {
            c->nomem = 1;
            return;
        }
        c->rep = r;
        c->cap_rep = cap;
    }
    c->rep[c->n_rep++] = edge_key(c->ids[a], c->ids[b]);
}

/* Triangulate mode: every loop edge is an edge the mesh already has, so a
 * diagonal repeating one is avoided where an ear allows. */
int fcti_loop_edges(fcti_edge_set *es, const fct_polygonization *p, size_t n_faces)
{
    /* Loop edges (P_s at most, each met twice) and diagonals (fewer
     * than the triangles). */
    int rc = edge_set_init(es, p->n_vout, p->polygon_space / 2 + n_faces + 16);
    if (rc) return rc;
    for (uint32_t l = 0; l < p->n_loops; l++) {
        uint32_t a = p->loop_offsets[l], b = p->loop_offsets[l + 1];
        for (uint32_t i = a; i < b; i++)
            edge_set_add(es, p->loop_verts[i], p->loop_verts[i + 1 < b ? i + 1 : a]);
    }
    return FCT_OK;
}

/* Triangulate mode: flip the diagonals that repeat an edge of the mesh
 * where a neighbour allows, then drop folded pairs (a folded pair repeats
 * its diagonal too, so only then). */
int fcti_fix_repeats(size_t *nf, uint32_t *idx, uint8_t *col, const uint32_t *region_of,
                     const fct_polygonization *p, fcti_edge_set *es, const fcti_avoid_ctx *ac)
{
    int64_t left = flip_repeated_diagonals(idx, region_of, *nf, p, es, ac->rep, ac->n_rep);
    if (left < 0 || es->nomem) return left < 0 ? (int)left : FCT_ERR_NOMEM;
    int64_t kept = drop_folded_pairs(idx, col, region_of, *nf);
    if (kept < 0) return (int)kept;
    *nf = (size_t)kept;
    return FCT_OK;
}

fcti_clip_opts fcti_avoid_opts(fcti_avoid_ctx *ac)
{
    fcti_clip_opts co = {1, avoid_edge, note_repeated, note_taken, ac};
    return co;
}
