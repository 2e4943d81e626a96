/* The retrieval measures on small matrices whose answers are worked out by
 * hand in the comments, and the psbTable matrix / .cla writers. */
#include "facet_descriptor.h"
#include "fct_test.h"

/*
 * Four models, classes {0,0,1,1}, symmetric distances
 *   d01=1 d02=2 d03=3 d12=0.5 d13=4 d23=5.   Every class has rel = 1 other.
 * q0: 1,2,3 -> hits 1 0 0: NN 1, FT 1, ST 1, E(P=1/3,R=1)=0.5, DCG 1, AP 1
 * q1: 2,0,3 -> hits 0 1 0: NN 0, FT 0, ST 1, E 0.5, DCG 1/log2(2)=1, AP 1/2
 * q2: 1,0,3 -> hits 0 0 1: NN 0, FT 0, ST 0, E 0.5, DCG 1/log2(3), AP 1/3
 * q3: 0,1,2 -> hits 0 0 1: same as q2
 * micro: NN .25 FT .25 ST .5 E .5 DCG (2+2/log2(3))/4 mAP (1+1/2+2/3)/4
 */
static void test_four_models(void)
{
    const float d[16] = {0, 1, 2, 3, 1, 0, 0.5f, 4, 2, 0.5f, 0, 5, 3, 4, 5, 0};
    const uint32_t lab[4] = {0, 0, 1, 1};
    fct_eval *r = NULL;
    CHECK_EQ_INT(fct_eval_new(&r, d, lab, 4, 2), 0);
    if (!r) return;
    double l3 = 1 / log2(3.0);
    CHECK_NEAR(r->micro.nn, 0.25, 1e-12);
    CHECK_NEAR(r->micro.ft, 0.25, 1e-12);
    CHECK_NEAR(r->micro.st, 0.5, 1e-12);
    CHECK_NEAR(r->micro.em, 0.5, 1e-12);
    CHECK_NEAR(r->micro.dcg, (2 + 2 * l3) / 4, 1e-12);
    CHECK_NEAR(r->micro.map, (1 + 0.5 + 2.0 / 3) / 4, 1e-12);
    /* class 0 = mean of q0,q1; class 1 = mean of q2,q3 */
    CHECK_NEAR(r->per_class[0].nn, 0.5, 1e-12);
    CHECK_NEAR(r->per_class[0].st, 1, 1e-12);
    CHECK_NEAR(r->per_class[0].map, 0.75, 1e-12);
    CHECK_NEAR(r->per_class[1].dcg, l3, 1e-12);
    CHECK_NEAR(r->per_class[1].map, 1.0 / 3, 1e-12);
    CHECK_NEAR(r->macro.dcg, r->micro.dcg, 1e-12);
    CHECK_EQ_INT(r->class_size[0], 2);
    CHECK_EQ_INT(r->nearest[0], 1);
    CHECK_EQ_INT(r->nearest[1], 2);
    CHECK_EQ_INT(r->nearest[3], 0);
    fct_eval_free(r);
}

/*
 * Five models, classes {0,1,0,0,2}: models 1 and 4 are alone in their class
 * and are not queries; class 0 has rel = 2.  Rows (x = ignored diagonal):
 * q0: [x 1 1 1 .5]  -> 4, then the ties 1,2,3 by index: hits 0 0 1 1
 *     NN 0, FT (top 2) 0, ST (top 4) 1, E: P=2/4 R=1 -> 2/3,
 *     DCG (1/log2 3 + 1/log2 4) / (1 + 1/log2 2), AP (1/3 + 2/4)/2
 * q2: [0 3 x 2 3]   -> 0,3,1,4: hits 1 1 0 0: NN 1 FT 1 ST 1 E 2/3 DCG 1 AP 1
 * q3: [NaN .1 .2 x .3] (NaN ranks last) -> 1,2,4,0: hits 0 1 0 1
 *     NN 0, FT 1/2, ST 1, E 2/3, DCG (1 + 1/2)/2, AP (1/2 + 2/4)/2
 */
