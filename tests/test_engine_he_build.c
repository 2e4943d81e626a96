/* Half-edge build: twins are an involution between opposite half-edges, and
 * border, misoriented and non-manifold edges are cut and classified. */
#include "facet_engine.h"
#include "fct_test.h"

/* Every twin pair is mutual, on the same undirected edge, in opposite
 * directions; every FCT_NONE twin has a non-paired kind.  Returns the number
 * of half-edges that broke a rule. */
static size_t twin_violations(const fct_mesh *m, const fct_halfedge *he)
{
    const uint32_t *tw = fct_halfedge_twins(he);
    const uint8_t *kind = fct_halfedge_kinds(he);
    size_t bad = 0, nh = 3 * (size_t)m->n_triangles;
    for (size_t i = 0; i < nh; i++) {
        uint32_t h = (uint32_t)i, t = tw[h];
        if (t == FCT_NONE) {
            bad += kind[h] == FCT_HALFEDGE_PAIRED;
            continue;
        }
        bad += kind[h] != FCT_HALFEDGE_PAIRED || t >= nh || tw[t] != h ||
               fct_halfedge_origin(m, t) != fct_halfedge_origin(m, fct_halfedge_next(h)) ||
               fct_halfedge_origin(m, h) != fct_halfedge_origin(m, fct_halfedge_next(t)) ||
               fct_halfedge_face(t) == fct_halfedge_face(h);
    }
    return bad;
}

