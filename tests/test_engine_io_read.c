/* Reading (engine/io_read.c): the coordinate range every reader keeps,
 * input cut short at every byte, files and garbage, format names and
 * detection. */
#include "engine_internal.h"
#include "fct_test.h"
#include "io_test_util.h"

#include <sys/stat.h>
#include <unistd.h>

/* ---- the coordinate range --------------------------------------------------- */

/* FCT_COORD_MAX and FCT_EXTENT_MIN in every reader: beyond them a cube's
 * polygonization had NaN areas or no polygons and the descriptors failed
 * ("d2: mesh has no area"); now the file is refused and the message says
 * where and why. */
static void test_coordinate_range(void)
{
    RD_FAIL("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 1.5e100\n3 0 1 2\n", "big.off", FCT_ERR_PARSE,
            "line 5: vertex 2: coordinate 1.5e+100 is beyond");
    RD_FAIL("OFF\n3 1 0\n0 0 0\n-1e300 0 0\n0 1 0\n3 0 1 2\n", "neg.off", FCT_ERR_PARSE, "line 4");
    fct_mesh *m = rd("OFF\n3 1 0\n0 0 0\n1e100 0 0\n0 -1e100 0\n3 0 1 2\n", "edge.off");
    CHECK(m && m->positions[3] == 1e100);
    fct_mesh_free(m);
    RD_FAIL("v 0 0 0\nv 1 0 0\nv 0 1 -2e100\nf 1 2 3\n", "big.obj", FCT_ERR_PARSE, "line 3");
    RD_FAIL("v 0 0 0\nv 1 0 0\nv 0 1 -2e100\nf 1 2 3\n", "big2.obj", FCT_ERR_PARSE, "beyond");
    RD_FAIL(
        "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1e200 0 0\nvertex 0 1 0\n"
        "endloop\nendfacet\nendsolid x\n",
        "big.stl", FCT_ERR_PARSE, "line 5");
    const char *hdr =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
        "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    char t[1024];
    snprintf(t, sizeof t, "%s0 0 0\n1 0 0\n0 1e150 0\n3 0 1 2\n", hdr);
    RD_FAIL(t, "big.ply", FCT_ERR_PARSE, "line 12");
    /* binary PLY of doubles: the offset of the coordinate */
    buf b;
    b.n = 0;
    puts_b(&b, "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\n"
               "property double y\nproperty double z\nelement face 1\n"
               "property list uchar int vertex_indices\nend_header\n");
    size_t body = b.n;
    double xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, -3e101};
    for (int i = 0; i < 9; i++) put(&b, xyz + i, 8, 0);
    unsigned char three = 3;
    int32_t idx[3] = {0, 1, 2};
    put(&b, &three, 1, 0);
    for (int i = 0; i < 3; i++) put(&b, idx + i, 4, 0);
    char want[64];
    snprintf(want, sizeof want, "offset %zu", body + 64);
    rd_fail(b.d, b.n, "big_bin.ply", FCT_ERR_PARSE, want);
    rd_fail(b.d, b.n, "big_bin2.ply", FCT_ERR_PARSE, "beyond");
    /* The extent: a mesh 1e-101 across is refused, one 1e-99 across and
     * one with every vertex on one point (a degenerate mesh, not a tiny
     * one) are read. */
    RD_FAIL("OFF\n3 1 0\n1e-101 0 0\n0 1e-101 0\n0 0 0\n3 0 1 2\n", "tiny.off", FCT_ERR_INVALID,
            "span only 1e-101");
    m = rd("OFF\n3 1 0\n1e-99 0 0\n0 1e-99 0\n0 0 0\n3 0 1 2\n", "small.off");
    CHECK(m != NULL);
    fct_mesh_free(m);
    m = rd("OFF\n3 1 0\n5 5 5\n5 5 5\n5 5 5\n3 0 1 2\n", "point.off");
    CHECK(m != NULL);
    fct_mesh_free(m);
    /* The constructor and the check itself. */
    double pos[9] = {0, 0, 0, 1, NAN, 0, 0, 1, 0};
    uint32_t tri[3] = {0, 1, 2};
    m = (fct_mesh *)1;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 3, pos, 1, NULL, tri, NULL), FCT_ERR_INVALID);
    CHECK(m == NULL);
    CHECK_STR_CONTAINS(fct_last_error(), "vertex 1: coordinate is not finite");
    pos[4] = 2e100;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 3, pos, 1, NULL, tri, NULL), FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "vertex 1: coordinate 2e+100 is beyond");
    pos[4] = 0;
    CHECK_EQ_INT(fct_mesh_check_range(pos, 3), 0);
    for (int i = 0; i < 9; i++) pos[i] *= 1e-101;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 3, pos, 1, NULL, tri, NULL), FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "span only");
    CHECK_EQ_INT(fct_mesh_check_range(NULL, 0), 0);
}

