/* The PLY reader (engine/io_ply.c, io_ply_header.c): binary both ways,
 * ASCII, and bad input failing with the line or byte offset. */
#include "engine_internal.h"
#include "fct_test.h"
#include "io_test_util.h"

#include <sys/stat.h>
#include <unistd.h>

/* A binary PLY with odd types and order: float coords after a uchar
 * "quality", an element before the vertices, ushort/int indices with a uint
 * count, a list property on faces to skip, per-face colours. */
static void make_binary_ply(buf *b, int be)
{
    b->n = 0;
    puts_b(b,
           be ? "ply\nformat binary_big_endian 1.0\n" : "ply\nformat binary_little_endian 1.0\n");
    puts_b(
        b,
        "comment odd layout\nelement camera 1\nproperty list uchar short junk\nproperty double f\n"
        "element vertex 4\nproperty uchar quality\nproperty float z\nproperty float y\n"
        "property float x\nproperty list ushort uchar tags\n"
        "element face 2\nproperty uchar red\nproperty list uint ushort vertex_index\n"
        "property list uchar int other\nproperty uchar green\nproperty uchar blue\n"
        "element tail 2\nproperty int t\nend_header\n");
    unsigned char c2 = 2;
    int16_t j[2] = {7, 8};
    double f = 1.5;
    put(b, &c2, 1, 0), put(b, j, 2, be), put(b, j + 1, 2, be), put(b, &f, 8, be);
    float xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int v = 0; v < 4; v++) {
        unsigned char q = 9;
        float z = 0.25f * v;
        uint16_t nt = (uint16_t)(v % 2);
        put(b, &q, 1, 0), put(b, &z, 4, be), put(b, &xy[v][1], 4, be), put(b, &xy[v][0], 4, be);
        put(b, &nt, 2, be);
        if (nt) put(b, &q, 1, 0);
    }
    for (int fc = 0; fc < 2; fc++) {
        unsigned char red = (unsigned char)(10 + fc), g = 20, bl = 30, n_other = 1;
        uint32_t n = fc ? 4 : 3;
        uint16_t idx[2][4] = {{0, 1, 2, 0}, {0, 1, 2, 3}};
        int32_t other = -5;
        put(b, &red, 1, 0), put(b, &n, 4, be);
        for (uint32_t i = 0; i < n; i++) put(b, &idx[fc][i], 2, be);
        put(b, &n_other, 1, 0), put(b, &other, 4, be), put(b, &g, 1, 0), put(b, &bl, 1, 0);
    }
    int32_t t = 1;
    put(b, &t, 4, be), put(b, &t, 4, be);
}

static void check_odd_ply(const fct_mesh *m)
{
    CHECK(m != NULL);
    if (!m) return;
    CHECK_EQ_INT(m->n_vertices, 4);
    CHECK_EQ_INT(m->n_faces, 2);
    CHECK_EQ_INT(m->n_triangles, 3);
    CHECK(m->positions[3 * 2 + 0] == 1 && m->positions[3 * 2 + 1] == 1 &&
          m->positions[3 * 2 + 2] == 0.5);
    CHECK(m->positions[3 * 3 + 0] == 0 && m->positions[3 * 3 + 1] == 1);
    CHECK_EQ_INT(fct_mesh_face_size(m, 1), 4);
    CHECK(m->face_colors && m->face_colors[0] == 10 && m->face_colors[4] == 11 &&
          m->face_colors[5] == 20 && m->face_colors[6] == 30);
}

static void test_ply_binary(void)
{
    buf b;
    for (int be = 0; be < 2; be++) {
        make_binary_ply(&b, be);
        fct_mesh *m = NULL;
        int rc = fct_mesh_read_memory(&m, b.d, b.n, FCT_FMT_AUTO, be ? "be.ply" : "le.ply");
        CHECK_MSG(rc == 0, "%s", fct_last_error());
        check_odd_ply(m);
        fct_mesh_free(m);
        /* every prefix: an error or a mesh, never a crash (run under ASan) */
        size_t body = 0;
        for (size_t i = 0; i + 11 <= b.n && !body; i++)
            if (!memcmp(b.d + i, "end_header\n", 11)) body = i + 11;
        for (size_t cut = 0; cut < b.n; cut++) {
            rc = fct_mesh_read_memory(&m, b.d, cut, FCT_FMT_PLY, "cut.ply");
            CHECK_MSG(rc < 0 && m == NULL, "prefix %zu read", cut);
            if (rc < 0 && cut >= body) CHECK_STR_CONTAINS(fct_last_error(), "offset");
        }
    }
}

