/* io_test_util.h - what the reader and writer tests share (tests/ only):
 * reading from text, and expecting a read to fail with a message. */
#ifndef IO_TEST_UTIL_H
#define IO_TEST_UTIL_H

#include "engine_internal.h"
#include "fct_test.h"

#include <sys/stat.h>
#include <unistd.h>

static inline fct_mesh *rd(const char *text, const char *name)
{
    fct_mesh *m = NULL;
    int rc = fct_mesh_read_memory(&m, text, strlen(text), FCT_FMT_AUTO, name);
    if (rc) fprintf(stderr, "  (%s: %s)\n", name, fct_last_error());
    return m;
}

/* Expect failure with status st (0 = any) and a message containing `want`. */
static inline void rd_fail(const void *data, size_t size, const char *name, int st,
                           const char *want)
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

/* ---- PLY ------------------------------------------------------------------- */

typedef struct buf {
    unsigned char d[4096];
    size_t n;
} buf;

static inline void put(buf *b, const void *p, size_t n, int be)
{
    for (size_t i = 0; i < n; i++) b->d[b->n + i] = ((const unsigned char *)p)[be ? n - 1 - i : i];
    b->n += n;
}

static inline void puts_b(buf *b, const char *s) { put(b, s, strlen(s), 0); }

/* ---- round trips ------------------------------------------------------------ */

/* A polygon mesh with awkward doubles: subnormals, huge, -0, many digits. */
static inline fct_mesh *awkward_mesh(int colors)
{
    /* 1e100 is FCT_COORD_MAX, the largest coordinate a reader accepts
     * (DBL_MAX's digits are checked in test_format_double). */
    static const double special[] = {5e-324,
                                     -0.0,
                                     1e100,
                                     0.1,
                                     1.0 / 3,
                                     -2.5e-300,
                                     123456789.123456789,
                                     1e22,
                                     1e23,
                                     2.2250738585072014e-308};
    enum { NV = 40 };
    double pos[3 * NV];
    uint64_t s = 99;
    for (int i = 0; i < 3 * NV; i++)
        pos[i] = i < 10 ? special[i]
                        : (fct_rand_unit(&s) - 0.5) * pow(10, (int)(fct_rand_next(&s) % 30) - 15);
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

#endif
