/* Real meshes from ../shared/data (skipped when absent): the counts its
 * README lists, STL files welded into closed meshes, b9.ply's clear error. */
#include "engine_internal.h"
#include "fct_test.h"

#include <dirent.h>

static const struct {
    const char *file;
    uint32_t v, f;
} known[] = {{"cgal/cube.off", 8, 12},
             {"cgal/cube_quad.off", 8, 6},
             {"cgal/tetrahedron.off", 4, 4},
             {"cgal/icosahedron.off", 12, 20},
             {"cgal/torus_quad.off", 25, 25},
             {"cgal/cylinder.off", 1200, 2262},
             {"cgal/fandisk.off", 6475, 12946},
             {"cgal/camel.off", 9770, 19536},
             {"cgal/elephant.off", 2775, 5558},
             {"cgal/elephant-with-holes.off", 2798, 4463},
             {"cgal/mech-holes-shark.off", 5246, 10192},
             {"cgal/ChineseDragon-10kv.off", 10000, 19994},
             {"cgal/bunny00.off", 37706, 75408},
             {"paper/bunny-34834v-69664f.off", 34834, 69664}};

static void test_listed_counts(void)
{
    const char *d = fct_t_shared_data();
    if (!d) FCT_SKIP("no shared data");
    for (size_t i = 0; i < sizeof known / sizeof known[0]; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", d, known[i].file);
        fct_mesh *m = NULL;
        int rc = fct_mesh_read(&m, path, FCT_FMT_AUTO);
        CHECK_MSG(rc == 0, "%s: %s", known[i].file, fct_last_error());
        if (!m) continue;
        CHECK_MSG(m->n_vertices == known[i].v && m->n_faces == known[i].f, "%s: %u/%u, want %u/%u",
                  known[i].file, m->n_vertices, m->n_faces, known[i].v, known[i].f);
        CHECK(m->n_triangles >= m->n_faces);
        fct_mesh_free(m);
    }
}

/* Written as OFF and as big-endian binary PLY, the mesh reads back the same. */
static void round_trip(const fct_mesh *m, const char *name)
{
    const fct_mesh_write_opts opts[2] = {{FCT_FMT_OFF, 0, 0, 1}, {FCT_FMT_PLY, 1, 1, 1}};
    for (int k = 0; k < 2; k++) {
        char *buf = NULL;
        size_t len = 0;
        FILE *fp = open_memstream(&buf, &len);
        CHECK(fp != NULL);
        if (!fp) return;
        CHECK_EQ_INT(fct_mesh_write_file(fp, "mem", m, &opts[k]), 0);
        fclose(fp);
        fct_mesh *r = NULL;
        CHECK_MSG(fct_mesh_read_memory(&r, buf, len, opts[k].format, "mem") == 0, "%s: %s", name,
                  fct_last_error());
        int same = r && r->n_vertices == m->n_vertices && r->n_faces == m->n_faces &&
                   r->n_triangles == m->n_triangles &&
                   !memcmp(r->positions, m->positions, 24 * (size_t)m->n_vertices) &&
                   !memcmp(r->triangles, m->triangles, 12 * (size_t)m->n_triangles);
        CHECK_MSG(same, "%s: round trip %d differs", name, k);
        fct_mesh_free(r);
        free(buf);
    }
}

/* Every file in cgal/ and paper/ reads, except b9.ply which has no faces. */
static void test_every_file(void)
{
    const char *d = fct_t_shared_data();
    if (!d) FCT_SKIP("no shared data");
    const char *sub[] = {"cgal", "paper"};
    int n = 0;
    for (int s = 0; s < 2; s++) {
        char dir[4096];
        snprintf(dir, sizeof dir, "%s/%s", d, sub[s]);
        DIR *dp = opendir(dir);
        if (!dp) continue;
        struct dirent *e;
        while ((e = readdir(dp))) {
            if (e->d_name[0] == '.' || fct_format_from_path(e->d_name) == FCT_FMT_AUTO) continue;
            char path[8300];
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            fct_mesh *m = NULL;
            int rc = fct_mesh_read(&m, path, FCT_FMT_AUTO);
            if (!strcmp(e->d_name, "b9.ply")) {
                CHECK_EQ_INT(rc, FCT_ERR_EMPTY);
                CHECK_STR_CONTAINS(fct_last_error(), "b9.ply");
                CHECK_STR_CONTAINS(fct_last_error(), "22300 vertices but no faces");
            } else {
                CHECK_MSG(rc == 0 && m && m->n_triangles > 0, "%s: %s", e->d_name,
                          fct_last_error());
                if (m) round_trip(m, e->d_name);
            }
            fct_mesh_free(m);
            n++;
        }
        closedir(dp);
    }
    CHECK(n >= 20);
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

static int cmp_pos(const void *a, const void *b) { return memcmp(a, b, 24); }

static void test_stl_welded(void)
{
    const char *d = fct_t_shared_data();
    if (!d) FCT_SKIP("no shared data");
    const char *files[] = {"cgal/sphere.stl", "cgal/pig.stl"};
    for (int i = 0; i < 2; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", d, files[i]);
        fct_mesh *m = NULL;
        CHECK_MSG(fct_mesh_read(&m, path, FCT_FMT_AUTO) == 0, "%s", fct_last_error());
        if (!m) continue;
        CHECK_MSG(m->n_vertices * 4 < 3 * m->n_triangles, "%s: %u vertices for %u triangles",
                  files[i], m->n_vertices, m->n_triangles);
        /* no two vertices at the same position */
        double *p = malloc(24 * (size_t)m->n_vertices);
        memcpy(p, m->positions, 24 * (size_t)m->n_vertices);
        qsort(p, m->n_vertices, 24, cmp_pos);
        int dup = 0;
        for (uint32_t v = 1; v < m->n_vertices; v++) dup += !memcmp(p + 3 * (v - 1), p + 3 * v, 24);
        CHECK_EQ_INT(dup, 0);
        free(p);
        /* every undirected edge used by exactly two triangles */
        size_t ne = 3 * (size_t)m->n_triangles;
        uint64_t *e = malloc(8 * ne);
        for (size_t h = 0; h < ne; h++) {
            uint64_t a = m->triangles[h], b = m->triangles[h % 3 == 2 ? h - 2 : h + 1];
            e[h] = a < b ? a << 32 | b : b << 32 | a;
        }
        qsort(e, ne, 8, cmp_u64);
        size_t once = 0, more = 0, twice = 0;
        for (size_t h = 0; h < ne;) {
            size_t k = h;
            while (k < ne && e[k] == e[h]) k++;
            if (k - h == 1) once++;
            else if (k - h == 2) twice++;
            else more++;
            h = k;
        }
        /* sphere.stl is closed.  pig.stl is not: 1296 of its edges have one
         * triangle even after exact welding (its border vertices have no
         * other vertex within 0.3), so only check it is mostly paired. */
        if (i == 0)
            CHECK_MSG(once == 0 && more == 0, "%s: %zu border, %zu non-manifold edges", files[i],
                      once, more);
        else
            CHECK_MSG(more == 0 && once * 10 < twice,
                      "%s: %zu border, %zu non-manifold, %zu paired", files[i], once, more, twice);
        free(e);
        fct_mesh_free(m);
    }
}

FCT_TESTS(TEST(test_listed_counts), TEST(test_every_file), TEST(test_stl_welded))
