/* Half-edges, check and orient on random triangle soups, against brute-force
 * counts computed here in O(n^2) straight from the definitions. */
#include "facet_engine.h"
#include "fct_test.h"

enum { MAXT = 64, MAXV = 40 };

typedef struct brute {
    uint32_t edges, border, nonmanifold, misoriented, duplicates, unused, components;
    uint32_t nonmanifold_vertices;
    uint32_t border_graph_parts; /* connected parts of the graph of border edges */
    int orientable;
} brute;

static uint32_t bf_find(uint32_t *p, uint32_t x)
{
    while (p[x] != x) x = p[x];
    return x;
}
static void bf_union(uint32_t *p, uint32_t a, uint32_t b)
{
    a = bf_find(p, a);
    b = bf_find(p, b);
    if (a != b) p[a] = b;
}

/* Half-edges of triangles tri[0..3nt) on undirected edge {a, b}. */
static uint32_t on_edge(const uint32_t *tri, uint32_t nt, uint32_t a, uint32_t b, uint32_t *hs)
{
    uint32_t k = 0;
    for (uint32_t h = 0; h < 3 * nt; h++) {
        uint32_t x = tri[h], y = tri[fct_halfedge_next(h)];
        if ((x == a && y == b) || (x == b && y == a)) hs[k++] = h;
    }
    return k;
}

static void brute_force(const fct_mesh *m, brute *r)
{
    const uint32_t nt = m->n_triangles, nv = m->n_vertices, *tri = m->triangles;
    uint32_t hs[3 * MAXT], comp[MAXT], par[MAXT], cp[3 * MAXT];
    memset(r, 0, sizeof *r);
    for (uint32_t t = 0; t < nt; t++) comp[t] = t;
    /* Edges: the first half-edge (lowest id) of each undirected edge. */
    for (uint32_t h = 0; h < 3 * nt; h++) {
        uint32_t a = tri[h], b = tri[fct_halfedge_next(h)];
        uint32_t k = on_edge(tri, nt, a, b, hs);
        if (hs[0] != h) continue;
        r->edges++;
        if (k == 1) r->border++;
        if (k > 2) r->nonmanifold++;
        if (k == 2 && tri[hs[0]] == tri[hs[1]]) r->misoriented++;
        for (uint32_t i = 1; i < k; i++) bf_union(comp, hs[0] / 3, hs[i] / 3);
    }
    for (uint32_t t = 0; t < nt; t++) r->components += bf_find(comp, t) == t;
    {
        uint32_t vp[MAXV], on[MAXV] = {0};
        for (uint32_t v = 0; v < nv; v++) vp[v] = v;
        for (uint32_t h = 0; h < 3 * nt; h++) {
            uint32_t a = tri[h], b = tri[fct_halfedge_next(h)];
            if (on_edge(tri, nt, a, b, hs) != 1) continue;
            bf_union(vp, a, b);
            on[a] = on[b] = 1;
        }
        for (uint32_t v = 0; v < nv; v++) r->border_graph_parts += on[v] && bf_find(vp, v) == v;
    }
    for (uint32_t t = 0; t < nt; t++)
        for (uint32_t u = 0; u < t; u++) {
            uint32_t same = 0;
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) same += tri[3 * t + i] == tri[3 * u + j];
            if (same == 3) {
                r->duplicates++;
                break;
            }
        }
    /* Fans: corners at v joined across edges {v, w} with two half-edges. */
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t ncorner = 0;
        for (uint32_t h = 0; h < 3 * nt; h++) cp[h] = h;
        for (uint32_t h = 0; h < 3 * nt; h++) {
            if (tri[h] != v) continue;
            ncorner++;
            /* The two edges of h's triangle at v: h and prev(h). */
            uint32_t e2[2] = {h, fct_halfedge_prev(h)};
            for (int s = 0; s < 2; s++) {
                uint32_t a = tri[e2[s]], b = tri[fct_halfedge_next(e2[s])];
                if (on_edge(tri, nt, a, b, hs) != 2) continue;
                uint32_t o = hs[0] == e2[s] ? hs[1] : hs[0];
                uint32_t oc = tri[o] == v ? o : fct_halfedge_next(o); /* its corner at v */
                bf_union(cp, h, oc);
            }
        }
        if (!ncorner) {
            r->unused++;
            continue;
        }
        uint32_t fans = 0;
        for (uint32_t h = 0; h < 3 * nt; h++) fans += tri[h] == v && bf_find(cp, h) == h;
        r->nonmanifold_vertices += fans > 1;
    }
    /* Orientability: 2-colouring, parity 0 across opposite pairs, 1 across
     * same-direction pairs, by repeated relaxation (small n). */
    for (uint32_t t = 0; t < nt; t++) par[t] = 2; /* unknown */
    r->orientable = 1;
    for (uint32_t s = 0; s < nt; s++) {
        if (par[s] != 2) continue;
        par[s] = 0;
        int changed = 1;
        while (changed) {
            changed = 0;
            for (uint32_t h = 0; h < 3 * nt; h++) {
                uint32_t k = on_edge(tri, nt, tri[h], tri[fct_halfedge_next(h)], hs);
                if (k != 2 || hs[0] != h) continue;
                uint32_t a = hs[0] / 3, b = hs[1] / 3, d = tri[hs[0]] == tri[hs[1]];
                if (par[a] != 2 && par[b] == 2) par[b] = par[a] ^ d, changed = 1;
                else if (par[b] != 2 && par[a] == 2) par[a] = par[b] ^ d, changed = 1;
                else if (par[a] != 2 && par[b] != 2 && (par[a] ^ par[b]) != d) r->orientable = 0;
            }
        }
    }
}