static void test_box_all_paired(void)
{
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    CHECK_EQ_INT(fct_gen_box(&m, 1, 2, 3, 4), 0);
    CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
    CHECK(fct_halfedge_mesh(he) == m);
    CHECK_EQ_INT(twin_violations(m, he), 0);
    fct_halfedge_counts c;
    fct_halfedge_counts_get(&c, he);
    CHECK_EQ_INT(c.edges, 3 * m->n_triangles / 2);
    CHECK_EQ_INT(c.border_edges, 0);
    CHECK_EQ_INT(c.misoriented_edges, 0);
    CHECK_EQ_INT(c.nonmanifold_edges, 0);
    const uint32_t *tw = fct_halfedge_twins(he);
    size_t none = 0;
    for (size_t h = 0; h < 3 * (size_t)m->n_triangles; h++) none += tw[h] == FCT_NONE;
    CHECK_EQ_INT(none, 0);
    CHECK_EQ_INT(fct_halfedge_cut_edges(NULL, NULL, he), 0);
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

static void test_shuffled_sphere(void)
{
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    CHECK_EQ_INT(fct_gen_sphere(&m, 1, 12, 17), 0);
    CHECK_EQ_INT(fct_mesh_shuffle(m, 42), 0);
    CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
    CHECK_EQ_INT(twin_violations(m, he), 0);
    fct_halfedge_counts c;
    fct_halfedge_counts_get(&c, he);
    CHECK_EQ_INT(c.edges, 3 * m->n_triangles / 2);
    CHECK_EQ_INT(c.border_edges, 0);
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

/* A cylinder cap is a fan from one centre vertex: its bucket is large and
 * takes the sorting path. */
static void test_high_valence(void)
{
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    CHECK_EQ_INT(fct_gen_cylinder(&m, 1, 2, 500, 3), 0);
    CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
    CHECK_EQ_INT(twin_violations(m, he), 0);
    fct_halfedge_counts c;
    fct_halfedge_counts_get(&c, he);
    CHECK_EQ_INT(c.border_edges, 0);
    CHECK_EQ_INT(c.edges, 3 * m->n_triangles / 2);
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

static void test_plate_border(void)
{
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    CHECK_EQ_INT(fct_gen_plate_hole(&m, 4, 0), 0); /* 4 x 4 grid, 32 triangles */
    CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
    CHECK_EQ_INT(twin_violations(m, he), 0);
    fct_halfedge_counts c;
    fct_halfedge_counts_get(&c, he);
    /* 4x4 grid: 2*4*5 axis edges + 16 diagonals; 16 on the rim. */
    CHECK_EQ_INT(c.edges, 56);
    CHECK_EQ_INT(c.border_edges, 16);
    const uint8_t *k = fct_halfedge_kinds(he);
    size_t nb = 0;
    for (size_t h = 0; h < 3 * (size_t)m->n_triangles; h++) nb += k[h] == FCT_HALFEDGE_BORDER;
    CHECK_EQ_INT(nb, 16);
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

/* Three triangles on edge 0-1 (non-manifold) and a pair on edge 0-2 ... */
static void test_nonmanifold_and_misoriented(void)
{
    static const double pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 1, 1, 1};
    /* t0 t1 t2 share edge 0-1; t3 = (0 2 5) shares edge 0-2 with t0 = (0 1 2)?
     * t0 has 2->0, t3 has 0->2: opposite, paired.  t4 = (2 0 5)... */
    static const uint32_t tri[] = {
        0, 1, 2, /* t0: 0->1 */
        1, 0, 3, /* t1: 1->0 */
        0, 1, 4, /* t2: 0->1  -> edge 0-1 has three half-edges */
        1, 2, 5, /* t3: 1->2, same direction as t0's 1->2: misoriented */
    };
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 6, pos, 4, NULL, tri, NULL), 0);
    CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
    CHECK_EQ_INT(twin_violations(m, he), 0);
    fct_halfedge_counts c;
    fct_halfedge_counts_get(&c, he);
    CHECK_EQ_INT(c.nonmanifold_edges, 1);
    CHECK_EQ_INT(c.misoriented_edges, 1);
    /* edges: 0-1, 1-2, 2-0, 0-3, 1-3, 0-4, 1-4, 2-5, 5-1 = 9 */
    CHECK_EQ_INT(c.edges, 9);
    CHECK_EQ_INT(c.border_edges, 9 - 2);
    const uint32_t *off = NULL, *hes = NULL;
    uint32_t ng = fct_halfedge_cut_edges(&off, &hes, he);
    CHECK_EQ_INT(ng, 2);
    if (ng == 2) {
        CHECK_EQ_INT(off[0], 0);
        CHECK_EQ_INT(off[2], 5);
        /* Group 0 is in bucket 0 (edge 0-1): half-edges 0, 3, 6. */
        CHECK_EQ_INT(off[1], 3);
        CHECK_EQ_INT(hes[0], 0);
        CHECK_EQ_INT(hes[1], 3);
        CHECK_EQ_INT(hes[2], 6);
        CHECK_EQ_INT(hes[3], 1);
        CHECK_EQ_INT(hes[4], 9);
    }
    const uint8_t *k = fct_halfedge_kinds(he);
    CHECK_EQ_INT(k[0], FCT_HALFEDGE_NONMANIFOLD);
    CHECK_EQ_INT(k[1], FCT_HALFEDGE_MISORIENTED);
    CHECK_EQ_INT(k[9], FCT_HALFEDGE_MISORIENTED);
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

/* A mesh big and scattered enough for the partitioned build (more than
 * 131072 vertices in shuffled order), with defects: every 997th triangle
 * flipped (two misoriented edges each, none adjacent), one triangle made a
 * copy of another (three non-manifold edges, three border edges where it
 * was).  Counts and cut groups must equal those of the same mesh in
 * generator order (the ordinary build), and every group must hold
 * half-edges of one undirected edge. */
static void defect_torus(fct_mesh **m)
{
    CHECK_EQ_INT(fct_gen_torus(m, 3, 1, 600, 300), 0);
    for (uint32_t t = 0; t < (*m)->n_triangles; t += 997) {
        uint32_t *v = (*m)->triangles + 3 * (size_t)t, x = v[0];
        v[0] = v[1], v[1] = x;
    }
    for (int j = 0; j < 3; j++) (*m)->triangles[3 * 5 + j] = (*m)->triangles[3 * 7 + j];
}

static void test_partitioned_matches_ordered(void)
{
    fct_mesh *a = NULL, *b = NULL;
    fct_halfedge *ha = NULL, *hb = NULL;
    defect_torus(&a);
    defect_torus(&b);
    CHECK_EQ_INT(fct_mesh_shuffle(b, 3), 0);
    CHECK(b->n_vertices > 131072);
    CHECK_EQ_INT(fct_halfedge_new(&ha, a), 0);
    CHECK_EQ_INT(fct_halfedge_new(&hb, b), 0);
    if (!ha || !hb) goto done;
    CHECK_EQ_INT(twin_violations(b, hb), 0);
    fct_halfedge_counts ca, cb;
    fct_halfedge_counts_get(&ca, ha);
    fct_halfedge_counts_get(&cb, hb);
    CHECK_EQ_INT(cb.edges, ca.edges);
    CHECK_EQ_INT(cb.border_edges, 3);
    CHECK_EQ_INT(cb.border_edges, ca.border_edges);
    CHECK_EQ_INT(cb.misoriented_edges, ca.misoriented_edges);
    CHECK(cb.misoriented_edges > 1000);
    CHECK_EQ_INT(cb.nonmanifold_edges, 3);
    const uint32_t *oa, *ob, *ea, *eb;
    uint32_t ga = fct_halfedge_cut_edges(&oa, &ea, ha), gb = fct_halfedge_cut_edges(&ob, &eb, hb);
    CHECK_EQ_INT(gb, ga);
    size_t bad = 0;
    for (uint32_t g = 0; g < gb; g++) {
        uint32_t h0 = eb[ob[g]];
        uint32_t lo0 = fct_halfedge_origin(b, h0),
                 hi0 = fct_halfedge_origin(b, fct_halfedge_next(h0));
        for (uint32_t i = ob[g]; i < ob[g + 1]; i++) {
            uint32_t x = fct_halfedge_origin(b, eb[i]),
                     y = fct_halfedge_origin(b, fct_halfedge_next(eb[i]));
            bad += !((x == lo0 && y == hi0) || (x == hi0 && y == lo0));
        }
    }
    CHECK_EQ_INT(bad, 0);
    /* Same group sizes (the order differs: groups follow vertex ids). */
    size_t sizes_a[8] = {0}, sizes_b[8] = {0};
    for (uint32_t g = 0; g < ga; g++) sizes_a[oa[g + 1] - oa[g] < 7 ? oa[g + 1] - oa[g] : 7]++;
    for (uint32_t g = 0; g < gb; g++) sizes_b[ob[g + 1] - ob[g] < 7 ? ob[g + 1] - ob[g] : 7]++;
    for (int k = 0; k < 8; k++) CHECK_EQ_INT(sizes_b[k], sizes_a[k]);
done:
    fct_halfedge_free(ha);
    fct_halfedge_free(hb);
    fct_mesh_free(a);
    fct_mesh_free(b);
}

static void test_empty_and_null(void)
{
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    static const double pos[] = {0, 0, 0};
    static const uint32_t none[1] = {0}; /* not NULL: mesh.c memcpy()s it even when empty */
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 1, pos, 0, NULL, none, NULL), 0);
    CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
    fct_halfedge_counts c;
    fct_halfedge_counts_get(&c, he);
    CHECK_EQ_INT(c.edges, 0);
    fct_halfedge_free(he);
    fct_mesh_free(m);
    CHECK(fct_halfedge_new(&he, NULL) == FCT_ERR_INVALID);
    fct_halfedge_free(NULL);
}

FCT_TESTS(TEST(test_box_all_paired), TEST(test_shuffled_sphere), TEST(test_high_valence),
          TEST(test_plate_border), TEST(test_nonmanifold_and_misoriented),
          TEST(test_empty_and_null), TEST(test_partitioned_matches_ordered))