static void test_ties_singletons_nan(void)
{
    const float x = 0;
    const float d[25] = {x, 1, 1,   1,    0.5f, 5, x,    4, 3, 2, 0, 3, x,
                         2, 3, NAN, 0.1f, 0.2f, x, 0.3f, 1, 1, 1, 1, x};
    const uint32_t lab[5] = {0, 1, 0, 0, 2};
    fct_eval *r = NULL;
    CHECK_EQ_INT(fct_eval_new(&r, d, lab, 5, 3), 0);
    if (!r) return;
    double dcg0 = (1 / log2(3.0) + 0.5) / 2;
    CHECK_NEAR(r->micro.nn, 1.0 / 3, 1e-12);
    CHECK_NEAR(r->micro.ft, 0.5, 1e-12);
    CHECK_NEAR(r->micro.st, 1, 1e-12);
    CHECK_NEAR(r->micro.em, 2.0 / 3, 1e-12);
    CHECK_NEAR(r->micro.dcg, (dcg0 + 1 + 0.75) / 3, 1e-12);
    CHECK_NEAR(r->micro.map, ((1.0 / 3 + 0.5) / 2 + 1 + 0.5) / 3, 1e-12);
    CHECK_NEAR(r->macro.map, r->micro.map, 1e-12); /* only class 0 counts */
    CHECK_NEAR(r->macro.nn, r->per_class[0].nn, 1e-12);
    CHECK_NEAR(r->macro.dcg, r->per_class[0].dcg, 1e-12);
    /* Classes 1 and 2 were never queried: not scored (NaN), not scored 0. */
    for (int c = 1; c <= 2; c++) {
        const fct_eval_scores *s = &r->per_class[c];
        CHECK(isnan(s->nn) && isnan(s->ft) && isnan(s->st) && isnan(s->em) && isnan(s->dcg) &&
              isnan(s->map));
    }
    CHECK(!isnan(r->per_class[0].nn));
    CHECK_EQ_INT(r->class_size[1], 1);
    CHECK_EQ_INT(r->nearest[0], 4);
    CHECK_EQ_INT(r->nearest[1], 4);
    CHECK_EQ_INT(r->nearest[3], 1);
    CHECK_EQ_INT(r->nearest[4], 0);
    fct_eval_free(r);
}

/* E-measure caps at the top 32: 40 models of one class, all hits.
 * rel = 39: P = 32/32, R = 32/39 -> E = 2/(1 + 39/32) = 64/71. */
static void test_emeasure_top32(void)
{
    enum { N = 40 };
    static float d[N * N];
    uint32_t lab[N];
    for (int i = 0; i < N; i++) {
        lab[i] = 0;
        for (int j = 0; j < N; j++) d[i * N + j] = (float)abs(i - j);
    }
    fct_eval *r = NULL;
    CHECK_EQ_INT(fct_eval_new(&r, d, lab, N, 1), 0);
    if (!r) return;
    CHECK_NEAR(r->micro.em, 64.0 / 71, 1e-12);
    CHECK_NEAR(r->micro.nn, 1, 1e-12);
    CHECK_NEAR(r->micro.dcg, 1, 1e-12);
    CHECK_NEAR(r->micro.map, 1, 1e-12);
    fct_eval_free(r);
}

/* Fewer than 33 models: the first 32 retrieved are the n - 1 others, and P
 * divides by them (psbTable's kPosition = min(numModels - 1, 32)), not by 32.
 * Ten models in two classes of five on a line, perfect rankings: rel = 4,
 * hits in the top 9 = 4, P = 4/9, R = 1 -> E = 2/(9/4 + 1) = 8/13 (with a
 * fixed 32: P = 4/32, E = 2/9).  At n = 33 the two agree: one class, P = R = 1. */
static void test_emeasure_small_db(void)
{
    enum { N = 10, M = 33 };
    float d[N * N];
    uint32_t lab[N];
    for (int i = 0; i < N; i++) {
        lab[i] = i < 5 ? 0 : 1;
        for (int j = 0; j < N; j++) d[i * N + j] = (float)abs(i - j) + ((i < 5) != (j < 5)) * 100;
    }
    fct_eval *r = NULL;
    CHECK_EQ_INT(fct_eval_new(&r, d, lab, N, 2), 0);
    if (!r) return;
    CHECK_NEAR(r->micro.em, 8.0 / 13, 1e-12);
    CHECK_NEAR(r->micro.ft, 1, 1e-12);
    fct_eval_free(r);
    static float d33[M * M];
    uint32_t lab33[M];
    for (int i = 0; i < M; i++) {
        lab33[i] = 0;
        for (int j = 0; j < M; j++) d33[i * M + j] = (float)abs(i - j);
    }
    CHECK_EQ_INT(fct_eval_new(&r, d33, lab33, M, 1), 0);
    if (!r) return;
    CHECK_NEAR(r->micro.em, 1, 1e-12);
    fct_eval_free(r);
}

