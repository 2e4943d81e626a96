/* Number parsing and formatting (util/num_parse.c, util/num_format.c):
 * exact parsing, and the shortest text that reads back to the same double. */
#include "facet_util.h"
#include "fct_test.h"

#include <float.h>
#include <math.h>

static void test_parse_double_exact(void)
{
    static const char *const cases[] = {
        "0", "-0", "1", "-1.5", "0.1", "3.14159", "1e10", "1E-10", "123456789012345678",
        "0.30000000000000004", "2.2250738585072014e-308", "4.9406564584124654e-324",
        "1.7976931348623157e308", "9007199254740993", "0.000001234", "-.5", "5.", "1e+22", "1e23",
        "8.98846567431158e307", "123.456e-7", "0.1000000000000000055511151231257827",
        "7.2057594037927933e16", "1e-400", "00001.2500", "1.0000000000000002",
        /* exact ties between two doubles: round half to even */
        "4503599627370496.5", "4503599627370497.5", "2251799813685248.25", "2251799813685248.75",
        "9007199254740991.5", "1125899906842624.125", "1125899906842624.375"};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double a = 0, b = strtod(cases[i], NULL);
        const char *s = cases[i], *e = s + strlen(s);
        CHECK_MSG(fct_parse_double(&a, s, e) == e, "%s not consumed", s);
        CHECK_MSG(memcmp(&a, &b, sizeof a) == 0, "%s: %.17g vs strtod %.17g", s, a, b);
    }
    /* random doubles printed at 17, 16 and 15 digits read back as strtod does */
    uint64_t st = 42;
    int bad = 0;
    int rounds = getenv("FCT_SANITIZED") ? 100000 : 400000;
    for (int i = 0; i < rounds; i++) {
        uint64_t bits = fct_rand_next(&st);
        double d;
        if (i % 2) {
            memcpy(&d, &bits, 8);
            if (!isfinite(d)) continue;
        } else {
            d = (fct_rand_unit(&st) - 0.5) * pow(10, (int)(fct_rand_next(&st) % 40) - 20);
        }
        char buf[64];
        if (i % 5 == 4) { /* a random decimal of 16-19 digits, exponent -22..0 */
            int nd = 16 + (int)(fct_rand_next(&st) % 4), n = 0;
            buf[n++] = (char)('1' + fct_rand_next(&st) % 9);
            for (int j = 1; j < nd; j++) buf[n++] = (char)('0' + fct_rand_next(&st) % 10);
            if (i % 10 == 9) buf[n - 1] = '5'; /* near ties */
            n += snprintf(buf + n, sizeof buf - (size_t)n, "e-%d", (int)(fct_rand_next(&st) % 23));
        } else {
            snprintf(buf, sizeof buf, "%.*g", 15 + i % 3, d);
        }
        double a, b = strtod(buf, NULL);
        const char *e = buf + strlen(buf);
        if (fct_parse_double(&a, buf, e) != e || memcmp(&a, &b, 8)) bad++;
    }
    CHECK_EQ_INT(bad, 0);
    double d;
    const char *s = "nan inf -Infinity";
    CHECK(fct_parse_double(&d, s, s + 3) == s + 3 && isnan(d));
    CHECK(fct_parse_double(&d, s + 4, s + 7) == s + 7 && isinf(d) && d > 0);
    CHECK(fct_parse_double(&d, s + 8, s + 17) == s + 17 && isinf(d) && d < 0);
    s = "abc";
    CHECK(fct_parse_double(&d, s, s + 3) == NULL);
    s = "-";
    CHECK(fct_parse_double(&d, s, s + 1) == NULL);
    s = "1e";
    CHECK(fct_parse_double(&d, s, s + 2) == s + 1 && d == 1);
    s = "12345"; /* bounded by end: only "12" */
    CHECK(fct_parse_double(&d, s, s + 2) == s + 2 && d == 12);
    uint64_t u;
    s = "99999999999999999999999";
    CHECK(fct_parse_u64(&u, s, s + strlen(s)) && u == UINT64_MAX);
}

