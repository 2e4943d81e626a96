/* fct_mesh_check (engine/he_check.c) on generated meshes with known counts. */
#include "check_test_util.h"
#include "facet_engine.h"
#include "fct_test.h"

/* The invariants every closed genus-g surface satisfies. */
static void check_closed(const fct_mesh_check_report *r, uint32_t comps, int genus)
{
    CHECK_EQ_INT(r->closed, 1);
    CHECK_EQ_INT(r->orientable, 1);
    CHECK_EQ_INT(r->border_edges, 0);
    CHECK_EQ_INT(r->border_loops, 0);
    CHECK_EQ_INT(r->nonmanifold_edges, 0);
    CHECK_EQ_INT(r->nonmanifold_vertices, 0);
    CHECK_EQ_INT(r->misoriented_edges, 0);
    CHECK_EQ_INT(r->degenerate_faces, 0);
    CHECK_EQ_INT(r->duplicate_faces, 0);
    CHECK_EQ_INT(r->unused_vertices, 0);
    CHECK_EQ_INT(r->components, comps);
    CHECK_EQ_INT(r->edges, 3 * (uint64_t)r->triangles / 2);
    CHECK_EQ_INT(r->euler, 2 * (int64_t)comps - 2 * genus);
    CHECK_EQ_INT(r->genus, genus);
}

static void test_boxes(void)
{
    for (uint32_t n = 1; n <= 5; n += 2) {
        fct_mesh *m = NULL;
        fct_mesh_check_report r;
        CHECK_EQ_INT(fct_gen_box(&m, 2, 3, 4, n), 0);
        CHECK_EQ_INT(run_check(m, &r), 0);
        CHECK_EQ_INT(r.vertices, 6 * n * n + 2);
        CHECK_EQ_INT(r.triangles, 12 * n * n);
        CHECK_EQ_INT(r.faces, 12 * n * n);
        check_closed(&r, 1, 0);
        CHECK_NEAR(r.area, 2 * (6 + 12 + 8), 1e-9);
        CHECK_NEAR(r.volume, 24, 1e-9);
        CHECK_NEAR(r.bbox_lo[0], -1, 1e-12);
        CHECK_NEAR(r.bbox_hi[1], 1.5, 1e-12);
        CHECK_NEAR(r.bbox_hi[2], 2, 1e-12);
        fct_mesh_free(m);
    }
}

static void test_cylinder(void)
{
    const uint32_t S = 24, K = 3;
    const double rad = 1.5, h = 2;
    fct_mesh *m = NULL;
    fct_mesh_check_report r;
    CHECK_EQ_INT(fct_gen_cylinder(&m, rad, h, S, K), 0);
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.vertices, (K + 1) * S + 2);
    CHECK_EQ_INT(r.triangles, 2 * S * K + 2 * S);
    check_closed(&r, 1, 0);
    double cap = 0.5 * S * rad * rad * sin(2 * PI / S);
    CHECK_NEAR(r.volume, cap * h, 1e-9);
    CHECK_NEAR(r.area, 2 * cap + S * 2 * rad * sin(PI / S) * h, 1e-9);
    fct_mesh_free(m);
}

static void test_sphere(void)
{
    const uint32_t A = 10, B = 16;
    fct_mesh *m = NULL;
    fct_mesh_check_report r;
    CHECK_EQ_INT(fct_gen_sphere(&m, 2, A, B), 0);
    CHECK_EQ_INT(fct_mesh_shuffle(m, 7), 0);
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.vertices, (A - 1) * B + 2);
    CHECK_EQ_INT(r.triangles, 2 * B * (A - 1));
    check_closed(&r, 1, 0);
    CHECK(r.volume > 0.9 * 4.0 / 3 * PI * 8 && r.volume < 4.0 / 3 * PI * 8);
    fct_mesh_free(m);
}

static void test_torus(void)
{
    fct_mesh *m = NULL;
    fct_mesh_check_report r;
    CHECK_EQ_INT(fct_gen_torus(&m, 3, 1, 20, 12), 0);
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.vertices, 240);
    CHECK_EQ_INT(r.edges, 720);
    check_closed(&r, 1, 1);
    CHECK(r.volume > 0);
    fct_mesh_free(m);
}

