/* fct_mesh_check: the facts and defects of a mesh, in O(n).
 *
 * Works on the half-edge view.  An edge with two half-edges is manifold,
 * whichever their directions (a misoriented pair joins its triangles as well
 * as a twin pair does); a border edge has one and a non-manifold edge three
 * or more, and the surface is cut there.  Around a vertex, the corners of
 * the triangles joined through manifold edges (half-edge h is the corner of
 * its triangle at its origin) form fans, paths or cycles, walked without
 * assuming a winding: the walk enters a triangle through one of its two
 * edges at the vertex and leaves through the other.  An open fan ends at two
 * cut edges; linking those two gives the boundary loops, counted as the
 * linked sets holding at least one border edge.  Every corner is visited
 * once, so nothing can loop forever at non-manifold vertices or
 * inconsistent faces.
 */
#include "engine_internal.h"
#include "he_internal.h"

#include <math.h>
#include <string.h>

/* Union-find over triangles with path halving. */
static uint32_t uf_find(uint32_t *p, uint32_t x)
{
    while (p[x] != x) {
        p[x] = p[p[x]];
        x = p[x];
    }
    return x;
}

static void uf_union(uint32_t *p, uint32_t a, uint32_t b)
{
    a = uf_find(p, a);
    b = uf_find(p, b);
    if (a == b) return;
    if (a < b) p[b] = a; /* smaller id wins: deterministic roots */
    else p[a] = b;
}

/* Union-find that also keeps each triangle's orientation parity relative to
 * its root (par[x]: parity to p[x]). */
static uint32_t puf_find(uint32_t *p, uint8_t *par, uint32_t x, uint8_t *parity)
{
    /* Two passes: find the root and the parity, then compress. */
    uint32_t r = x;
    uint8_t acc = 0;
    while (p[r] != r) {
        acc ^= par[r];
        r = p[r];
    }
    uint8_t s = acc;
    while (p[x] != r && p[x] != x) {
        uint32_t nx = p[x];
        uint8_t np = par[x];
        p[x] = r;
        par[x] = s;
        s ^= np;
        x = nx;
    }
    *parity = acc;
    return r;
}

/* Join a and b with relative parity d (0: same orientation, 1: one must be
 * flipped).  Returns 1 when that contradicts what is already known. */
static int puf_union(uint32_t *p, uint8_t *par, uint8_t *bad, uint32_t a, uint32_t b, uint8_t d)
{
    uint8_t pa, pb;
    uint32_t ra = puf_find(p, par, a, &pa), rb = puf_find(p, par, b, &pb);
    if (ra == rb) {
        if ((pa ^ pb) != d) {
            bad[ra] = 1;
            return 1;
        }
        return 0;
    }
    if (rb < ra) {
        uint32_t t = ra;
        ra = rb;
        rb = t;
    }
    p[rb] = ra;
    par[rb] = pa ^ pb ^ d;
    bad[ra] |= bad[rb];
    return 0;
}

void fcti_orientation_classes(uint32_t *root, uint8_t *parity, uint8_t *bad, const fct_mesh *m,
                              const fct_halfedge *he)
{
    const uint32_t nt = m->n_triangles;
    const uint32_t *tw = fct_halfedge_twins(he);
    for (uint32_t t = 0; t < nt; t++) {
        root[t] = t;
        parity[t] = 0;
    }
    for (size_t h = 0; h < 3 * (size_t)nt; h++)
        if (tw[h] != FCT_NONE && tw[h] > h)
            puf_union(root, parity, bad, (uint32_t)(h / 3), tw[h] / 3, 0);
    const uint32_t *off, *hes;
    uint32_t ng = fct_halfedge_cut_edges(&off, &hes, he);
    const uint8_t *kind = fct_halfedge_kinds(he);
    for (uint32_t g = 0; g < ng; g++)
        if (off[g + 1] - off[g] == 2 && kind[hes[off[g]]] == FCT_HALFEDGE_MISORIENTED)
            puf_union(root, parity, bad, hes[off[g]] / 3, hes[off[g] + 1] / 3, 1);
    for (uint32_t t = 0; t < nt; t++) {
        uint8_t pt;
        root[t] = puf_find(root, parity, t, &pt);
        parity[t] = pt;
    }
}

