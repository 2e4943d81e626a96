/* Mesh readers and writers: every format and variant, exact round trips,
 * and bad input that must fail cleanly with a message naming the file and
 * the line or byte offset. */
#include "engine_internal.h"
#include "fct_test.h"

#include <sys/stat.h>
#include <unistd.h>

static fct_mesh *rd(const char *text, const char *name)
{
    fct_mesh *m = NULL;
    int rc = fct_mesh_read_memory(&m, text, strlen(text), FCT_FMT_AUTO, name);
    if (rc) fprintf(stderr, "  (%s: %s)\n", name, fct_last_error());
    return m;
}

/* Expect failure with status st (0 = any) and a message containing `want`. */
static void rd_fail(const void *data, size_t size, const char *name, int st, const char *want)
{
    fct_mesh *m = NULL;
    int rc = fct_mesh_read_memory(&m, data, size, FCT_FMT_AUTO, name);
    CHECK_MSG(rc < 0 && m == NULL, "%s: read should fail", name);
    if (st) CHECK_MSG(rc == st, "%s: status %d, want %d (%s)", name, rc, st, fct_last_error());
    CHECK_STR_CONTAINS(fct_last_error(), name);
    if (want) CHECK_STR_CONTAINS(fct_last_error(), want);
    fct_mesh_free(m);
}
#define RD_FAIL(text, name, st, want) rd_fail((text), strlen(text), (name), (st), (want))

/* ---- number parsing -------------------------------------------------------- */

static void test_parse_double_exact(void)
{
    static const char *const cases[] = {
        "0", "-0", "1", "-1.5", "0.1", "3.14159", "1e10", "1E-10", "123456789012345678",
        "0.30000000000000004", "2.2250738585072014e-308", "4.9406564584124654e-324",
        "1.7976931348623157e308", "9007199254740993", "0.000001234", "-.5", "5.", "1e+22",
        "1e23", "8.98846567431158e307", "123.456e-7", "0.1000000000000000055511151231257827",
        "7.2057594037927933e16", "1e-400", "00001.2500", "1.0000000000000002",
        /* exact ties between two doubles: round half to even */
        "4503599627370496.5", "4503599627370497.5", "2251799813685248.25", "2251799813685248.75",
        "9007199254740991.5", "1125899906842624.125", "1125899906842624.375"};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double a = 0, b = strtod(cases[i], NULL);
        const char *s = cases[i], *e = s + strlen(s);
        CHECK_MSG(fct_parse_double(&a, s, e) == e, "%s not consumed", s);
        CHECK_MSG(memcmp(&a, &b, sizeof a) == 0, "%s: %.17g vs strtod %.17g", s, a, b);
    }
    /* random doubles printed at 17, 16 and 15 digits read back as strtod does */
    uint64_t st = 42;
    int bad = 0;
    int rounds = getenv("FCT_SANITIZED") ? 100000 : 400000;
    for (int i = 0; i < rounds; i++) {
        uint64_t bits = fct_rand_next(&st);
        double d;
        if (i % 2) {
            memcpy(&d, &bits, 8);
            if (!isfinite(d)) continue;
        } else {
            d = (fct_rand_unit(&st) - 0.5) * pow(10, (int)(fct_rand_next(&st) % 40) - 20);
        }
        char buf[64];
        if (i % 5 == 4) { /* a random decimal of 16-19 digits, exponent -22..0 */
            int nd = 16 + (int)(fct_rand_next(&st) % 4), n = 0;
            buf[n++] = (char)('1' + fct_rand_next(&st) % 9);
            for (int j = 1; j < nd; j++) buf[n++] = (char)('0' + fct_rand_next(&st) % 10);
            if (i % 10 == 9) buf[n - 1] = '5'; /* near ties */
            n += snprintf(buf + n, sizeof buf - (size_t)n, "e-%d", (int)(fct_rand_next(&st) % 23));
        } else {
            snprintf(buf, sizeof buf, "%.*g", 15 + i % 3, d);
        }
        double a, b = strtod(buf, NULL);
        const char *e = buf + strlen(buf);
        if (fct_parse_double(&a, buf, e) != e || memcmp(&a, &b, 8)) bad++;
    }
    CHECK_EQ_INT(bad, 0);
    double d;
    const char *s = "nan inf -Infinity";
    CHECK(fct_parse_double(&d, s, s + 3) == s + 3 && isnan(d));
    CHECK(fct_parse_double(&d, s + 4, s + 7) == s + 7 && isinf(d) && d > 0);
    CHECK(fct_parse_double(&d, s + 8, s + 17) == s + 17 && isinf(d) && d < 0);
    s = "abc";
    CHECK(fct_parse_double(&d, s, s + 3) == NULL);
    s = "-";
    CHECK(fct_parse_double(&d, s, s + 1) == NULL);
    s = "1e";
    CHECK(fct_parse_double(&d, s, s + 2) == s + 1 && d == 1);
    s = "12345"; /* bounded by end: only "12" */
    CHECK(fct_parse_double(&d, s, s + 2) == s + 2 && d == 12);
    uint64_t u;
    s = "99999999999999999999999";
    CHECK(fct_parse_u64(&u, s, s + strlen(s)) && u == UINT64_MAX);
}

