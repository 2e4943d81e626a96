/* The OBJ reader (engine/io_obj.c). */
#include "engine_internal.h"
#include "fct_test.h"
#include "io_test_util.h"

#include <sys/stat.h>
#include <unistd.h>

/* ---- OBJ ------------------------------------------------------------------- */

static void test_obj(void)
{
    fct_mesh *m =
        rd("# c\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0 1.0\nv 1 1 0 0.5 0.5 0.5\nv 0 1 0\n"
           "vt 0 0\nvn 0 0 1\ng grp\nusemtl m\ns off\n"
           "f 1 2 3\nf 1/1 3/1 4/1\nf 1//1 2//1 3//1\nf 1/1/1 3/1/1 4/1/1\n"
           "f -4 -3 -2 -1\nl 1 2\nf 1 2 \\\n 3 4\n",
           "a.obj");
    CHECK(m != NULL);
    if (!m) return;
    CHECK_EQ_INT(m->n_vertices, 4);
    CHECK_EQ_INT(m->n_faces, 6);
    CHECK_EQ_INT(m->n_triangles, 4 + 2 + 2);
    CHECK_EQ_INT(fct_mesh_face_size(m, 4), 4);
    CHECK_EQ_INT(fct_mesh_face_verts(m, 4)[0], 0);
    CHECK_EQ_INT(fct_mesh_face_verts(m, 4)[3], 3);
    CHECK_EQ_INT(fct_mesh_face_size(m, 5), 4);
    fct_mesh_free(m);
    RD_FAIL("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "idx.obj", FCT_ERR_INVALID, "line 4");
    RD_FAIL("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", "neg.obj", FCT_ERR_INVALID, "line 4");
    /* An index too long for 64 bits is named as written, not saturated. */
    RD_FAIL("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n", "sat.obj", FCT_ERR_INVALID,
            "index 99999999999999999999 out of range");
    RD_FAIL("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -99999999999999999999/1\n", "sat2.obj",
            FCT_ERR_INVALID, "index -99999999999999999999 out of range");
    RD_FAIL("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "zero.obj", FCT_ERR_PARSE, "line 4");
    RD_FAIL("v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n", "inf.obj", FCT_ERR_PARSE, "line 2");
    RD_FAIL("v 0 0\nf 1 2 3\n", "short.obj", FCT_ERR_PARSE, "line 1");
    RD_FAIL("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", "tok.obj", FCT_ERR_PARSE, "line 4");
    RD_FAIL("v 0 0 0\nv 1 0 0\n", "nof.obj", FCT_ERR_EMPTY, "no faces");
    /* a face before its vertices is accepted */
    m = rd("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", "late.obj");
    CHECK(m && m->n_triangles == 1);
    fct_mesh_free(m);
}

FCT_TESTS(TEST(test_obj))