/* Whether triangle t has (numerically) zero area: its height over the longest
 * edge is below 1e-12 of that edge's length (scale-free). */
static int degenerate(const fct_mesh *m, uint32_t t)
{
    const uint32_t *v = m->triangles + 3 * (size_t)t;
    const double *p = m->positions + 3 * (size_t)v[0], *q = m->positions + 3 * (size_t)v[1],
                 *r = m->positions + 3 * (size_t)v[2];
    double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    double w[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    double x[3] = {r[0] - q[0], r[1] - q[1], r[2] - q[2]};
    double e = fabs(u[0]) + fabs(u[1]) + fabs(u[2]) + fabs(w[0]) + fabs(w[1]) + fabs(w[2]);
    if (!(e > 0)) return 1; /* all three corners equal */
    if (!(e >= 1e-70 && e <= 1e70)) {
        /* The test compares fourth powers of the edges: in units of a power
         * of two near the triangle's size (exact) they stay in range. */
        double sc = fct_pow2_scale(e, 1);
        for (int i = 0; i < 3; i++) u[i] *= sc, w[i] *= sc, x[i] *= sc;
    }
    double c[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    double c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    double l = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    double l2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    double l3 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    if (l2 > l) l = l2;
    if (l3 > l) l = l3;
    /* |c| = height * longest; degenerate when height <= 1e-12 * longest. */
    return c2 <= 1e-24 * l * l;
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

/* Among `k` half-edges on one edge, the ones that are edge 0 of their
 * triangle and whose triangle has the same third vertex as an earlier
 * triangle: those triangles repeat a vertex set.  Small groups pairwise,
 * large ones (a fan of many triangles on one edge) sorted. */
static int group_duplicates(const uint32_t *tri, const uint32_t *h, uint32_t k, uint32_t *dup)
{
    if (k <= 16) {
        for (uint32_t i = 0; i < k; i++) {
            if (h[i] % 3 != 0) continue;
            for (uint32_t j = 0; j < k; j++)
                if (h[j] / 3 < h[i] / 3 &&
                    tri[fct_halfedge_prev(h[j])] == tri[fct_halfedge_prev(h[i])]) {
                    (*dup)++;
                    break;
                }
        }
        return FCT_OK;
    }
    uint64_t *key = fct_malloc_array(k, sizeof *key);
    if (!key) return FCT_ERR_NOMEM;
    for (uint32_t i = 0; i < k; i++) key[i] = (uint64_t)tri[fct_halfedge_prev(h[i])] << 32 | h[i];
    qsort(key, k, sizeof *key, cmp_u64);
    /* In each run of equal third vertex every triangle but the first
     * (smallest half-edge, so smallest triangle) is a repeat. */
    for (uint32_t i = 0; i < k; i++)
        if (i > 0 && key[i] >> 32 == key[i - 1] >> 32 && (uint32_t)key[i] % 3 == 0) (*dup)++;
    free(key);
    return FCT_OK;
}

/* Triangles with the same vertex set as an earlier one.  Such triangles
 * share all three edges, so looking across edge 0 of each triangle (its
 * twin, or the other members of its cut group) finds them: O(n), no hash. */
static int count_duplicates(const fct_mesh *m, const fct_halfedge *he, uint32_t *out)
{
    const uint32_t nt = m->n_triangles, *tri = m->triangles, *tw = fct_halfedge_twins(he);
    uint32_t dup = 0;
    for (uint32_t t = 0; t < nt; t++) {
        uint32_t h = 3 * t, u = tw[h];
        if (u != FCT_NONE && u / 3 < t && tri[fct_halfedge_prev(u)] == tri[fct_halfedge_prev(h)])
            dup++;
    }
    const uint32_t *off, *hes;
    uint32_t ng = fct_halfedge_cut_edges(&off, &hes, he);
    for (uint32_t g = 0; g < ng; g++) {
        int rc = group_duplicates(tri, hes + off[g], off[g + 1] - off[g], &dup);
        if (rc) return rc;
    }
    *out = dup;
    return FCT_OK;
}

/* Walk around vertex v from the triangle left through half-edge e (an edge
 * of that triangle at v), crossing manifold edges (mate), marking corners.
 * Returns the cut half-edge that ends the fan, or FCT_NONE when the walk
 * came back to corner `start` (a closed fan). */
static uint32_t fan_walk(const uint32_t *mate, const uint32_t *tri, uint8_t *seen, uint32_t v,
                         uint32_t e, uint32_t start, size_t bound)
{
    for (size_t step = 0; step <= bound; step++) {
        uint32_t m = mate[e];
        if (m == FCT_NONE) return e;
        /* A twin ends at v, a misoriented partner starts at v. */
        int starts = tri[m] == v;
        uint32_t corner = starts ? m : fct_halfedge_next(m);
        if (corner == start || seen[corner] & 1) return FCT_NONE;
        seen[corner] |= 1;
        e = starts ? fct_halfedge_prev(m) : corner;
    }
    return FCT_NONE; /* only on a corrupt structure */
}

/* Fans per vertex and boundary loops.  fans[v] (saturating at 2) receives
 * the number of fans at v.  Returns the loop count, or a negative status.
 * Temporary memory per half-edge: the mate (4 bytes), a mark (1 byte) and
 * a union-find slot touched only at cut half-edges. */
static int64_t fans_and_loops(const fct_mesh *m, const fct_halfedge *he, uint8_t *fans)
{
    const size_t nh = 3 * (size_t)m->n_triangles;
    const uint32_t *tri = m->triangles, *tw = fct_halfedge_twins(he);
    const uint8_t *kind = fct_halfedge_kinds(he);
    int64_t loops = 0;
    uint32_t *mate = fct_malloc_array(nh, sizeof *mate);
    uint32_t *luf = fct_malloc_array(nh, sizeof *luf); /* cut half-edges -> loop */
    uint8_t *seen = fct_calloc_array(nh, 1);           /* bit 0 corner seen, bit 1 border loop */
    if (!mate || !luf || !seen) {
        loops = FCT_ERR_NOMEM;
        goto done;
    }
    memcpy(mate, tw, nh * sizeof *mate);
    const uint32_t *off, *hes;
    uint32_t ng = fct_halfedge_cut_edges(&off, &hes, he);
    for (uint32_t g = 0; g < ng; g++) {
        if (off[g + 1] - off[g] != 2 || kind[hes[off[g]]] != FCT_HALFEDGE_MISORIENTED) continue;
        mate[hes[off[g]]] = hes[off[g] + 1];
        mate[hes[off[g] + 1]] = hes[off[g]];
    }
    for (size_t h = 0; h < nh; h++)
        if (mate[h] == FCT_NONE) luf[h] = (uint32_t)h;
    /* Corners form paths and cycles around a vertex (each corner has two
     * edges there, each manifold edge joins two corners): walk each fan
     * both ways from its first corner; an open fan's two cut ends are
     * linked, and loops are the linked sets of cut half-edges. */
    for (size_t i = 0; i < nh; i++) {
        if (seen[i] & 1) continue;
        uint32_t c = (uint32_t)i, v = tri[c];
        seen[c] |= 1;
        if (fans[v] < 2) fans[v]++;
        uint32_t end1 = fan_walk(mate, tri, seen, v, c, c, nh);
        if (end1 == FCT_NONE) continue;
        uint32_t end2 = fan_walk(mate, tri, seen, v, fct_halfedge_prev(c), c, nh);
        if (end2 != FCT_NONE) uf_union(luf, end1, end2);
    }
    for (size_t h = 0; h < nh; h++)
        if (kind[h] == FCT_HALFEDGE_BORDER) seen[uf_find(luf, (uint32_t)h)] |= 2;
    for (size_t h = 0; h < nh; h++) loops += mate[h] == FCT_NONE && luf[h] == h && (seen[h] & 2);
done:
    free(mate);
    free(luf);
    free(seen);
    return loops;
}

/* Components: the orientation classes (already joined across every
 * two-half-edge edge; oroot is a forest of depth one) joined across
 * non-manifold edges too.  comp is scratch of nt entries. */
static uint32_t count_components(uint32_t *comp, const uint32_t *oroot, uint32_t nt,
                                 const fct_halfedge *he)
{
    memcpy(comp, oroot, nt * sizeof *comp);
    const uint32_t *off, *hes;
    uint32_t ng = fct_halfedge_cut_edges(&off, &hes, he);
    for (uint32_t g = 0; g < ng; g++)
        for (uint32_t k = off[g] + 1; k < off[g + 1]; k++)
            uf_union(comp, hes[off[g]] / 3, hes[k] / 3);
    uint32_t n = 0;
    for (uint32_t t = 0; t < nt; t++) n += uf_find(comp, t) == t;
    return n;
}

/* The facts that follow from the counts: closed, Euler characteristic,
 * genus, bounding box, area and volume. */
static void topology(fct_mesh_check_report *rep, const fct_mesh *m, const fct_halfedge_counts *c,
                     uint32_t used)
{
    const uint32_t nt = m->n_triangles;
    rep->closed = nt > 0 && c->border_edges == 0 && c->nonmanifold_edges == 0;
    rep->euler = (int64_t)used - (int64_t)c->edges + (int64_t)nt;
    rep->genus = -1;
    if (rep->closed && rep->orientable) {
        int64_t g2 = 2 * (int64_t)rep->components - rep->euler;
        if (g2 >= 0 && g2 % 2 == 0) rep->genus = (int)(g2 / 2);
    }
    fct_mesh_bbox(rep->bbox_lo, rep->bbox_hi, m);
    double vol = 0.0;
    fct_mesh_area_volume(&rep->area, &vol, m);
    rep->volume = rep->closed && c->misoriented_edges == 0 ? vol : NAN;
}

int fct_mesh_check(fct_mesh_check_report *rep, const fct_mesh *m, const fct_halfedge *he)
{
    int rc = FCT_OK;
    uint8_t *fans = NULL, *parity = NULL, *bad = NULL;
    uint32_t *comp = NULL, *oroot = NULL;
    if (!rep || !m || !he || fct_halfedge_mesh(he) != m)
        return fct_error_set(FCT_ERR_INVALID, "check: NULL argument or half-edges of another mesh");
    memset(rep, 0, sizeof *rep);
    const uint32_t nt = m->n_triangles, nv = m->n_vertices;
    fct_halfedge_counts c;
    fct_halfedge_counts_get(&c, he);
    rep->vertices = nv;
    rep->faces = m->n_faces;
    rep->triangles = nt;
    rep->edges = c.edges;
    rep->border_edges = c.border_edges;
    rep->nonmanifold_edges = c.nonmanifold_edges;
    rep->misoriented_edges = c.misoriented_edges;

    fans = fct_calloc_array(nv, 1);
    comp = fct_malloc_array(nt, sizeof *comp);
    oroot = fct_malloc_array(nt, sizeof *oroot);
    parity = fct_malloc_array(nt, 1);
    bad = fct_calloc_array(nt, 1);
    if (!fans || !comp || !oroot || !parity || !bad) {
        rc = FCT_ERR_NOMEM;
        goto done;
    }

    int64_t loops = fans_and_loops(m, he, fans);
    if (loops < 0) {
        rc = (int)loops;
        goto done;
    }
    rep->border_loops = (uint32_t)loops;
    uint32_t used = 0;
    for (uint32_t v = 0; v < nv; v++) {
        used += fans[v] > 0;
        rep->nonmanifold_vertices += fans[v] > 1;
    }
    rep->unused_vertices = nv - used;

    /* Degenerate triangles, plus input faces dropped for repeating a vertex. */
    for (uint32_t t = 0; t < nt; t++) rep->degenerate_faces += (uint32_t)degenerate(m, t);
    rep->degenerate_faces += m->n_dropped_faces;
    if ((rc = count_duplicates(m, he, &rep->duplicate_faces))) goto done;

    /* Orientability: 2-colouring through twins and misoriented pairs. */
    fcti_orientation_classes(oroot, parity, bad, m, he);
    rep->orientable = 1;
    for (uint32_t t = 0; t < nt; t++)
        if (oroot[t] == t && bad[t]) rep->orientable = 0;
    rep->components = count_components(comp, oroot, nt, he);
    topology(rep, m, &c, used);
done:
    free(fans);
    free(comp);
    free(oroot);
    free(parity);
    free(bad);
    return rc;
}
