/* fct_mesh_check: the facts and defects of a mesh, in O(n).
 *
 * Works on the half-edge view.  An edge with two half-edges is manifold,
 * whichever their directions (a misoriented pair joins its triangles as well
 * as a twin pair does); a border edge has one and a non-manifold edge three
 * or more, and the surface is cut there.  Around a vertex, the corners of
 * the triangles joined through manifold edges form fans: a union-find over
 * corners (half-edge h is the corner of its triangle at its origin) finds
 * them, whatever the winding.  An open fan ends at two cut edges; linking
 * those two gives the boundary loops, counted as the linked sets holding at
 * least one border edge.  No walk depends on consistent winding, so nothing
 * can loop forever at non-manifold vertices or inconsistent faces.
 */
#include "engine_internal.h"
#include "halfedge_internal.h"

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

void fcti_orientation_classes(const fct_mesh *m, const fct_halfedge *he, uint32_t *root,
                              uint8_t *parity, uint8_t *bad)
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
    uint32_t ng = fct_halfedge_cut_edges(he, &off, &hes);
    const uint8_t *kind = fct_halfedge_kinds(he);
    for (uint32_t g = 0; g < ng; g++)
        if (off[g + 1] - off[g] == 2 && kind[hes[off[g]]] == FCT_HE_MISORIENTED)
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

