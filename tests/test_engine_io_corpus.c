/* The fuzz seed corpus (tests/fuzz/corpus/<target>/) as regression tests:
 * every file goes through the same checks as the libFuzzer targets.  Reader
 * corpora (off, ply, obj, stl): read or refuse cleanly; what reads survives a
 * binary PLY round trip exactly.  The poly corpus: the whole fuzz_poly path
 * (format sniffed; half-edges, check, orient, polygonize at eps 0.985 and
 * 0.905 with two option sets, report, both output meshes) with finite
 * results.
 * Seeds named like broken input (bad_, nan, huge, cut, ...) must be refused,
 * the others must read; crash-* and other fuzzer finds must only be handled
 * consistently. */
#include "fct_test.h"
#include "fuzz/fuzz_body.h"
#include "fuzz/fuzz_poly_body.h"

#include <dirent.h>

static int expect_refused(const char *name)
{
    static const char *const broken[] = {
        "bad_",     "nan",     "inf",   "huge",       "negative",    "truncated", "cut",
        "no_faces", "list255", "zero_", "binary.obj", "wrong_count", "garbage"};
    for (size_t i = 0; i < sizeof broken / sizeof broken[0]; i++)
        if (strstr(name, broken[i])) return 1;
    return 0;
}

static int is_seed(const char *name)
{
    static const char *const found[] = {"crash-", "leak-", "timeout-", "oom-", "slow-unit-"};
    for (size_t i = 0; i < sizeof found / sizeof found[0]; i++)
        if (!strncmp(name, found[i], strlen(found[i]))) return 0;
    return 1;
}

/* poly: the fuzz_poly path (fmt is then FCT_FMT_AUTO) instead of the reader checks */
static void run_dir(const char *sub, fct_format fmt, int poly)
{
    const char *src = getenv("FCT_SOURCE_DIR");
    if (!src) FCT_SKIP("FCT_SOURCE_DIR not set");
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/tests/fuzz/corpus/%s", src, sub);
    DIR *dp = opendir(dir);
    CHECK_MSG(dp != NULL, "no corpus at %s", dir);
    if (!dp) return;
    struct dirent *e;
    int n = 0;
    while ((e = readdir(dp))) {
        if (e->d_name[0] == '.') continue;
        char path[8300];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        FILE *fp = fopen(path, "rb");
        if (!fp) continue;
        fseek(fp, 0, SEEK_END);
        long len = ftell(fp);
        fseek(fp, 0, SEEK_SET);
        uint8_t *data = malloc(len > 0 ? (size_t)len : 1);
        size_t got = fread(data, 1, (size_t)(len > 0 ? len : 0), fp);
        fclose(fp);
        if (poly)
            CHECK_MSG(fct_fuzz_poly_one(data, got) == 0, "%s/%s: %s", sub, e->d_name,
                      fct_fuzz_poly_why);
        else CHECK_MSG(fct_fuzz_one(data, got, fmt) == 0, "%s/%s: inconsistent", sub, e->d_name);
        if (is_seed(e->d_name)) {
            fct_mesh *m = NULL;
            int rc = fct_mesh_read_memory(&m, data, got, fmt, e->d_name);
            if (expect_refused(e->d_name))
                CHECK_MSG(rc < 0, "%s/%s should be refused", sub, e->d_name);
            else CHECK_MSG(rc == 0, "%s/%s: %s", sub, e->d_name, fct_last_error());
            fct_mesh_free(m);
        }
        free(data);
        n++;
    }
    closedir(dp);
    CHECK_MSG(n >= 5, "%s: only %d corpus files", sub, n);
}

static void test_corpus_off(void) { run_dir("off", FCT_FMT_OFF, 0); }
static void test_corpus_ply(void) { run_dir("ply", FCT_FMT_PLY, 0); }
static void test_corpus_obj(void) { run_dir("obj", FCT_FMT_OBJ, 0); }
static void test_corpus_stl(void) { run_dir("stl", FCT_FMT_STL, 0); }
static void test_corpus_poly(void) { run_dir("poly", FCT_FMT_AUTO, 1); }

FCT_TESTS(TEST(test_corpus_off), TEST(test_corpus_ply), TEST(test_corpus_obj),
          TEST(test_corpus_stl), TEST(test_corpus_poly))
