/* The engine's big-array allocator (engine/mesh.c): contents survive growth,
 * zeroed arrays are zero, and a process that keeps freed memory in its heap
 * (as facetdb does) can polygonize a large mesh again and again without its
 * resident set growing: with 2 MiB-aligned blocks glibc could not reuse a
 * freed block for the next one of the same size, and the heap grew with
 * every half-edge build and polygonization. */
#include "../engine/engine_internal.h"
#include "fct_test.h"

#include <malloc.h>

static void test_big_arrays_keep_contents(void)
{
    size_t n = (1u << 20) / sizeof(uint32_t); /* 1 MiB: a small block */
    uint32_t *a = fct_malloc_array(n, sizeof *a);
    CHECK(a != NULL);
    if (!a) return;
    for (size_t i = 0; i < n; i++) a[i] = (uint32_t)(i * 2654435761u);
    /* 3 MiB, then 9 MiB: each a big block, filled from the old one. */
    for (size_t grow = 3; grow <= 9; grow *= 3) {
        uint32_t *b = fct_realloc_array(a, grow * n, sizeof *a);
        CHECK(b != NULL);
        if (!b) {
            free(a);
            return;
        }
        a = b;
        size_t bad = 0;
        for (size_t i = 0; i < n; i++) bad += a[i] != (uint32_t)(i * 2654435761u);
        CHECK_EQ_INT(bad, 0);
        for (size_t i = n; i < grow * n; i++) a[i] = 7u; /* the new part is writable */
    }
    free(a);
    size_t nz = (5u << 20) / sizeof(double);
    double *z = fct_calloc_array(nz, sizeof *z);
    CHECK(z != NULL);
    if (!z) return;
    size_t nonzero = 0;
    for (size_t i = 0; i < nz; i++) nonzero += z[i] != 0.0;
    CHECK_EQ_INT(nonzero, 0);
    free(z);
}

static long rss_kb(void)
{
    FILE *fp = fopen("/proc/self/status", "r");
    char line[256];
    long kb = -1;
    while (fp && fgets(line, sizeof line, fp))
        if (!strncmp(line, "VmRSS:", 6)) kb = atol(line + 6);
    if (fp) fclose(fp);
    return kb;
}

static void test_repeated_polygonization_reuses_memory(void)
{
    if (getenv("FCT_SANITIZED")) FCT_SKIP("sanitizer and valgrind allocators quarantine freed memory");
    if (rss_kb() < 0) FCT_SKIP("no /proc/self/status");
    /* As cli/main.c: freed memory stays in the heap for the next model. */
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_sphere(&m, 1.0, 300, 600), 0); /* 359,400 triangles */
    if (!m) return;
    fct_poly_opts o;
    fct_poly_opts_default(&o);
    long after[6] = {0};
    uint32_t n_poly[6] = {0};
    for (int k = 0; k < 6; k++) {
        fct_halfedge *he = NULL;
        CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
        if (!he) break;
        fct_polygonization *p = NULL;
        CHECK_EQ_INT(fct_poly_new(&p, m, he, &o), 0);
        fct_mesh *out = NULL;
        if (p) CHECK_EQ_INT(fct_poly_to_mesh(&out, p, FCT_POLYMESH_TRIANGULATE, 0), 0);
        fct_poly_report r;
        if (p && fct_poly_report_get(&r, p) == 0) n_poly[k] = r.n_polygons;
        fct_mesh_free(out);
        fct_poly_free(p);
        fct_halfedge_free(he);
        after[k] = rss_kb();
    }
    for (int k = 1; k < 6; k++) CHECK_EQ_INT(n_poly[k], n_poly[0]);
    /* The first two rounds settle the heap; four more may not add to it
     * beyond a few MB of noise (aligned blocks would add several MB a
     * round on this mesh). */
    long grew = after[5] - after[1];
    CHECK_MSG(grew < 8 * 1024, "resident set grew by %ld kB over four repeated polygonizations "
                               "(after each: %ld %ld %ld %ld %ld %ld kB)",
              grew, after[0], after[1], after[2], after[3], after[4], after[5]);
    fct_mesh_free(m);
}

FCT_TESTS(TEST(test_big_arrays_keep_contents), TEST(test_repeated_polygonization_reuses_memory))