static uint64_t mix64(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static void sorted3(const uint32_t *v, uint32_t s[3])
{
    uint32_t a = v[0], b = v[1], c = v[2], t;
    if (a > b) t = a, a = b, b = t;
    if (b > c) t = b, b = c, c = t;
    if (a > b) t = a, a = b, b = t;
    s[0] = a, s[1] = b, s[2] = c;
}

/* Triangles whose vertex set repeats an earlier triangle's: open addressing
 * on the sorted triple, O(n) expected. */
static int count_duplicates(const fct_mesh *m, uint32_t *out)
{
    const uint32_t nt = m->n_triangles;
    size_t cap = 16;
    while (cap < 2 * (size_t)nt) cap *= 2;
    uint32_t *tab = fcti_big_alloc(cap, sizeof *tab, 0);
    if (!tab) return FCT_ERR_NOMEM;
    memset(tab, 0xff, cap * sizeof *tab);
    uint32_t dup = 0;
    for (uint32_t t = 0; t < nt; t++) {
        uint32_t s[3];
        sorted3(m->triangles + 3 * (size_t)t, s);
        uint64_t key = mix64(((uint64_t)s[0] << 32 | s[1]) ^ mix64(s[2] + 0x9E3779B97F4A7C15ull));
        size_t i = (size_t)key & (cap - 1);
        for (;;) {
            if (tab[i] == FCT_NONE) {
                tab[i] = t;
                break;
            }
            uint32_t o[3];
            sorted3(m->triangles + 3 * (size_t)tab[i], o);
            if (o[0] == s[0] && o[1] == s[1] && o[2] == s[2]) {
                dup++;
                break;
            }
            i = (i + 1) & (cap - 1);
        }
    }
    free(tab);
    *out = dup;
    return FCT_OK;
}

/* Corner of half-edge h's triangle at vertex x, an end of h. */
static uint32_t corner_at(const uint32_t *tri, uint32_t h, uint32_t x)
{
    return tri[h] == x ? h : fct_he_next(h);
}

/* Boundary loops and fans per vertex.  fans[v] (saturating at 2) receives
 * the number of fans at v.  Returns the loop count, or a negative status.
 * Temporary memory: three arrays of 4 bytes per half-edge. */
static int64_t fans_and_loops(const fct_mesh *m, const fct_halfedge *he, uint8_t *fans)
{
    const size_t nh = 3 * (size_t)m->n_triangles;
    const uint32_t *tri = m->triangles, *tw = fct_halfedge_twins(he);
    const uint8_t *kind = fct_halfedge_kinds(he);
    int64_t loops = 0;
    uint32_t *cuf = fcti_big_alloc(nh, sizeof *cuf, 0);    /* corners -> fan */
    uint32_t *attach = fcti_big_alloc(nh, sizeof *attach, 0); /* fan -> first cut end */
    uint32_t *luf = fcti_big_alloc(nh, sizeof *luf, 0);    /* cut half-edges -> loop */
    if (!cuf || !attach || !luf) {
        loops = FCT_ERR_NOMEM;
        goto done;
    }
    for (size_t h = 0; h < nh; h++) {
        cuf[h] = luf[h] = (uint32_t)h;
        attach[h] = FCT_NONE;
    }
    /* Twins a: x->y, b: y->x join the corners at x (a, next b) and at y. */
    for (size_t i = 0; i < nh; i++) {
        uint32_t a = (uint32_t)i, b = tw[a];
        if (b == FCT_NONE || b < a) continue;
        uf_union(cuf, a, fct_he_next(b));
        uf_union(cuf, fct_he_next(a), b);
    }
    /* Misoriented pairs a, b, both x->y: corners a, b at x and their nexts at y. */
    const uint32_t *off, *hes;
    uint32_t ng = fct_halfedge_cut_edges(he, &off, &hes);
    for (uint32_t g = 0; g < ng; g++) {
        if (off[g + 1] - off[g] != 2 || kind[hes[off[g]]] != FCT_HE_MISORIENTED) continue;
        uint32_t a = hes[off[g]], b = hes[off[g] + 1];
        uf_union(cuf, a, b);
        uf_union(cuf, fct_he_next(a), fct_he_next(b));
    }
    for (size_t h = 0; h < nh; h++)
        if (uf_find(cuf, (uint32_t)h) == h && fans[tri[h]] < 2) fans[tri[h]]++;
    /* Corners form paths and cycles around a vertex (each corner has two
     * edges there, each manifold edge joins two corners), so an open fan has
     * exactly two cut ends: link them.  Loops are the linked sets. */
    for (size_t i = 0; i < nh; i++) {
        uint32_t h = (uint32_t)i;
        if (kind[h] != FCT_HE_BORDER && kind[h] != FCT_HE_NONMANIFOLD) continue;
        uint32_t x = tri[h], y = tri[fct_he_next(h)];
        for (int e = 0; e < 2; e++) {
            uint32_t r = uf_find(cuf, corner_at(tri, h, e ? y : x));
            if (attach[r] == FCT_NONE) attach[r] = h;
            else uf_union(luf, attach[r], h);
        }
    }
    /* attach is free again: flag the loops holding a border edge. */
    for (size_t h = 0; h < nh; h++) attach[h] = 0;
    for (size_t h = 0; h < nh; h++)
        if (kind[h] == FCT_HE_BORDER) attach[uf_find(luf, (uint32_t)h)] = 1;
    for (size_t h = 0; h < nh; h++) loops += attach[h];
done:
    free(cuf);
    free(attach);
    free(luf);
    return loops;
}

int fct_mesh_check(fct_check_report *rep, const fct_mesh *m, const fct_halfedge *he)
{
    int rc = FCT_OK;
    uint8_t *fans = NULL, *parity = NULL, *bad = NULL;
    uint32_t *comp = NULL, *oroot = NULL;
    if (!rep || !m || !he || fct_halfedge_mesh(he) != m)
        return fct_error_set(FCT_ERR_INVALID, "check: NULL argument or half-edges of another mesh");
    memset(rep, 0, sizeof *rep);
    const uint32_t nt = m->n_triangles, nv = m->n_vertices;
    const size_t nh = 3 * (size_t)nt;
    const uint32_t *tw = fct_halfedge_twins(he);
    fct_halfedge_counts c;
    fct_halfedge_counts_get(he, &c);
    rep->vertices = nv;
    rep->faces = m->n_faces;
    rep->triangles = nt;
    rep->edges = c.edges;
    rep->border_edges = c.border_edges;
    rep->nonmanifold_edges = c.nonmanifold_edges;
    rep->misoriented_edges = c.misoriented_edges;

    fans = fcti_big_alloc(nv, 1, 1);
    comp = fcti_big_alloc(nt, sizeof *comp, 0);
    oroot = fcti_big_alloc(nt, sizeof *oroot, 0);
    parity = fcti_big_alloc(nt, 1, 0);
    bad = fcti_big_alloc(nt, 1, 1);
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
    if ((rc = count_duplicates(m, &rep->duplicate_faces))) goto done;

    /* Components: triangles sharing any edge, cut or not. */
    for (uint32_t t = 0; t < nt; t++) comp[t] = t;
    for (size_t h = 0; h < nh; h++)
        if (tw[h] != FCT_NONE && tw[h] > h) uf_union(comp, (uint32_t)(h / 3), tw[h] / 3);
    {
        const uint32_t *off, *hes;
        uint32_t ng = fct_halfedge_cut_edges(he, &off, &hes);
        for (uint32_t g = 0; g < ng; g++)
            for (uint32_t k = off[g] + 1; k < off[g + 1]; k++)
                uf_union(comp, hes[off[g]] / 3, hes[k] / 3);
    }
    for (uint32_t t = 0; t < nt; t++) rep->components += uf_find(comp, t) == t;

    /* Orientability: 2-colouring through twins and misoriented pairs. */
    fcti_orientation_classes(m, he, oroot, parity, bad);
    rep->orientable = 1;
    for (uint32_t t = 0; t < nt; t++)
        if (oroot[t] == t && bad[t]) rep->orientable = 0;

    rep->closed = nt > 0 && c.border_edges == 0 && c.nonmanifold_edges == 0;
    rep->euler = (int64_t)used - (int64_t)c.edges + (int64_t)nt;
    rep->genus = -1;
    if (rep->closed && rep->orientable) {
        int64_t g2 = 2 * (int64_t)rep->components - rep->euler;
        if (g2 >= 0 && g2 % 2 == 0) rep->genus = (int)(g2 / 2);
    }
    fct_mesh_bbox(m, rep->bbox_lo, rep->bbox_hi);
    double vol = 0.0;
    fct_mesh_area_volume(m, &rep->area, &vol);
    rep->volume = rep->closed && c.misoriented_edges == 0 ? vol : NAN;

done:
    free(fans);
    free(comp);
    free(oroot);
    free(parity);
    free(bad);
    return rc;
}