/* ---- OFF ------------------------------------------------------------------- */

/* The fast writer formatting gives printf's text, byte for byte: edge cases
 * of the %g layout (exponent switches at -5/-4 and at the precision), powers
 * of ten and their neighbours, the fallback ranges, and random values of the
 * kinds meshes hold.  The reference is the plain snprintf + strtod loop. */
static void test_format_double(void)
{
    static const double cases[] = {
        0.0, -0.0, 1, -1, 0.5, 0.1, -0.1, 1.0 / 3, 2.0 / 3, 1e-4, 1e-5, 9.9999999999999991e-5,
        0.00012345678901234567, 1e14, 1e15, 1e16, 1e17, 123456789012345678.0, 1e22, 1e23,
        9.999999999999999e22, 99999999999999.99, 999999999999999.9, 9999999999999998.0,
        0.30000000000000004, 1e-300, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308,
        1e300, -123.456, 4503599627370496.5, 0.999999999999999889, 1.0000000000000002,
        9.5, 0.95, 0.095, 1e-11, 1e-12, 1e27, 1e28, 1e43, 1e44, 3.0e-5, 7.0e-310};
    char a[40], b[40];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        for (int sgn = 0; sgn < 2; sgn++) {
            double d = sgn ? -cases[i] : cases[i];
            double nb[3] = {d, nextafter(d, INFINITY), nextafter(d, -INFINITY)};
            for (int k = 0; k < 3; k++) {
                int na = fct_format_double(a, nb[k]), nr = fct_format_double_printf(b, nb[k]);
                CHECK_MSG(na == nr && !strcmp(a, b), "%a: '%s' vs printf '%s'", nb[k], a, b);
            }
        }
    }
    const double special[] = {NAN, INFINITY, -INFINITY};
    for (int k = 0; k < 3; k++) {
        fct_format_double(a, special[k]);
        fct_format_double_printf(b, special[k]);
        CHECK_MSG(!strcmp(a, b), "'%s' vs printf '%s'", a, b);
    }
    uint64_t st = 7;
    int bad = 0;
    int rounds = getenv("FCT_SANITIZED") ? 60000 : 300000;
    for (int i = 0; i < rounds; i++) {
        uint64_t bits = fct_rand_next(&st);
        double d;
        switch (i % 5) {
        case 0: memcpy(&d, &bits, 8); break; /* any finite bit pattern */
        case 1: d = (fct_rand_unit(&st) - 0.5) * 200; break;
        case 2: d = (double)(int64_t)(bits % 2000001) / 1000.0 - 1000; break; /* short decimals */
        case 3: d = (double)(float)(fct_rand_unit(&st) - 0.5); break;        /* floats */
        default: d = (fct_rand_unit(&st) - 0.5) * pow(10, (int)(bits % 60) - 30); break;
        }
        if (!isfinite(d)) continue;
        int na = fct_format_double(a, d), nr = fct_format_double_printf(b, d);
        if (na != nr || strcmp(a, b)) {
            if (bad++ < 5) CHECK_MSG(0, "%a: '%s' vs printf '%s'", d, a, b);
        }
        double back = 0;
        if (fct_parse_double(&back, a, a + na) != a + na || back != d) bad++;
    }
    CHECK_EQ_INT(bad, 0);
}

