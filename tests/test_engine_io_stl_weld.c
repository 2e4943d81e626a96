/* Binary STL welding (engine/io_stl.c): vertices are merged by exact
 * float position (-0.0 == +0.0) and numbered in order of first occurrence.
 * Checked against a reference that welds by sorting the corners, on
 * random soups with many repeats, on a soup of all-distinct points that
 * makes the table grow several times, and for NaN / Inf refused at the
 * right offset wherever they sit (first, last, inside the look-ahead). */
#include "engine_internal.h"
#include "fct_test.h"

typedef struct stl_buf {
    unsigned char *d;
    size_t n;
} stl_buf;

static stl_buf make_stl(const float *corners, uint32_t n_tri)
{
    stl_buf b;
    b.n = 84 + 50 * (size_t)n_tri;
    b.d = calloc(b.n, 1);
    memcpy(b.d, "binary weld test", 16);
    memcpy(b.d + 80, &n_tri, 4); /* little-endian machine: the tests run on x86-64 */
    for (uint32_t t = 0; t < n_tri; t++)
        memcpy(b.d + 84 + 50 * (size_t)t + 12, corners + 9 * (size_t)t, 36);
    return b;
}

typedef struct ref_key {
    float p[3];
    uint32_t corner;
} ref_key;

static int cmp_key(const void *x, const void *y)
{
    const ref_key *a = x, *b = y;
    for (int k = 0; k < 3; k++)
        if (a->p[k] != b->p[k]) return a->p[k] < b->p[k] ? -1 : 1;
    return a->corner < b->corner ? -1 : a->corner > b->corner;
}

/* Weld by sorting: corners of equal position (== compares -0 equal to +0)
 * get the vertex of their earliest corner; vertices numbered by first use. */
static void reference_weld(const float *c, uint32_t n_corner, uint32_t *idx, uint32_t *nv)
{
    ref_key *k = malloc(sizeof *k * n_corner);
    uint32_t *first = malloc(sizeof *first * n_corner), *num = malloc(sizeof *num * n_corner);
    for (uint32_t i = 0; i < n_corner; i++) {
        memcpy(k[i].p, c + 3 * (size_t)i, 12);
        k[i].corner = i;
    }
    qsort(k, n_corner, sizeof *k, cmp_key);
    for (uint32_t i = 0; i < n_corner; i++) {
        int same = i > 0 && k[i].p[0] == k[i - 1].p[0] && k[i].p[1] == k[i - 1].p[1] &&
                   k[i].p[2] == k[i - 1].p[2];
        first[k[i].corner] = same ? first[k[i - 1].corner] : k[i].corner;
    }
    uint32_t n = 0;
    for (uint32_t i = 0; i < n_corner; i++) num[i] = UINT32_MAX;
    for (uint32_t i = 0; i < n_corner; i++) {
        uint32_t f = first[i];
        if (num[f] == UINT32_MAX) num[f] = n++;
        idx[i] = num[f];
    }
    *nv = n;
    free(k);
    free(first);
    free(num);
}

static void check_weld(const float *c, uint32_t n_tri, const char *what)
{
    stl_buf b = make_stl(c, n_tri);
    fct_mesh *m = NULL;
    int rc = fct_mesh_read_memory(&m, b.d, b.n, FCT_FMT_STL, "w.stl");
    CHECK_MSG(rc == 0, "%s: %s", what, fct_last_error());
    uint32_t *want = malloc(sizeof *want * 3 * (size_t)n_tri), nv = 0;
    reference_weld(c, 3 * n_tri, want, &nv);
    if (m) {
        CHECK_MSG(m->n_vertices == nv, "%s: %u vertices, want %u", what, m->n_vertices, nv);
        CHECK_MSG(m->n_triangles == n_tri, "%s: %u triangles", what, m->n_triangles);
        int bad_idx = 0, bad_pos = 0;
        for (uint32_t i = 0; i < 3 * n_tri && m->n_vertices == nv && m->n_triangles == n_tri; i++) {
            uint32_t v = m->triangles[i];
            bad_idx += v != want[i];
            for (int k = 0; k < 3; k++) {
                double p = m->positions[3 * (size_t)v + k];
                bad_pos += p != (double)c[3 * (size_t)i + k] ||
                           (p == 0 && signbit(p)); /* -0.0 stored as +0.0 */
            }
        }
        CHECK_MSG(bad_idx == 0, "%s: %d corners numbered unlike first occurrence", what, bad_idx);
        CHECK_MSG(bad_pos == 0, "%s: %d coordinates differ", what, bad_pos);
    }
    fct_mesh_free(m);
    free(want);
    free(b.d);
}