static void test_plate_with_hole(void)
{
    fct_mesh *m = NULL;
    fct_mesh_check_report r;
    CHECK_EQ_INT(fct_gen_plate_hole(&m, 8, 0.5), 0); /* 4 x 4 of 8 x 8 cells removed */
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.triangles, 96);
    CHECK_EQ_INT(r.vertices, 81 - 9);
    CHECK_EQ_INT(r.border_edges, 32 + 16);
    CHECK_EQ_INT(r.border_loops, 2);
    CHECK_EQ_INT(r.components, 1);
    CHECK_EQ_INT(r.closed, 0);
    CHECK_EQ_INT(r.orientable, 1);
    CHECK_EQ_INT(r.euler, 0);
    CHECK_EQ_INT(r.genus, -1);
    CHECK_EQ_INT(r.nonmanifold_vertices, 0);
    CHECK(isnan(r.volume));
    CHECK_NEAR(r.area, 4 - 1, 1e-12);
    fct_mesh_free(m);
    /* Without the hole: one loop, a disk. */
    CHECK_EQ_INT(fct_gen_plate_hole(&m, 8, 0), 0);
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.border_loops, 1);
    CHECK_EQ_INT(r.euler, 1);
    fct_mesh_free(m);
}

static void test_nonmanifold_fan(void)
{
    static const double pos[] = {0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1};
    static const uint32_t tri[] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    fct_mesh *m = NULL;
    fct_mesh_check_report r;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 5, pos, 3, NULL, tri, NULL), 0);
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.edges, 7);
    CHECK_EQ_INT(r.nonmanifold_edges, 1);
    CHECK_EQ_INT(r.border_edges, 6);
    CHECK_EQ_INT(r.nonmanifold_vertices, 2); /* both ends of the shared edge */
    CHECK_EQ_INT(r.misoriented_edges, 0);
    CHECK_EQ_INT(r.components, 1);   /* joined through the non-manifold edge */
    CHECK_EQ_INT(r.border_loops, 3); /* each triangle's rim, cut at the edge */
    CHECK_EQ_INT(r.closed, 0);
    CHECK_EQ_INT(r.genus, -1);
    CHECK(isnan(r.volume));
    fct_mesh_free(m);
}

/* A "book": 40 pages on the spine 0-1, the first 20 repeated with the
 * opposite winding.  Exercises the large-group paths (sorting) of the
 * duplicate count and a non-manifold edge of 60 half-edges. */
static void test_book(void)
{
    enum { PAGES = 40, REPEAT = 20 };
    double pos[3 * (PAGES + 2)];
    uint32_t idx[3 * (PAGES + REPEAT)];
    pos[0] = pos[1] = pos[2] = 0;
    pos[3] = 0, pos[4] = 0, pos[5] = 1;
    for (int i = 0; i < PAGES; i++) {
        double a = 2 * PI * i / PAGES;
        pos[3 * (i + 2)] = cos(a), pos[3 * (i + 2) + 1] = sin(a), pos[3 * (i + 2) + 2] = 0.5;
        idx[3 * i] = 0, idx[3 * i + 1] = 1, idx[3 * i + 2] = (uint32_t)(i + 2);
    }
    for (int i = 0; i < REPEAT; i++) {
        uint32_t *q = idx + 3 * (PAGES + i);
        q[0] = 1, q[1] = 0, q[2] = (uint32_t)(i + 2);
    }
    fct_mesh *m = NULL;
    fct_mesh_check_report r;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, PAGES + 2, pos, PAGES + REPEAT, NULL, idx, NULL), 0);
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.duplicate_faces, REPEAT);
    CHECK_EQ_INT(r.nonmanifold_edges, 1);
    CHECK_EQ_INT(r.edges, 1 + 2 * PAGES);
    CHECK_EQ_INT(r.border_edges, 2 * (PAGES - REPEAT));
    CHECK_EQ_INT(r.misoriented_edges, 0);
    CHECK_EQ_INT(r.nonmanifold_vertices, 2);
    CHECK_EQ_INT(r.border_loops, PAGES - REPEAT); /* the pillows have no border */
    CHECK_EQ_INT(r.components, 1);
    CHECK_EQ_INT(r.closed, 0);
    fct_mesh_free(m);
}