/* ---- truncation of every format at every byte ----------------------------- */

static void test_truncated_everywhere(void)
{
    fct_mesh *m = awkward_mesh(1), *box = NULL;
    fct_gen_box(&box, 1, 1, 1, 1); /* binary STL cannot hold the awkward doubles */
    char path[4096];
    const char *names[] = {"tr.off",    "tr.obj", "tr.ply",  "tr_b.ply",
                           "tr_be.ply", "tr.stl", "tr_b.stl"};
    int bin[] = {0, 0, 0, 1, 1, 0, 1}, be[] = {0, 0, 0, 0, 1, 0, 0};
    for (int i = 0; i < 7; i++) {
        fct_mesh_write_opts o = {FCT_FMT_AUTO, bin[i], be[i], 1};
        fct_t_tmp_path(path, sizeof path, names[i]);
        CHECK_EQ_INT(fct_mesh_write(path, i == 6 ? box : m, &o), 0);
        FILE *fp = fopen(path, "rb");
        char *data = malloc(1 << 20);
        size_t n = fp ? fread(data, 1, 1 << 20, fp) : 0;
        if (fp) fclose(fp);
        unlink(path);
        CHECK(n > 100);
        int ok = 0, err = 0, bad = 0;
        for (size_t cut = 0; cut <= n; cut++) {
            /* a copy of exactly `cut` bytes, so ASan sees any over-read */
            char *d = malloc(cut ? cut : 1);
            memcpy(d, data, cut);
            fct_mesh *r = NULL;
            int rc = fct_mesh_read_memory(&r, d, cut, FCT_FMT_AUTO, names[i]);
            if (rc == 0) {
                ok++;
                if (!r || r->n_faces == 0) bad++;
            } else {
                err++;
                if (r || !strstr(fct_last_error(), names[i])) bad++;
            }
            fct_mesh_free(r);
            free(d);
        }
        CHECK_MSG(bad == 0, "%s: %d bad outcomes", names[i], bad);
        CHECK_MSG(err > 0 && ok >= 1, "%s: %d ok, %d errors", names[i], ok, err);
        free(data);
    }
    fct_mesh_free(m);
    fct_mesh_free(box);
}

/* ---- files, garbage, limits ---------------------------------------------------- */