static void test_off_variants(void)
{
    fct_mesh *m = rd("OFF\n# comment\n\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n", "a.off");
    CHECK(m && m->n_vertices == 4 && m->n_faces == 2 && m->n_triangles == 2 && !m->face_offsets);
    CHECK(m && m->positions[6] == 1 && m->positions[7] == 1);
    fct_mesh_free(m);
    /* counts on the header line, no edge count, CRLF */
    m = rd("OFF 3 1\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n", "b.off");
    CHECK(m && m->n_vertices == 3 && m->n_faces == 1);
    fct_mesh_free(m);
    /* COFF / NOFF / CNOFF: per-vertex extras skipped */
    m = rd("COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n", "c.off");
    CHECK(m && m->n_vertices == 3 && m->positions[3] == 1 && m->positions[4] == 0);
    fct_mesh_free(m);
    m = rd("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n", "n.off");
    CHECK(m && m->n_faces == 1 && m->positions[7] == 1);
    fct_mesh_free(m);
    m = rd("CNOFF\n3 1 0\n0 0 0 0 0 1 .5 .5 .5 1\n1 0 0 0 0 1 .5 .5 .5 1\n0 1 0 0 0 1 .5 .5 .5 1\n3 0 1 2\n",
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
    RD_FAIL("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "short.off", FCT_ERR_PARSE, "end of file");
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
    RD_FAIL("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n", "bigface.off", FCT_ERR_LIMIT, "line 6");
    /* 2^31 vertices declared: refused at once, nothing allocated */
    double t0 = fct_time_now();
    RD_FAIL("OFF\n2147483648 1 0\n0 0 0\n", "big.off", FCT_ERR_LIMIT, "line 2");
    RD_FAIL("OFF\n99999999999999999999 1 0\n", "huge2.off", FCT_ERR_LIMIT, "too large");
    RD_FAIL("OFF\n3 4294967295 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "bigf.off", FCT_ERR_LIMIT, NULL);
    CHECK(fct_time_now() - t0 < 0.5);
}

/* ---- PLY ------------------------------------------------------------------- */

typedef struct buf {
    unsigned char d[4096];
    size_t n;
} buf;

static void put(buf *b, const void *p, size_t n, int be)
{
    for (size_t i = 0; i < n; i++) b->d[b->n + i] = ((const unsigned char *)p)[be ? n - 1 - i : i];
    b->n += n;
}
static void puts_b(buf *b, const char *s) { put(b, s, strlen(s), 0); }

/* A binary PLY with odd types and order: float coords after a uchar
 * "quality", an element before the vertices, ushort/int indices with a uint
 * count, a list property on faces to skip, per-face colours. */
static void make_binary_ply(buf *b, int be)
{
    b->n = 0;
    puts_b(b, be ? "ply\nformat binary_big_endian 1.0\n" : "ply\nformat binary_little_endian 1.0\n");
    puts_b(b, "comment odd layout\nelement camera 1\nproperty list uchar short junk\nproperty double f\n"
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
    CHECK(m->positions[3 * 2 + 0] == 1 && m->positions[3 * 2 + 1] == 1 && m->positions[3 * 2 + 2] == 0.5);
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
    const char *hdr = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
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
    RD_FAIL("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n", "nohdr.ply", FCT_ERR_PARSE,
            "end_header");
    RD_FAIL("ply\nformat ascii 2.0 x\nelement vertex 1\nproperty float x\nproperty float y\n"
            "property float z\nproperty wibble w\nend_header\n0 0 0\n",
            "type.ply", FCT_ERR_PARSE, "line 7");
    RD_FAIL("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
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
    snprintf(t, sizeof t,
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
             "property float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n"
             "0 0 0\n1 0 0\n0 1 0\n");
    RD_FAIL(t, "b9like.ply", FCT_ERR_EMPTY, "no faces");
}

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
    RD_FAIL("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1e200 0 0\nvertex 0 1 0\n"
            "endloop\nendfacet\nendsolid x\n",
            "big.stl", FCT_ERR_PARSE, "line 5");
    const char *hdr = "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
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

/* Binary STL keeps floats: a mesh whose every coordinate is below their
 * normal range would be written as collapsed triangles, so it is refused;
 * a mesh of ordinary size with one tiny coordinate is written. */
static void test_stl_float_range(void)
{
    double pos[9] = {0, 0, 0, 1e-40, 0, 0, 0, 1e-40, 0};
    uint32_t tri[3] = {0, 1, 2};
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 3, pos, 1, NULL, tri, NULL), 0);
    fct_write_opts o;
    memset(&o, 0, sizeof o);
    o.format = FCT_FMT_STL;
    o.binary = 1;
    FILE *fp = tmpfile();
    CHECK(fp != NULL);
    if (fp && m) {
        CHECK_EQ_INT(fct_mesh_write_file(fp, "tiny.stl", m, &o), FCT_ERR_INVALID);
        CHECK_STR_CONTAINS(fct_last_error(), "below the normal range");
        m->positions[3] = 1;
        CHECK_EQ_INT(fct_mesh_write_file(fp, "ok.stl", m, &o), 0);
        o.binary = 0; /* text keeps every digit */
        m->positions[3] = 1e-40;
        CHECK_EQ_INT(fct_mesh_write_file(fp, "text.stl", m, &o), 0);
    }
    if (fp) fclose(fp);
    fct_mesh_free(m);
}

/* Contracts of the reading and writing API at its edges. */
static void test_api_contracts(void)
{
    fct_mesh *m = rd("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "tri.off");
    char a[4096], b[4096];
    fct_t_tmp_path(a, sizeof a, "linked_a.off");
    fct_t_tmp_path(b, sizeof b, "linked_b.off");
    unlink(a);
    unlink(b);
    CHECK_EQ_INT(fct_mesh_write(a, m, NULL), 0);
    CHECK_EQ_INT(link(a, b), 0);
    struct stat s0, s1;
    CHECK_EQ_INT(stat(a, &s0), 0);
    /* A multiply linked file is written in place: a failure known before
     * writing (unknown format, no mesh) leaves it as it was. */
    fct_write_opts o = {(fct_format)99, 0, 0, 1};
    CHECK_EQ_INT(fct_mesh_write(a, m, &o), FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "unknown format");
    CHECK_EQ_INT(fct_mesh_write(a, NULL, NULL), FCT_ERR_INVALID);
    CHECK_EQ_INT(stat(a, &s1), 0);
    CHECK_EQ_INT(s1.st_size, s0.st_size);
    unlink(a);
    unlink(b);
    /* Constructors clear *out on every failure. */
    fct_halfedge *he = (fct_halfedge *)1;
    CHECK_EQ_INT(fct_halfedge_new(&he, NULL), FCT_ERR_INVALID);
    CHECK(he == NULL);
    /* Empty inputs with NULL arrays (memcpy of NULL was undefined: UBSan). */
    fct_mesh *e = NULL;
    fct_mesh_new_copy(&e, 0, NULL, 0, NULL, NULL, NULL);
    fct_mesh_free(e);
    e = NULL;
    if (m) fct_mesh_new_copy(&e, 3, m->positions, 0, NULL, NULL, NULL);
    fct_mesh_free(e);
    fct_mesh_free(m);
    /* A binary STL declaring more triangles than it holds: a limit, as in
     * OFF and PLY (it was a parse error). */
    unsigned char stl[134];
    memset(stl, 0, sizeof stl);
    uint32_t n = 1000;
    memcpy(stl + 80, &n, 4);
    rd_fail(stl, sizeof stl, "short.stl", 0, "declares 1000 triangles");
    fct_mesh *x = NULL;
    CHECK_EQ_INT(fct_mesh_read_memory(&x, stl, sizeof stl, FCT_FMT_STL, "short.stl"), FCT_ERR_LIMIT);
}

/* ---- OBJ ------------------------------------------------------------------- */

static void test_obj(void)
{
    fct_mesh *m = rd("# c\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0 1.0\nv 1 1 0 0.5 0.5 0.5\nv 0 1 0\n"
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
    RD_FAIL("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n", "sat.obj",
            FCT_ERR_INVALID, "index 99999999999999999999 out of range");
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

/* ---- STL ------------------------------------------------------------------- */

static void test_stl(void)
{
    const char *t = "solid s\n facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n"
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
    RD_FAIL("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n", "two.stl",
            FCT_ERR_PARSE, "line 6");
    RD_FAIL("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvortex 0 1 0\n",
            "word.stl", FCT_ERR_PARSE, "vortex");
}

/* ---- round trips ------------------------------------------------------------ */

/* A polygon mesh with awkward doubles: subnormals, huge, -0, many digits. */
static fct_mesh *awkward_mesh(int colors)
{
    /* 1e100 is FCT_COORD_MAX, the largest coordinate a reader accepts
     * (DBL_MAX's digits are checked in test_format_double). */
    static const double special[] = {5e-324, -0.0, 1e100, 0.1, 1.0 / 3, -2.5e-300,
                                     123456789.123456789, 1e22, 1e23, 2.2250738585072014e-308};
    enum { NV = 40 };
    double pos[3 * NV];
    uint64_t s = 99;
    for (int i = 0; i < 3 * NV; i++)
        pos[i] = i < 10 ? special[i] : (fct_rand_unit(&s) - 0.5) * pow(10, (int)(fct_rand_next(&s) % 30) - 15);
    uint32_t sizes[12], idx[200], ni = 0;
    uint8_t col[48];
    for (int f = 0; f < 12; f++) {
        sizes[f] = 3 + (uint32_t)(f % 4);
        for (uint32_t k = 0; k < sizes[f]; k++) idx[ni++] = (uint32_t)(f * 3 + k) % NV;
        for (int k = 0; k < 4; k++) col[4 * f + k] = (uint8_t)(f * 20 + k);
    }
    fct_mesh *m = NULL;
    fct_mesh_new_copy(&m, NV, pos, 12, sizes, idx, colors ? col : NULL);
    return m;
}

static int same_mesh(const fct_mesh *a, const fct_mesh *b, int colors)
{
    if (!a || !b || a->n_vertices != b->n_vertices || a->n_faces != b->n_faces) return 0;
    if (memcmp(a->positions, b->positions, 24 * (size_t)a->n_vertices)) return 0;
    for (uint32_t f = 0; f < a->n_faces; f++) {
        uint32_t n = fct_mesh_face_size(a, f);
        if (n != fct_mesh_face_size(b, f) || memcmp(fct_mesh_face_verts(a, f), fct_mesh_face_verts(b, f), 4 * n))
            return 0;
        if (colors && (!b->face_colors || memcmp(a->face_colors + 4 * f, b->face_colors + 4 * f, 4))) return 0;
    }
    return 1;
}

static void test_round_trips(void)
{
    struct {
        const char *name;
        fct_format fmt;
        int binary, be, colors;
    } v[] = {{"rt.off", FCT_FMT_OFF, 0, 0, 1}, {"rt.obj", FCT_FMT_OBJ, 0, 0, 0},
             {"rt.ply", FCT_FMT_PLY, 0, 0, 1}, {"rt_le.ply", FCT_FMT_PLY, 1, 0, 1},
             {"rt_be.ply", FCT_FMT_PLY, 1, 1, 1}};
    fct_mesh *gen[3] = {awkward_mesh(1), NULL, NULL};
    fct_gen_sphere(&gen[1], 1.3, 9, 17);
    fct_gen_box(&gen[2], 1, 2, 3, 4);
    fct_mesh_shuffle(gen[2], 5);
    char path[4096];
    for (int g = 0; g < 3; g++) {
        CHECK(gen[g] != NULL);
        if (!gen[g]) continue;
        for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
            fct_write_opts o = {v[i].fmt, v[i].binary, v[i].be, 1};
            fct_t_tmp_path(path, sizeof path, v[i].name);
            int rc = fct_mesh_write(path, gen[g], &o);
            CHECK_MSG(rc == 0, "%s: %s", v[i].name, fct_last_error());
            fct_mesh *r = NULL;
            rc = fct_mesh_read(&r, path, FCT_FMT_AUTO);
            CHECK_MSG(rc == 0, "%s: %s", v[i].name, fct_last_error());
            CHECK_MSG(same_mesh(gen[g], r, v[i].colors && gen[g]->face_colors), "mesh %d via %s", g, v[i].name);
            if (r) CHECK_EQ_INT(r->n_triangles, gen[g]->n_triangles);
            fct_mesh_free(r);
            unlink(path);
        }
        /* STL keeps the triangles (welded) and float positions */
        fct_write_opts o = {FCT_FMT_STL, 1, 0, 0};
        fct_t_tmp_path(path, sizeof path, "rt.stl");
        fct_mesh *r = NULL;
        if (g == 0) { /* 1.8e308 does not fit a float: refused, nothing left behind */
            CHECK_EQ_INT(fct_mesh_write(path, gen[g], &o), FCT_ERR_INVALID);
            CHECK(access(path, F_OK) != 0);
        } else {
            CHECK_EQ_INT(fct_mesh_write(path, gen[g], &o), 0);
            CHECK_EQ_INT(fct_mesh_read(&r, path, FCT_FMT_AUTO), 0);
            if (r) CHECK_EQ_INT(r->n_vertices, gen[g]->n_vertices);
            if (r) CHECK_EQ_INT(r->n_triangles, gen[g]->n_triangles);
            fct_mesh_free(r);
            r = NULL;
            unlink(path);
        }
        o.binary = 0; /* ASCII STL writes doubles: exact */
        CHECK_EQ_INT(fct_mesh_write(path, gen[g], &o), 0);
        CHECK_EQ_INT(fct_mesh_read(&r, path, FCT_FMT_AUTO), 0);
        if (g > 0 && r)
            for (uint32_t t = 0; t < r->n_triangles * 3; t++)
                if (memcmp(r->positions + 3 * r->triangles[t], gen[g]->positions + 3 * gen[g]->triangles[t], 24)) {
                    CHECK_MSG(0, "ascii stl position differs at %u", t);
                    break;
                }
        fct_mesh_free(r);
        unlink(path);
    }
    /* no colours requested: none written */
    fct_write_opts o = {FCT_FMT_OFF, 0, 0, 0};
    fct_t_tmp_path(path, sizeof path, "nocol.off");
    CHECK_EQ_INT(fct_mesh_write(path, gen[0], &o), 0);
    fct_mesh *r = NULL;
    CHECK_EQ_INT(fct_mesh_read(&r, path, FCT_FMT_AUTO), 0);
    CHECK(r && !r->face_colors);
    fct_mesh_free(r);
    unlink(path);
    for (int g = 0; g < 3; g++) fct_mesh_free(gen[g]);
}

/* ---- truncation of every format at every byte ----------------------------- */

static void test_truncated_everywhere(void)
{
    fct_mesh *m = awkward_mesh(1), *box = NULL;
    fct_gen_box(&box, 1, 1, 1, 1); /* binary STL cannot hold the awkward doubles */
    char path[4096];
    const char *names[] = {"tr.off", "tr.obj", "tr.ply", "tr_b.ply", "tr_be.ply", "tr.stl", "tr_b.stl"};
    int bin[] = {0, 0, 0, 1, 1, 0, 1}, be[] = {0, 0, 0, 0, 1, 0, 0};
    for (int i = 0; i < 7; i++) {
        fct_write_opts o = {FCT_FMT_AUTO, bin[i], be[i], 1};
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

FCT_TESTS(TEST(test_parse_double_exact), TEST(test_format_double), TEST(test_off_variants), TEST(test_off_polygons_colors),
          TEST(test_off_errors), TEST(test_ply_binary), TEST(test_ply_ascii), TEST(test_ply_errors),
          TEST(test_coordinate_range), TEST(test_stl_float_range), TEST(test_api_contracts),
          TEST(test_obj), TEST(test_stl), TEST(test_round_trips), TEST(test_truncated_everywhere),
          TEST(test_files_and_garbage), TEST(test_big_garbage_file), TEST(test_format_names))