static void test_random_soups(void)
{
    uint64_t seed = 12345;
    int iters = getenv("FCT_SANITIZED") ? 150 : 600;
    /* How many soups showed each defect: the sample must cover them all. */
    int seen_mis = 0, seen_nm = 0, seen_nmv = 0, seen_dup = 0, seen_unused = 0, seen_nonor = 0,
        seen_clean = 0;
    for (int it = 0; it < iters; it++) {
        /* Few vertices and many triangles make shared, non-manifold and
         * misoriented edges common; sometimes start from a closed mesh and
         * flip or drop a few faces instead. */
        uint32_t nv = 4 + (uint32_t)(fct_rand_next(&seed) % (MAXV - 4));
        uint32_t nt = 1 + (uint32_t)(fct_rand_next(&seed) % MAXT);
        double pos[3 * MAXV];
        uint32_t idx[3 * MAXT];
        for (uint32_t i = 0; i < 3 * nv; i++) pos[i] = fct_rand_unit(&seed);
        for (uint32_t i = 0; i < 3 * nt; i++) idx[i] = (uint32_t)(fct_rand_next(&seed) % nv);
        fct_mesh *m = NULL;
        if (fct_mesh_new_copy(&m, nv, pos, nt, NULL, idx, NULL)) {
            CHECK_MSG(0, "iteration %d: %s", it, fct_last_error());
            continue;
        }
        brute b;
        brute_force(m, &b);
        fct_halfedge *he = NULL;
        fct_mesh_check_report r;
        CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
        CHECK_EQ_INT(fct_mesh_check(&r, m, he), 0);
        int bad = r.edges != b.edges || r.border_edges != b.border ||
                  r.nonmanifold_edges != b.nonmanifold || r.misoriented_edges != b.misoriented ||
                  r.duplicate_faces != b.duplicates || r.unused_vertices != b.unused ||
                  r.components != b.components ||
                  r.nonmanifold_vertices != b.nonmanifold_vertices || r.orientable != b.orientable;
        CHECK_MSG(!bad,
                  "iteration %d (%u v, %u t): edges %u/%u border %u/%u nm %u/%u mis %u/%u dup "
                  "%u/%u unused %u/%u comp %u/%u nmv %u/%u orientable %d/%d",
                  it, nv, m->n_triangles, r.edges, b.edges, r.border_edges, b.border,
                  r.nonmanifold_edges, b.nonmanifold, r.misoriented_edges, b.misoriented,
                  r.duplicate_faces, b.duplicates, r.unused_vertices, b.unused, r.components,
                  b.components, r.nonmanifold_vertices, b.nonmanifold_vertices, r.orientable,
                  b.orientable);
        CHECK(r.border_loops <= r.border_edges);
        seen_mis += b.misoriented > 0;
        seen_nm += b.nonmanifold > 0;
        seen_nmv += b.nonmanifold_vertices > 0;
        seen_dup += b.duplicates > 0;
        seen_unused += b.unused > 0;
        seen_nonor += !b.orientable;
        if (b.nonmanifold == 0 && b.nonmanifold_vertices == 0) {
            /* Loops that do not touch: one per part of the border graph. */
            seen_clean++;
            CHECK_MSG(r.border_loops == b.border_graph_parts, "iteration %d: %u loops, %u parts",
                      it, r.border_loops, b.border_graph_parts);
        }
        CHECK(r.border_loops > 0 || r.border_edges == 0);
        fct_halfedge_free(he);
        he = NULL;
        /* Orient: orientable soups end with no misoriented edge; the edge
         * structure is untouched. */
        uint32_t flipped = 0;
        CHECK_EQ_INT(fct_mesh_orient(&flipped, m), 0);
        CHECK(flipped <= m->n_triangles);
        fct_mesh_check_report o;
        CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
        CHECK_EQ_INT(fct_mesh_check(&o, m, he), 0);
        if (r.orientable) CHECK_EQ_INT(o.misoriented_edges, 0);
        CHECK_EQ_INT(o.edges, r.edges);
        CHECK_EQ_INT(o.border_edges, r.border_edges);
        CHECK_EQ_INT(o.nonmanifold_edges, r.nonmanifold_edges);
        CHECK_EQ_INT(o.components, r.components);
        CHECK_EQ_INT(o.orientable, r.orientable);
        fct_halfedge_free(he);
        fct_mesh_free(m);
    }
    fprintf(stderr,
            "%d soups: misoriented %d, non-manifold %d, nm vertices %d, duplicates %d, "
            "unused %d, non-orientable %d, clean %d\n",
            iters, seen_mis, seen_nm, seen_nmv, seen_dup, seen_unused, seen_nonor, seen_clean);
    CHECK_MSG(seen_mis && seen_nm && seen_nmv && seen_dup && seen_unused && seen_nonor &&
                  seen_clean,
              "coverage: misoriented %d, non-manifold %d, nm vertices %d, duplicates %d, "
              "unused %d, non-orientable %d, clean %d",
              seen_mis, seen_nm, seen_nmv, seen_dup, seen_unused, seen_nonor, seen_clean);
}