/* ---- OFF ------------------------------------------------------------------- */

/* The fast writer formatting gives printf's text, byte for byte: edge cases
 * of the %g layout (exponent switches at -5/-4 and at the precision), powers
 * of ten and their neighbours, the fallback ranges, and random values of the
 * kinds meshes hold.  The reference is the plain snprintf + strtod loop. */
static void test_format_double(void)
{
    static const double cases[] = {0.0,
                                   -0.0,
                                   1,
                                   -1,
                                   0.5,
                                   0.1,
                                   -0.1,
                                   1.0 / 3,
                                   2.0 / 3,
                                   1e-4,
                                   1e-5,
                                   9.9999999999999991e-5,
                                   0.00012345678901234567,
                                   1e14,
                                   1e15,
                                   1e16,
                                   1e17,
                                   123456789012345678.0,
                                   1e22,
                                   1e23,
                                   9.999999999999999e22,
                                   99999999999999.99,
                                   999999999999999.9,
                                   9999999999999998.0,
                                   0.30000000000000004,
                                   1e-300,
                                   5e-324,
                                   2.2250738585072014e-308,
                                   1.7976931348623157e308,
                                   1e300,
                                   -123.456,
                                   4503599627370496.5,
                                   0.999999999999999889,
                                   1.0000000000000002,
                                   9.5,
                                   0.95,
                                   0.095,
                                   1e-11,
                                   1e-12,
                                   1e27,
                                   1e28,
                                   1e43,
                                   1e44,
                                   3.0e-5,
                                   7.0e-310};
    char a[40], b[40];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        for (int sgn = 0; sgn < 2; sgn++) {
            double d = sgn ? -cases[i] : cases[i];
            double nb[3] = {d, nextafter(d, INFINITY), nextafter(d, -INFINITY)};
            for (int k = 0; k < 3; k++) {
                int na = fct_format_double(a, nb[k]), nr = fct_format_double_printf(b, nb[k]);
                CHECK_MSG(na == nr && !strcmp(a, b), "%a: '%s' vs printf '%s'", nb[k], a, b);
            }
        }
    }
    const double special[] = {NAN, INFINITY, -INFINITY};
    for (int k = 0; k < 3; k++) {
        fct_format_double(a, special[k]);
        fct_format_double_printf(b, special[k]);
        CHECK_MSG(!strcmp(a, b), "'%s' vs printf '%s'", a, b);
    }
    uint64_t st = 7;
    int bad = 0;
    int rounds = getenv("FCT_SANITIZED") ? 60000 : 300000;
    for (int i = 0; i < rounds; i++) {
        uint64_t bits = fct_rand_next(&st);
        double d;
        switch (i % 5) {
        case 0: memcpy(&d, &bits, 8); break; /* any finite bit pattern */
        case 1: d = (fct_rand_unit(&st) - 0.5) * 200; break;
        case 2: d = (double)(int64_t)(bits % 2000001) / 1000.0 - 1000; break; /* short decimals */
        case 3: d = (double)(float)(fct_rand_unit(&st) - 0.5); break;         /* floats */
        default: d = (fct_rand_unit(&st) - 0.5) * pow(10, (int)(bits % 60) - 30); break;
        }
        if (!isfinite(d)) continue;
        int na = fct_format_double(a, d), nr = fct_format_double_printf(b, d);
        if (na != nr || strcmp(a, b)) {
            if (bad++ < 5) CHECK_MSG(0, "%a: '%s' vs printf '%s'", d, a, b);
        }
        double back = 0;
        if (fct_parse_double(&back, a, a + na) != a + na || back != d) bad++;
    }
    CHECK_EQ_INT(bad, 0);
}

FCT_TESTS(TEST(test_parse_double_exact), TEST(test_format_double))
