/* XXH64 (util/hash.c) against the reference vectors. */
#include "facet_util.h"
#include "fct_test.h"

static void test_hash(void)
{
    CHECK(fct_hash64("", 0) == 0xEF46DB3751D8E999ull);
    const char *s = "Nobody inspects the spammish repetition";
    CHECK(fct_hash64(s, strlen(s)) == 0xFBCEA83C8A378BF1ull);
    /* Every tail length path differs from its neighbours. */
    char buf[100];
    for (int i = 0; i < 100; i++) buf[i] = (char)i;
    for (int n = 1; n < 100; n++)
        CHECK(fct_hash64(buf, (size_t)n) != fct_hash64(buf, (size_t)n - 1));
}

FCT_TESTS(TEST(test_hash))