/* Closed meshes with random faces flipped: loops stay 0, orient restores
 * an outward closed surface, and the check agrees with brute force. */
static void test_random_flips(void)
{
    uint64_t seed = 99;
    for (int it = 0; it < 40; it++) {
        fct_mesh *m = NULL;
        CHECK_EQ_INT(fct_gen_sphere(&m, 1, 3 + it % 3, 4 + it % 4), 0);
        CHECK_EQ_INT(fct_mesh_shuffle(m, (uint64_t)it), 0);
        if (m->n_triangles > MAXT) {
            fct_mesh_free(m);
            continue;
        }
        for (uint32_t t = 0; t < m->n_triangles; t++)
            if (fct_rand_next(&seed) % 3 == 0) {
                uint32_t *v = m->triangles + 3 * t, x = v[0];
                v[0] = v[2];
                v[2] = x;
            }
        brute b;
        brute_force(m, &b);
        fct_halfedge *he = NULL;
        fct_mesh_check_report r;
        CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
        CHECK_EQ_INT(fct_mesh_check(&r, m, he), 0);
        CHECK_EQ_INT(r.misoriented_edges, b.misoriented);
        CHECK_EQ_INT(r.nonmanifold_vertices, 0);
        CHECK_EQ_INT(r.border_loops, 0);
        CHECK_EQ_INT(b.border_graph_parts, 0);
        CHECK_EQ_INT(r.closed, 1);
        CHECK_EQ_INT(r.genus, 0);
        fct_halfedge_free(he);
        he = NULL;
        CHECK_EQ_INT(fct_mesh_orient(NULL, m), 0);
        CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
        CHECK_EQ_INT(fct_mesh_check(&r, m, he), 0);
        CHECK_EQ_INT(r.misoriented_edges, 0);
        CHECK(r.volume > 0);
        fct_halfedge_free(he);
        fct_mesh_free(m);
    }
}

FCT_TESTS(TEST(test_random_soups), TEST(test_random_flips))