static void test_files_and_garbage(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_mesh_read(&m, "/nonexistent/dir/x.off", FCT_FMT_AUTO), FCT_ERR_IO);
    CHECK_STR_CONTAINS(fct_last_error(), "cannot open '/nonexistent/dir/x.off'");
    char dir[4096];
    fct_t_tmp_path(dir, sizeof dir, "adir.off");
    mkdir(dir, 0755);
    CHECK_EQ_INT(fct_mesh_read(&m, dir, FCT_FMT_AUTO), FCT_ERR_IO);
    CHECK_STR_CONTAINS(fct_last_error(), "is a directory");
    rmdir(dir);
    char path[4096];
    fct_t_tmp_path(path, sizeof path, "empty.ply");
    FILE *fp = fopen(path, "wb");
    if (fp) fclose(fp);
    CHECK(fct_mesh_read(&m, path, FCT_FMT_AUTO) < 0 && !m);
    CHECK_STR_CONTAINS(fct_last_error(), "empty");
    unlink(path);
    RD_FAIL("", "empty.off", FCT_ERR_EMPTY, "empty");
    /* random bytes under every name: refused, never a crash */
    uint64_t s = 1;
    unsigned char g[3000];
    const char *names[] = {"g.off", "g.ply", "g.obj", "g.stl", "g"};
    for (int r = 0; r < 200; r++) {
        size_t n = 1 + fct_rand_next(&s) % sizeof g;
        for (size_t i = 0; i < n; i++) g[i] = (unsigned char)fct_rand_next(&s);
        if (r % 3 == 1) memcpy(g, "ply\nformat binary_little_endian 1.0\n", n < 36 ? n : 36);
        if (r % 3 == 2) memcpy(g, "OFF\n", n < 4 ? n : 4);
        for (int k = 0; k < 5; k++) {
            int rc = fct_mesh_read_memory(&m, g, n, FCT_FMT_AUTO, names[k]);
            CHECK(rc < 0 ? m == NULL : m != NULL);
            fct_mesh_free(m);
            m = NULL;
        }
    }
    g[0] = 1;
    rd_fail(g, 100, "g", FCT_ERR_UNSUPPORTED, "unknown format");
}

static void test_big_garbage_file(void)
{
    if (getenv("FCT_SANITIZED")) FCT_SKIP("sanitized run");
    /* A 2 GB sparse file of zero bytes under each name: refused quickly. */
    const char *names[] = {"z.off", "z.ply", "z.obj", "z.stl", "z"};
    for (int k = 0; k < 5; k++) {
        char path[4096];
        fct_t_tmp_path(path, sizeof path, names[k]);
        FILE *fp = fopen(path, "wb");
        if (!fp || ftruncate(fileno(fp), (off_t)2 << 30) != 0) {
            if (fp) fclose(fp);
            unlink(path);
            FCT_SKIP("cannot make a sparse file");
        }
        fclose(fp);
        fct_mesh *m = NULL;
        double t0 = fct_time_now();
        int rc = fct_mesh_read(&m, path, FCT_FMT_AUTO);
        double dt = fct_time_now() - t0;
        CHECK_MSG(rc < 0 && !m, "%s read", names[k]);
        CHECK_MSG(dt < 1.0, "%s took %.2f s", names[k], dt);
        CHECK_STR_CONTAINS(fct_last_error(), names[k]);
        unlink(path);
    }
}

static void test_format_names(void)
{
    CHECK_EQ_INT(fct_format_from_path("a/b.c/X.PLY"), FCT_FMT_PLY);
    CHECK_EQ_INT(fct_format_from_path("a.obj"), FCT_FMT_OBJ);
    CHECK_EQ_INT(fct_format_from_path("dir.off/noext"), FCT_FMT_AUTO);
    CHECK_EQ_INT(fct_format_from_path(NULL), FCT_FMT_AUTO);
    CHECK_EQ_INT(fct_format_sniff("ply\nformat", 10), FCT_FMT_PLY);
    CHECK_EQ_INT(fct_format_sniff("# c\nCOFF\n", 9), FCT_FMT_OFF);
    CHECK_EQ_INT(fct_format_sniff("# c\nv 1 2 3\n", 12), FCT_FMT_OBJ);
    CHECK_EQ_INT(fct_format_sniff("solid x\n", 8), FCT_FMT_STL);
    CHECK_EQ_INT(fct_format_sniff("hello", 5), FCT_FMT_AUTO);
    CHECK(!strcmp(fct_format_name(FCT_FMT_STL), "stl"));
}

FCT_TESTS(TEST(test_coordinate_range), TEST(test_truncated_everywhere),
          TEST(test_files_and_garbage), TEST(test_big_garbage_file), TEST(test_format_names))