static void test_bad_input(void)
{
    const float d[4] = {0, 1, 1, 0};
    const uint32_t lab[2] = {0, 1};
    const uint32_t bad[2] = {0, 5};
    fct_eval *r = NULL;
    CHECK(fct_eval_new(&r, d, bad, 2, 2) == FCT_ERR_INVALID);
    CHECK(r == NULL);
    CHECK(fct_eval_new(&r, d, lab, 2, 2) == FCT_ERR_INVALID); /* no class of two */
    CHECK_STR_CONTAINS(fct_last_error(), "two");
    /* No path is refused, not passed to fopen (it printed '(null)'). */
    CHECK_EQ_INT(fct_eval_write_matrix(NULL, d, 2), FCT_ERR_INVALID);
    CHECK_EQ_INT(fct_eval_write_cla(NULL, lab, 2, 2, NULL, NULL), FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "no path");
    fct_eval_free(NULL);
}

/* The whole of a small text file, NUL-terminated ("" when unreadable). */
static void read_text(const char *path, char *text, size_t cap)
{
    FILE *fp = fopen(path, "r");
    size_t got = fp ? fread(text, 1, cap - 1, fp) : 0;
    if (fp) fclose(fp);
    text[got] = '\0';
}

static void test_writers(void)
{
    char path[4096], cla[4096];
    fct_t_tmp_path(path, sizeof path, "desc_eval_matrix.bin");
    fct_t_tmp_path(cla, sizeof cla, "desc_eval.cla");
    const float d[9] = {0, 1.5f, 2, 1.5f, 0, 3, 2, 3, 0};
    CHECK_EQ_INT(fct_eval_write_matrix(path, d, 3), 0);
    FILE *fp = fopen(path, "rb");
    float back[10];
    size_t got = fp ? fread(back, sizeof(float), 10, fp) : 0;
    if (fp) fclose(fp);
    CHECK_EQ_INT(got, 9);
    CHECK(got == 9 && !memcmp(back, d, sizeof d));

    const uint32_t lab[3] = {1, 0, 1}, ids[3] = {7, 8, 9};
    const char *names[2] = {"flat thing", "Cup"};
    CHECK_EQ_INT(fct_eval_write_cla(cla, lab, 3, 2, names, ids), 0);
    char text[256];
    read_text(cla, text, sizeof text);
    CHECK_STR_CONTAINS(text, "PSB 1\n2 3\n\nflat_thing 0 1\n8\n\nCup 0 2\n7\n9\n");
    /* An empty name is written as class<c>, as a NULL one is, never a line
     * " 0 1" with no name.  Every blank becomes '_'. */
    const uint32_t lab4[4] = {0, 1, 2, 3};
    const char *odd[4] = {"", NULL, "a\rb\vc\fd", " "};
    CHECK_EQ_INT(fct_eval_write_cla(cla, lab4, 4, 4, odd, NULL), 0);
    read_text(cla, text, sizeof text);
    CHECK_MSG(!strcmp(text, "PSB 1\n4 4\n\nclass0 0 1\n0\n\nclass1 0 1\n1\n\n"
                            "a_b_c_d 0 1\n2\n\n_ 0 1\n3\n"),
              "got '%s'", text);
    /* Names that would read back alike stay apart: blanks made '_', an
     * unnamed class next to one named like its fallback, plain repeats, and
     * a suffix that a later class already holds. */
    const uint32_t lab6[6] = {0, 1, 2, 3, 4, 5};
    const char *clash[6] = {"a b", "a_b", NULL, "class2", "a_b_1", "class2"};
    CHECK_EQ_INT(fct_eval_write_cla(cla, lab6, 6, 6, clash, NULL), 0);
    read_text(cla, text, sizeof text);
    CHECK_MSG(!strcmp(text, "PSB 1\n6 6\n\na_b 0 1\n0\n\na_b_1_1 0 1\n1\n\nclass2 0 1\n2\n\n"
                            "class2_3 0 1\n3\n\na_b_1 0 1\n4\n\nclass2_5 0 1\n5\n"),
              "got '%s'", text);
    CHECK(fct_eval_write_matrix("/nonexistent/dir/x.bin", d, 3) == FCT_ERR_IO);
    CHECK_STR_CONTAINS(fct_last_error(), "/nonexistent/dir/x.bin");
}

FCT_TESTS(TEST(test_four_models), TEST(test_ties_singletons_nan), TEST(test_emeasure_top32),
          TEST(test_emeasure_small_db), TEST(test_bad_input), TEST(test_writers))