static void test_ply_ascii(void)
{
    const char *t = "ply\nformat ascii 1.0\ncomment c\nelement vertex 4\nproperty double y\n"
                    "property int x\nproperty float z\nproperty list uchar float nrm\n"
                    "element face 2\nproperty list int uint vertex_indices\nproperty float red\n"
                    "property float green\nproperty float blue\nelement extra 1\n"
                    "property list uchar uchar stuff\nend_header\n"
                    "0 0 0 0\n0 1 0 2 0.5 0.5\n1 1 0.5 0\n1 0 0 1 7\n"
                    "3 0 1 2 1 0 0\n4 0 1 2 3 0 0.5 1\n3 1 2 3\n";
    fct_mesh *m = rd(t, "a.ply");
    CHECK(m && m->n_vertices == 4 && m->n_faces == 2 && m->n_triangles == 3);
    if (m) {
        CHECK(m->positions[6] == 1 && m->positions[7] == 1 && m->positions[8] == 0.5);
        CHECK(m->face_colors && m->face_colors[0] == 255 && m->face_colors[5] == 128);
    }
    fct_mesh_free(m);
    for (size_t cut = 0; cut < strlen(t); cut++) {
        m = NULL;
        int rc = fct_mesh_read_memory(&m, t, cut, FCT_FMT_PLY, "cut.ply");
        /* a cut inside the last list can still leave a valid file */
        CHECK(rc < 0 ? m == NULL : m != NULL);
        if (rc < 0) CHECK(strstr(fct_last_error(), "line ") != NULL || cut == 0);
        fct_mesh_free(m);
    }
}

static void test_ply_errors(void)
{
    const char *hdr =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    char t[1024];
    snprintf(t, sizeof t, "%s0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", hdr);
    RD_FAIL(t, "idx.ply", FCT_ERR_INVALID, "out of range");
    snprintf(t, sizeof t, "%s0 0 0\n1 NaN 0\n0 1 0\n3 0 1 2\n", hdr);
    RD_FAIL(t, "nan.ply", FCT_ERR_PARSE, "line 11");
    snprintf(t, sizeof t, "%s0 0 0\n1 0 0\n0 1 0\n3 0 1 -2\n", hdr);
    RD_FAIL(t, "negidx.ply", FCT_ERR_INVALID, "line 13");
    RD_FAIL("ply\nformat ascii 1.0\nelement vertex -1\n", "neg.ply", FCT_ERR_PARSE, "line 3");
    RD_FAIL("ply\nformat ascii 1.0\nelement vertex 2147483648\nproperty float x\nproperty float y\n"
            "property float z\nend_header\n0 0 0\n",
            "big.ply", FCT_ERR_LIMIT, "declares");
    RD_FAIL("ply\nformat binary_little_endian 1.0\nelement vertex 4294967296\nproperty float x\n"
            "property float y\nproperty float z\nend_header\n",
            "big2.ply", FCT_ERR_LIMIT, NULL);
    RD_FAIL("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n", "nohdr.ply",
            FCT_ERR_PARSE, "end_header");
    RD_FAIL("ply\nformat ascii 2.0 x\nelement vertex 1\nproperty float x\nproperty float y\n"
            "property float z\nproperty wibble w\nend_header\n0 0 0\n",
            "type.ply", FCT_ERR_PARSE, "line 7");
    RD_FAIL("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float "
            "y\nend_header\n0 0\n",
            "noz.ply", FCT_ERR_PARSE, "x, y or z");
    RD_FAIL("ply\nformat ebcdic 1.0\nend_header\n", "fmt.ply", FCT_ERR_UNSUPPORTED, "line 2");
    /* a binary face list of 255 on every face, in a file far too short */
    buf b;
    b.n = 0;
    puts_b(&b, "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
               "property float y\nproperty float z\nelement face 100\n"
               "property list uchar int vertex_indices\nend_header\n");
    memset(b.d + b.n, 0, 36);
    b.n += 36;
    memset(b.d + b.n, 255, 1000);
    b.n += 1000;
    rd_fail(b.d, b.n, "list255.ply", FCT_ERR_PARSE, "offset 208");
    /* vertices only (like b9.ply) */
    snprintf(
        t, sizeof t,
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n1 0 0\n0 1 0\n");
    RD_FAIL(t, "b9like.ply", FCT_ERR_EMPTY, "no faces");
}

FCT_TESTS(TEST(test_ply_binary), TEST(test_ply_ascii), TEST(test_ply_errors))
