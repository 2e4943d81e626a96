/* The big-array allocator (util/alloc.c): contents survive growth and
 * zeroed arrays are zero.  That its blocks are reused from polygonization
 * to polygonization is tested with the polygonization (test_engine_poly.c). */
#include "facet_util.h"
#include "fct_test.h"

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

FCT_TESTS(TEST(test_big_arrays_keep_contents))
