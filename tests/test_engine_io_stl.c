/* The STL reader (engine/io_stl.c), ASCII and binary. */
#include "engine_internal.h"
#include "fct_test.h"
#include "io_test_util.h"

#include <sys/stat.h>
#include <unistd.h>

/* ---- STL ------------------------------------------------------------------- */

static void test_stl(void)
{
    const char *t =
        "solid s\n facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n"
        "   vertex 1 0 0\n  endloop\n endfacet\n facet normal 0 0 1\n outer loop\n"
        "vertex 0 0 -0.0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid s\n";
    fct_mesh *m = rd(t, "a.stl");
    CHECK(m && m->n_vertices == 3 && m->n_faces == 2); /* -0.0 welded with 0.0 */
    fct_mesh_free(m);
    for (size_t cut = 0; cut < strlen(t); cut++) {
        m = NULL;
        int rc = fct_mesh_read_memory(&m, t, cut, FCT_FMT_STL, "cut.stl");
        CHECK(rc < 0 ? m == NULL : m != NULL);
        fct_mesh_free(m);
    }
    /* binary STL whose header starts with "solid": 2 triangles of a square */
    unsigned char b[84 + 100];
    memset(b, 0, sizeof b);
    memcpy(b, "solid but binary", 16);
    uint32_t n = 2;
    memcpy(b + 80, &n, 4);
    float tr[2][9] = {{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 0, -0.0f, 1, 0}};
    for (int i = 0; i < 2; i++) memcpy(b + 84 + 50 * i + 12, tr[i], 36);
    m = NULL;
    CHECK_EQ_INT(fct_mesh_read_memory(&m, b, sizeof b, FCT_FMT_AUTO, "b.stl"), 0);
    CHECK(m && m->n_vertices == 4 && m->n_triangles == 2);
    fct_mesh_free(m);
    /* the same bytes named .off: the content wins */
    CHECK_EQ_INT(fct_mesh_read_memory(&m, b, sizeof b, FCT_FMT_AUTO, "lies.off"), 0);
    fct_mesh_free(m);
    m = NULL;
    rd_fail(b, sizeof b - 1, "cut.stl", FCT_ERR_LIMIT, "offset 80");
    float nanv = NAN;
    memcpy(b + 84 + 50 + 12 + 16, &nanv, 4);
    rd_fail(b, sizeof b, "nan.stl", FCT_ERR_PARSE, "offset 158");
    RD_FAIL("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n",
            "two.stl", FCT_ERR_PARSE, "line 6");
    RD_FAIL("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvortex 0 1 0\n",
            "word.stl", FCT_ERR_PARSE, "vortex");
}

FCT_TESTS(TEST(test_stl))
