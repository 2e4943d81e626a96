/* The writers (engine/io_write.c): exact round trips in every format,
 * binary STL's float range, and the contracts at the API's edges (files
 * replaced whole, left alone on failure). */
#include "engine_internal.h"
#include "fct_test.h"
#include "io_test_util.h"

#include <sys/stat.h>
#include <unistd.h>

/* Binary STL keeps floats: a mesh whose every coordinate is below their
 * normal range would be written as collapsed triangles, so it is refused;
 * a mesh of ordinary size with one tiny coordinate is written. */
static void test_stl_float_range(void)
{
    double pos[9] = {0, 0, 0, 1e-40, 0, 0, 0, 1e-40, 0};
    uint32_t tri[3] = {0, 1, 2};
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 3, pos, 1, NULL, tri, NULL), 0);
    fct_mesh_write_opts o;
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
    fct_mesh_write_opts o = {(fct_format)99, 0, 0, 1};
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
    CHECK_EQ_INT(fct_mesh_read_memory(&x, stl, sizeof stl, FCT_FMT_STL, "short.stl"),
                 FCT_ERR_LIMIT);
}

static int same_mesh(const fct_mesh *a, const fct_mesh *b, int colors)
{
    if (!a || !b || a->n_vertices != b->n_vertices || a->n_faces != b->n_faces) return 0;
    if (memcmp(a->positions, b->positions, 24 * (size_t)a->n_vertices)) return 0;
    for (uint32_t f = 0; f < a->n_faces; f++) {
        uint32_t n = fct_mesh_face_size(a, f);
        if (n != fct_mesh_face_size(b, f) ||
            memcmp(fct_mesh_face_verts(a, f), fct_mesh_face_verts(b, f), 4 * n))
            return 0;
        if (colors &&
            (!b->face_colors || memcmp(a->face_colors + 4 * f, b->face_colors + 4 * f, 4)))
            return 0;
    }
    return 1;
}

static void test_round_trips(void)
{
    struct {
        const char *name;
        fct_format fmt;
        int binary, be, colors;
    } v[] = {{"rt.off", FCT_FMT_OFF, 0, 0, 1},
             {"rt.obj", FCT_FMT_OBJ, 0, 0, 0},
             {"rt.ply", FCT_FMT_PLY, 0, 0, 1},
             {"rt_le.ply", FCT_FMT_PLY, 1, 0, 1},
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
            fct_mesh_write_opts o = {v[i].fmt, v[i].binary, v[i].be, 1};
            fct_t_tmp_path(path, sizeof path, v[i].name);
            int rc = fct_mesh_write(path, gen[g], &o);
            CHECK_MSG(rc == 0, "%s: %s", v[i].name, fct_last_error());
            fct_mesh *r = NULL;
            rc = fct_mesh_read(&r, path, FCT_FMT_AUTO);
            CHECK_MSG(rc == 0, "%s: %s", v[i].name, fct_last_error());
            CHECK_MSG(same_mesh(gen[g], r, v[i].colors && gen[g]->face_colors), "mesh %d via %s", g,
                      v[i].name);
            if (r) CHECK_EQ_INT(r->n_triangles, gen[g]->n_triangles);
            fct_mesh_free(r);
            unlink(path);
        }
        /* STL keeps the triangles (welded) and float positions */
        fct_mesh_write_opts o = {FCT_FMT_STL, 1, 0, 0};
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
                if (memcmp(r->positions + 3 * r->triangles[t],
                           gen[g]->positions + 3 * gen[g]->triangles[t], 24)) {
                    CHECK_MSG(0, "ascii stl position differs at %u", t);
                    break;
                }
        fct_mesh_free(r);
        unlink(path);
    }
    /* no colours requested: none written */
    fct_mesh_write_opts o = {FCT_FMT_OFF, 0, 0, 0};
    fct_t_tmp_path(path, sizeof path, "nocol.off");
    CHECK_EQ_INT(fct_mesh_write(path, gen[0], &o), 0);
    fct_mesh *r = NULL;
    CHECK_EQ_INT(fct_mesh_read(&r, path, FCT_FMT_AUTO), 0);
    CHECK(r && !r->face_colors);
    fct_mesh_free(r);
    unlink(path);
    for (int g = 0; g < 3; g++) fct_mesh_free(gen[g]);
}

FCT_TESTS(TEST(test_stl_float_range), TEST(test_api_contracts), TEST(test_round_trips))
