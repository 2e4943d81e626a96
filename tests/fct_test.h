/* fct_test.h - facetdb's tiny test harness.
 *
 * A test file defines functions `static void test_x(void)` and a table:
 *
 *     FCT_TESTS(TEST(test_a), TEST(test_b))
 *
 * which expands to main().  Each CHECK counts a pass or a failure and keeps
 * going; a test may call FCT_SKIP("why") to be skipped.  The closing line is
 * "N passed, N failed" (", N skipped" when any), and the exit code is 0 when
 * nothing failed, 77 (CTest's skip) when everything was skipped.
 */
#ifndef FCT_TEST_H
#define FCT_TEST_H

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fct_t_pass, fct_t_fail, fct_t_skip, fct_t_cur_fail, fct_t_cur_skip;
static const char *fct_t_name;

#define CHECK(cond)                                                                                \
    do {                                                                                           \
        if (cond) {                                                                                \
            fct_t_pass++;                                                                          \
        } else {                                                                                   \
            fct_t_fail++;                                                                          \
            fct_t_cur_fail++;                                                                      \
            fprintf(stderr, "%s:%d: %s: check failed: %s\n", __FILE__, __LINE__, fct_t_name,       \
                    #cond);                                                                        \
        }                                                                                          \
    } while (0)

#define CHECK_MSG(cond, ...)                                                                       \
    do {                                                                                           \
        if (cond) {                                                                                \
            fct_t_pass++;                                                                          \
        } else {                                                                                   \
            fct_t_fail++;                                                                          \
            fct_t_cur_fail++;                                                                      \
            fprintf(stderr, "%s:%d: %s: check failed: %s: ", __FILE__, __LINE__, fct_t_name,       \
                    #cond);                                                                        \
            fprintf(stderr, __VA_ARGS__);                                                          \
            fputc('\n', stderr);                                                                   \
        }                                                                                          \
    } while (0)

#define CHECK_EQ_INT(a, b)                                                                         \
    do {                                                                                           \
        long long fct_a_ = (long long)(a), fct_b_ = (long long)(b);                                \
        CHECK_MSG(fct_a_ == fct_b_, "%lld != %lld", fct_a_, fct_b_);                               \
    } while (0)

#define CHECK_NEAR(a, b, tol)                                                                      \
    do {                                                                                           \
        double fct_a_ = (double)(a), fct_b_ = (double)(b);                                         \
        CHECK_MSG(fabs(fct_a_ - fct_b_) <= (tol), "%.17g vs %.17g (tol %g)", fct_a_, fct_b_,       \
                  (double)(tol));                                                                  \
    } while (0)

#define CHECK_STR_CONTAINS(hay, needle)                                                            \
    do {                                                                                           \
        const char *fct_h_ = (hay), *fct_n_ = (needle);                                            \
        CHECK_MSG(fct_h_ &&strstr(fct_h_, fct_n_), "'%s' does not contain '%s'",                   \
                  fct_h_ ? fct_h_ : "(null)", fct_n_);                                             \
    } while (0)

/* Stop the current test and mark it skipped. */
#define FCT_SKIP(why)                                                                              \
    do {                                                                                           \
        fprintf(stderr, "%s: skipped: %s\n", fct_t_name, (why));                                   \
        fct_t_cur_skip = 1;                                                                        \
        return;                                                                                    \
    } while (0)

typedef struct fct_t_entry {
    const char *name;
    void (*fn)(void);
} fct_t_entry;

#define TEST(fn)                                                                                   \
    {                                                                                              \
#fn, fn                                                                                    \
    }

/* Whether a data file can be used: 1 when it can be read; 0 when it does not
 * exist (data not installed: the caller skips).  A file that exists but
 * cannot be read gives 0 too, and a failed check: a broken install must
 * fail, not pass as skipped. */
static inline int fct_t_data_file(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (fp) {
        fclose(fp);
        return 1;
    }
    int e = errno;
    CHECK_MSG(e == ENOENT, "data file '%s' is present but cannot be read: %s", path, strerror(e));
    return 0;
}

/* Path of the shared data folder when it exists (from FCT_SHARED_DATA, which
 * holds README.md), else NULL.  A folder that exists but cannot be read is a
 * failed check (fct_t_data_file), and NULL. */
static inline const char *fct_t_shared_data(void)
{
    const char *d = getenv("FCT_SHARED_DATA");
    if (!d || !*d) return NULL;
    char probe[4096];
    snprintf(probe, sizeof probe, "%s/README.md", d);
    return fct_t_data_file(probe) ? d : NULL;
}

/* A scratch path under the test build's tmp folder: "<tmp>/<name>". */
static inline const char *fct_t_tmp_path(char *buf, size_t cap, const char *name)
{
    const char *d = getenv("FCT_TEST_TMP");
    if (!d || !*d) d = "/tmp";
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", d);
    if (system(cmd) != 0) { /* fall through: fopen will report */
    }
    snprintf(buf, cap, "%s/%s", d, name);
    return buf;
}

#define FCT_TESTS(...)                                                                             \
    int main(int argc, char **argv)                                                                \
    {                                                                                              \
        static const fct_t_entry tests[] = {__VA_ARGS__};                                          \
        size_t n = sizeof tests / sizeof tests[0];                                                 \
        int ran = 0;                                                                               \
        for (size_t i = 0; i < n; i++) {                                                           \
            if (argc > 1 && !strstr(tests[i].name, argv[1])) continue;                             \
            fct_t_name = tests[i].name;                                                            \
            fct_t_cur_fail = fct_t_cur_skip = 0;                                                   \
            tests[i].fn();                                                                         \
            ran++;                                                                                 \
            if (fct_t_cur_skip) fct_t_skip++;                                                      \
            fprintf(stderr, "%-6s %s\n",                                                           \
                    fct_t_cur_fail   ? "FAIL"                                                      \
                    : fct_t_cur_skip ? "SKIP"                                                      \
                                     : "ok",                                                       \
                    tests[i].name);                                                                \
        }                                                                                          \
        if (fct_t_skip)                                                                            \
            printf("%d passed, %d failed, %d skipped\n", fct_t_pass, fct_t_fail, fct_t_skip);      \
        else printf("%d passed, %d failed\n", fct_t_pass, fct_t_fail);                             \
        if (fct_t_fail) return 1;                                                                  \
        if (ran > 0 && fct_t_skip == ran) return 77;                                               \
        return 0;                                                                                  \
    }

#endif