static void test_random_soups(void)
{
    uint64_t s = 99;
    int sizes[] = {1, 7, 300, 20000};
    for (int r = 0; r < 4; r++) {
        uint32_t n = (uint32_t)sizes[r];
        float *c = malloc(sizeof *c * 9 * n);
        /* few distinct coordinates: many repeats; zeros of both signs */
        for (uint32_t i = 0; i < 9 * n; i++) {
            int v = (int)(fct_rand_next(&s) % 7) - 3;
            c[i] = v == 0 ? (fct_rand_next(&s) & 1 ? -0.0f : 0.0f) : (float)v * 0.25f;
            /* corner j of a triangle has z = +-j: no triangle is degenerate
             * (those are dropped after welding) */
            if (i % 3 == 2 && (i / 3) % 3) c[i] = (float)((i / 3) % 3) * (v < 0 ? -1.0f : 1.0f);
        }
        char what[64];
        snprintf(what, sizeof what, "soup of %u triangles", n);
        check_weld(c, n, what);
        free(c);
    }
}

static void test_all_distinct_grows(void)
{
    /* 3 n distinct corners: the table (sized for ~n / 2 vertices) doubles
     * several times while the file is read */
    uint32_t n = 50000;
    float *c = malloc(sizeof *c * 9 * n);
    for (uint32_t i = 0; i < 3 * n; i++) {
        c[3 * i] = (float)(i % 1000), c[3 * i + 1] = (float)(i / 1000), c[3 * i + 2] = 0.5f;
    }
    check_weld(c, n, "all-distinct soup");
    /* and a closed grid surface written in random triangle order */
    uint64_t s = 3;
    uint32_t g = 120, nt = 2 * g * g;
    float *q = malloc(sizeof *q * 9 * nt);
    for (uint32_t y = 0, t = 0; y < g; y++)
        for (uint32_t x = 0; x < g; x++, t += 2) {
            float x0 = (float)x, x1 = (float)((x + 1) % g), y0 = (float)y,
                  y1 = (float)((y + 1) % g);
            float tri[18] = {x0, y0, 0, x1, y0, 0, x1, y1, 0, x0, y0, 0, x1, y1, 0, x0, y1, 0};
            memcpy(q + 9 * (size_t)t, tri, sizeof tri);
        }
    for (uint32_t t = nt - 1; t > 0; t--) {
        uint32_t u = (uint32_t)(fct_rand_next(&s) % (t + 1));
        float tmp[9];
        memcpy(tmp, q + 9 * (size_t)t, sizeof tmp);
        memcpy(q + 9 * (size_t)t, q + 9 * (size_t)u, sizeof tmp);
        memcpy(q + 9 * (size_t)u, tmp, sizeof tmp);
    }
    check_weld(q, nt, "shuffled torus grid");
    free(q);
    free(c);
}

static void test_not_finite_anywhere(void)
{
    uint32_t n = 40;
    float *c = malloc(sizeof *c * 9 * n);
    for (uint32_t i = 0; i < 9 * n; i++) c[i] = (float)(i % 5);
    uint32_t where[] = {0, 1, 8, 9, 17, 39};
    float bad[] = {NAN, INFINITY, -INFINITY};
    for (int w = 0; w < 6; w++)
        for (int k = 0; k < 3; k++) {
            uint32_t t = where[w], corner = (uint32_t)(w + k) % 3, axis = (uint32_t)k;
            float keep = c[9 * t + 3 * corner + axis];
            c[9 * t + 3 * corner + axis] = bad[k];
            stl_buf b = make_stl(c, n);
            fct_mesh *m = NULL;
            int rc = fct_mesh_read_memory(&m, b.d, b.n, FCT_FMT_STL, "nf.stl");
            char want[64];
            snprintf(want, sizeof want,
                     "offset %zu: triangle %u:", 84 + 50 * (size_t)t + 12 + 12 * (size_t)corner, t);
            CHECK_MSG(rc == FCT_ERR_PARSE && m == NULL, "triangle %u corner %u: rc %d", t, corner,
                      rc);
            CHECK_STR_CONTAINS(fct_last_error(), want);
            fct_mesh_free(m);
            free(b.d);
            c[9 * t + 3 * corner + axis] = keep;
        }
    free(c);
}

FCT_TESTS(TEST(test_random_soups), TEST(test_all_distinct_grows), TEST(test_not_finite_anywhere))