static void test_bowtie(void)
{
    static const double pos[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 0, 0, -1, -1, 0, 0, -1, 0};
    static const uint32_t tri[] = {0, 1, 2, 0, 2, 3, 0, 4, 5, 0, 5, 6};
    fct_mesh *m = NULL;
    fct_mesh_check_report r;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 7, pos, 4, NULL, tri, NULL), 0);
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.nonmanifold_vertices, 1);
    CHECK_EQ_INT(r.nonmanifold_edges, 0);
    CHECK_EQ_INT(r.edges, 10);
    CHECK_EQ_INT(r.border_edges, 8);
    CHECK_EQ_INT(r.border_loops, 2);
    CHECK_EQ_INT(r.components, 2);
    CHECK_EQ_INT(r.euler, 7 - 10 + 4);
    CHECK_EQ_INT(r.orientable, 1);
    fct_mesh_free(m);
}

static void test_duplicates(void)
{
    fct_mesh *box = NULL, *m = NULL;
    CHECK_EQ_INT(fct_gen_box(&box, 1, 1, 1, 1), 0);
    uint32_t idx[14 * 3];
    memcpy(idx, box->triangles, 36 * sizeof(uint32_t));
    /* Triangle 0 again, and triangle 2 (opposite side) reversed: same vertex sets. */
    idx[36] = box->triangles[1], idx[37] = box->triangles[2], idx[38] = box->triangles[0];
    idx[39] = box->triangles[6], idx[40] = box->triangles[8], idx[41] = box->triangles[7];
    CHECK_EQ_INT(fct_mesh_new_copy(&m, box->n_vertices, box->positions, 14, NULL, idx, NULL), 0);
    fct_mesh_check_report r;
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.duplicate_faces, 2);
    CHECK_EQ_INT(r.triangles, 14);
    CHECK_EQ_INT(r.edges, 18);
    /* The same-way copy makes its edges carry three half-edges. */
    CHECK_EQ_INT(r.nonmanifold_edges, 6);
    CHECK_EQ_INT(r.closed, 0);
    CHECK_EQ_INT(r.components, 1);
    fct_mesh_free(m);
    fct_mesh_free(box);
}

