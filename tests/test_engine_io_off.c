/* The OFF reader (engine/io_off.c): variants, polygons and colours, and
 * bad input failing with the line. */
#include "engine_internal.h"
#include "fct_test.h"
#include "io_test_util.h"

#include <sys/stat.h>
#include <unistd.h>

static void test_off_variants(void)
{
    fct_mesh *m =
        rd("OFF\n# comment\n\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n", "a.off");
    CHECK(m && m->n_vertices == 4 && m->n_faces == 2 && m->n_triangles == 2 && !m->face_offsets);
    CHECK(m && m->positions[6] == 1 && m->positions[7] == 1);
    fct_mesh_free(m);
    /* counts on the header line, no edge count, CRLF */
    m = rd("OFF 3 1\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n", "b.off");
    CHECK(m && m->n_vertices == 3 && m->n_faces == 1);
    fct_mesh_free(m);
    /* COFF / NOFF / CNOFF: per-vertex extras skipped */
    m = rd("COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n",
           "c.off");
    CHECK(m && m->n_vertices == 3 && m->positions[3] == 1 && m->positions[4] == 0);
    fct_mesh_free(m);
    m = rd("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n", "n.off");
    CHECK(m && m->n_faces == 1 && m->positions[7] == 1);
    fct_mesh_free(m);
    m = rd("CNOFF\n3 1 0\n0 0 0 0 0 1 .5 .5 .5 1\n1 0 0 0 0 1 .5 .5 .5 1\n0 1 0 0 0 1 .5 .5 .5 "
           "1\n3 0 1 2\n",
           "cn.off");
    CHECK(m && m->n_faces == 1);
    fct_mesh_free(m);
    /* no header keyword at all, comments between faces, trailing comments */
    m = rd("3 1 0\n0 0 0\n1 0 0 # x\n0 1 0\n# between\n3 0 1 2 # tail\n", "nohdr.off");
    CHECK(m && m->n_faces == 1 && !m->face_colors);
    fct_mesh_free(m);
}

static void test_off_polygons_colors(void)
{
    fct_mesh *m = rd("OFF\n6 3 0\n0 0 0\n1 0 0\n2 0 0\n2 1 0\n1 1 0\n0 1 0\n"
                     "6 0 1 2 3 4 5 255 0 0\n"
                     "3 0 1 4 0.0 0.5 1.0 0.25\n"
                     "4 1 2 3 4 7\n",
                     "poly.off");
    CHECK(m != NULL);
    if (!m) return;
    CHECK_EQ_INT(m->n_faces, 3);
    CHECK_EQ_INT(m->n_triangles, 4 + 1 + 2);
    CHECK_EQ_INT(fct_mesh_face_size(m, 0), 6);
    CHECK_EQ_INT(fct_mesh_face_verts(m, 2)[3], 4);
    CHECK(m->face_colors != NULL);
    if (m->face_colors) {
        CHECK(!memcmp(m->face_colors, "\xff\x00\x00\xff", 4));
        CHECK(m->face_colors[4] == 0 && m->face_colors[5] == 128 && m->face_colors[6] == 255 &&
              m->face_colors[7] == 64);
    }
    for (uint32_t t = 0; t < m->n_triangles; t++) CHECK(m->tri_face[t] < 3);
    CHECK_EQ_INT(m->tri_face[0], 0);
    CHECK_EQ_INT(m->tri_face[6], 2);
    double a;
    fct_mesh_area_volume(&a, NULL, m);
    CHECK_NEAR(a, 2 + 0.5 + 1, 1e-12);
    fct_mesh_free(m);
    /* a face repeating a vertex is kept as input face but not triangulated */
    m = rd("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 1\n", "degen.off");
    CHECK(m && m->n_faces == 2 && m->n_triangles == 1 && m->n_dropped_faces == 1);
    fct_mesh_free(m);
}

static void test_off_errors(void)
{
    RD_FAIL("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n", "idx.off", FCT_ERR_INVALID, "line 6");
    RD_FAIL("OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "nan.off", FCT_ERR_PARSE, "line 4");
    RD_FAIL("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 inf\n3 0 1 2\n", "inf.off", FCT_ERR_PARSE, "not finite");
    RD_FAIL("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 1e999\n3 0 1 2\n", "huge.off", FCT_ERR_PARSE, "line 5");
    RD_FAIL("OFF\n-3 1 0\n", "neg.off", FCT_ERR_PARSE, "negative");
    RD_FAIL("OFF\n3 -1 0\n", "negf.off", FCT_ERR_PARSE, "negative");
    RD_FAIL("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "short.off", FCT_ERR_PARSE,
            "end of file");
    RD_FAIL("OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n", "coords.off", FCT_ERR_PARSE, "line 4");
    RD_FAIL("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "few.off", FCT_ERR_PARSE, "face 0");
    RD_FAIL("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 x 2\n", "tok.off", FCT_ERR_PARSE, "line 6");
    RD_FAIL("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "nofaces.off", FCT_ERR_EMPTY, "no faces");
    /* A face of no vertices: no format can write it back (OBJ's bare 'f'
     * was skipped by the OBJ reader, so a round trip lost it). */
    RD_FAIL("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0\n", "zero.off", FCT_ERR_PARSE,
            "line 7: face 1 has no vertices");
    RD_FAIL("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf\n", "zero.obj", FCT_ERR_PARSE,
            "line 5: 'f' with no vertices");
    RD_FAIL("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf  \r\n", "zero2.obj", FCT_ERR_PARSE, "line 5");
    RD_FAIL("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf", "zero3.obj", FCT_ERR_PARSE, "line 5");
    RD_FAIL("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
            "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0\n",
            "zero.ply", FCT_ERR_PARSE, "face 1: empty vertex list");
    {
        const double pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
        const uint32_t sizes[2] = {3, 0}, idx[3] = {0, 1, 2};
        fct_mesh *m = NULL;
        CHECK_EQ_INT(fct_mesh_new_copy(&m, 3, pos, 2, sizes, idx, NULL), FCT_ERR_INVALID);
        CHECK_STR_CONTAINS(fct_last_error(), "face 1 has no vertices");
        CHECK(m == NULL);
    }
    RD_FAIL("4OFF\n3 1 0\n", "four.off", FCT_ERR_UNSUPPORTED, "line 1");
    RD_FAIL("OFF\nx y z\n", "garb.off", FCT_ERR_PARSE, "line 2");
    RD_FAIL("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n", "bigface.off", FCT_ERR_LIMIT,
            "line 6");
    /* 2^31 vertices declared: refused at once, nothing allocated */
    double t0 = fct_time_now();
    RD_FAIL("OFF\n2147483648 1 0\n0 0 0\n", "big.off", FCT_ERR_LIMIT, "line 2");
    RD_FAIL("OFF\n99999999999999999999 1 0\n", "huge2.off", FCT_ERR_LIMIT, "too large");
    RD_FAIL("OFF\n3 4294967295 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "bigf.off", FCT_ERR_LIMIT, NULL);
    CHECK(fct_time_now() - t0 < 0.5);
}

FCT_TESTS(TEST(test_off_variants), TEST(test_off_polygons_colors), TEST(test_off_errors))