static void test_degenerate(void)
{
    static const double pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0, 1, 1, 0, 1, 0, 0};
    /* t0 fine; t1 collinear (0, 1, 3 on the x axis); t2 has two vertices at
     * the same place (1 and 5); the face 0 0 2 repeats an index and is
     * dropped when the mesh is built. */
    static const uint32_t tri[] = {0, 1, 2, 0, 3, 1, 1, 4, 5, 0, 0, 2};
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 6, pos, 4, NULL, tri, NULL), 0);
    CHECK_EQ_INT(m->n_triangles, 3);
    CHECK_EQ_INT(m->n_dropped_faces, 1);
    fct_mesh_check_report r;
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.degenerate_faces, 3);
    CHECK_EQ_INT(r.faces, 4);
    CHECK_EQ_INT(r.triangles, 3);
    CHECK_EQ_INT(r.duplicate_faces, 0);
    fct_mesh_free(m);
    /* A thin but real sliver is not degenerate. */
    static const double sl[] = {0, 0, 0, 1, 0, 0, 0.5, 1e-9, 0};
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 3, sl, 1, NULL, tri, NULL), 0);
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.degenerate_faces, 0);
    CHECK_EQ_INT(r.border_loops, 1);
    fct_mesh_free(m);
    /* A sliver whose cross product is subnormal (1e-310) has that as its
     * doubled area, not infinity: the rescaling once multiplied by 2^1029,
     * which overflows. */
    {
        static const double sp[] = {0, 0, 0, 1, 0, 0, 0.5, 1e-310, 0, 0, 1, 0};
        static const uint32_t st[] = {0, 1, 2, 0, 3, 1};
        CHECK_EQ_INT(fct_mesh_new_copy(&m, 4, sp, 2, NULL, st, NULL), 0);
        double a = 0;
        if (m) fct_mesh_area_volume(&a, NULL, m);
        CHECK_NEAR(a, 0.5, 1e-15);
        CHECK_EQ_INT(run_check(m, &r), 0);
        CHECK(isfinite(r.area));
        fct_mesh_free(m);
    }
    /* The same answers at the ends of the coordinate range, where the
     * test's fourth powers of the edges leave double's range: once a whole
     * sphere at 2^320 counted as degenerate. */
    const double scales[2] = {0x1p320, 0x1p-320};
    for (int i = 0; i < 2; i++) {
        double p2[18], s2[9];
        for (int k = 0; k < 18; k++) p2[k] = pos[k] * scales[i];
        for (int k = 0; k < 9; k++) s2[k] = sl[k] * scales[i];
        CHECK_EQ_INT(fct_mesh_new_copy(&m, 6, p2, 4, NULL, tri, NULL), 0);
        CHECK_EQ_INT(run_check(m, &r), 0);
        CHECK_EQ_INT(r.degenerate_faces, 3);
        fct_mesh_free(m);
        CHECK_EQ_INT(fct_mesh_new_copy(&m, 3, s2, 1, NULL, tri, NULL), 0);
        CHECK_EQ_INT(run_check(m, &r), 0);
        CHECK_EQ_INT(r.degenerate_faces, 0);
        fct_mesh_free(m);
        CHECK_EQ_INT(fct_gen_sphere(&m, 1, 12, 24), 0);
        fct_mesh_transform(m, NULL, scales[i], NULL);
        CHECK_EQ_INT(run_check(m, &r), 0);
        CHECK_EQ_INT(r.degenerate_faces, 0);
        fct_mesh_free(m);
    }
}

static void test_unused_vertices(void)
{
    fct_mesh *box = NULL, *m = NULL;
    CHECK_EQ_INT(fct_gen_box(&box, 1, 1, 1, 1), 0);
    double pos[11 * 3];
    memcpy(pos, box->positions, 24 * sizeof(double));
    for (int i = 24; i < 33; i++) pos[i] = 100 + i; /* far away: bbox must ignore them */
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 11, pos, 12, NULL, box->triangles, NULL), 0);
    fct_mesh_check_report r;
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.vertices, 11);
    CHECK_EQ_INT(r.unused_vertices, 3);
    CHECK_EQ_INT(r.euler, 2);
    CHECK_EQ_INT(r.genus, 0);
    CHECK_NEAR(r.bbox_hi[0], 0.5, 1e-12);
    fct_mesh_free(m);
    fct_mesh_free(box);
}

/* Concatenate two meshes' vertices and triangles (second one shifted). */
static fct_mesh *concat(const fct_mesh *a, const fct_mesh *b, double dx)
{
    uint32_t nv = a->n_vertices + b->n_vertices, nt = a->n_triangles + b->n_triangles;
    double *pos = malloc(3 * (size_t)nv * sizeof *pos);
    uint32_t *idx = malloc(3 * (size_t)nt * sizeof *idx);
    fct_mesh *m = NULL;
    if (!pos || !idx) goto done;
    memcpy(pos, a->positions, 3 * (size_t)a->n_vertices * sizeof *pos);
    for (uint32_t i = 0; i < 3 * b->n_vertices; i++)
        pos[3 * a->n_vertices + i] = b->positions[i] + (i % 3 == 0 ? dx : 0);
    memcpy(idx, a->triangles, 3 * (size_t)a->n_triangles * sizeof *idx);
    for (uint32_t i = 0; i < 3 * b->n_triangles; i++)
        idx[3 * a->n_triangles + i] = b->triangles[i] + a->n_vertices;
    if (fct_mesh_new_copy(&m, nv, pos, nt, NULL, idx, NULL)) m = NULL;
done:
    free(pos);
    free(idx);
    return m;
}

static void test_two_components(void)
{
    fct_mesh *box = NULL, *torus = NULL, *sphere = NULL;
    CHECK_EQ_INT(fct_gen_box(&box, 1, 1, 1, 2), 0);
    CHECK_EQ_INT(fct_gen_torus(&torus, 2, 0.5, 16, 8), 0);
    CHECK_EQ_INT(fct_gen_sphere(&sphere, 1, 6, 8), 0);
    fct_mesh *bs = concat(box, sphere, 5), *bt = concat(box, torus, 10);
    CHECK(bs && bt);
    fct_mesh_check_report r;
    if (bs) {
        CHECK_EQ_INT(run_check(bs, &r), 0);
        check_closed(&r, 2, 0);
        double vs;
        fct_mesh_area_volume(NULL, &vs, sphere);
        CHECK_NEAR(r.volume, 1 + vs, 1e-12);
        CHECK_NEAR(r.bbox_hi[0], 6, 1e-12);
    }
    if (bt) {
        CHECK_EQ_INT(run_check(bt, &r), 0);
        check_closed(&r, 2, 1); /* euler 2 + 0 */
        /* Turn the torus inside out: orient fixes that component only. */
        uint32_t nb = box->n_triangles;
        for (uint32_t t = nb; t < bt->n_triangles; t++) {
            uint32_t *v = bt->triangles + 3 * t, x = v[1];
            v[1] = v[2];
            v[2] = x;
        }
        uint32_t flipped = 0;
        CHECK_EQ_INT(fct_mesh_orient(&flipped, bt), 0);
        CHECK_EQ_INT(flipped, torus->n_triangles);
    }
    fct_mesh_free(bs);
    fct_mesh_free(bt);
    fct_mesh_free(box);
    fct_mesh_free(torus);
    fct_mesh_free(sphere);
}

static void test_empty(void)
{
    static const double pos[] = {0, 0, 0, 1, 1, 1};
    fct_mesh *m = NULL;
    static const uint32_t none[1] = {0}; /* not NULL: mesh.c memcpy()s it even when empty */
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 2, pos, 0, NULL, none, NULL), 0);
    fct_mesh_check_report r;
    CHECK_EQ_INT(run_check(m, &r), 0);
    CHECK_EQ_INT(r.vertices, 2);
    CHECK_EQ_INT(r.triangles, 0);
    CHECK_EQ_INT(r.edges, 0);
    CHECK_EQ_INT(r.unused_vertices, 2);
    CHECK_EQ_INT(r.components, 0);
    CHECK_EQ_INT(r.closed, 0);
    CHECK_EQ_INT(r.genus, -1);
    CHECK_EQ_INT(r.euler, 0);
    CHECK(isnan(r.volume));
    CHECK_NEAR(r.area, 0, 0);
    uint32_t flipped = 9;
    CHECK_EQ_INT(fct_mesh_orient(&flipped, m), 0);
    CHECK_EQ_INT(flipped, 0);
    fct_mesh_free(m);
}

static void test_bad_arguments(void)
{
    fct_mesh *a = NULL, *b = NULL;
    fct_halfedge *he = NULL;
    fct_mesh_check_report r;
    CHECK_EQ_INT(fct_gen_box(&a, 1, 1, 1, 1), 0);
    CHECK_EQ_INT(fct_gen_box(&b, 1, 1, 1, 1), 0);
    CHECK_EQ_INT(fct_halfedge_new(&he, a), 0);
    CHECK_EQ_INT(fct_mesh_check(&r, b, he), FCT_ERR_INVALID);
    CHECK_EQ_INT(fct_mesh_check(NULL, a, he), FCT_ERR_INVALID);
    CHECK_EQ_INT(fct_mesh_orient(NULL, NULL), FCT_ERR_INVALID);
    fct_halfedge_free(he);
    fct_mesh_free(a);
    fct_mesh_free(b);
}

FCT_TESTS(TEST(test_boxes), TEST(test_cylinder), TEST(test_sphere), TEST(test_torus),
          TEST(test_plate_with_hole), TEST(test_nonmanifold_fan), TEST(test_book),
          TEST(test_bowtie), TEST(test_duplicates), TEST(test_degenerate),
          TEST(test_unused_vertices), TEST(test_two_components), TEST(test_empty),
          TEST(test_bad_arguments))
