/* Shortest round-trip text of a double, as the ASCII writers print it.
 *
 * The text is the first of printf's %.15g, %.16g and %.17g that reads back
 * to the same double.  snprintf and strtod cost more per number than
 * reading and polygonizing spend on it.  Here the 17 digits come from one
 * long double product d x 10^k (10^k exact up to k = 27, so the product is
 * off by at most 2^-64 relative: under 0.004 in units of the 17th digit);
 * the 15- and 16-digit roundings and whether they read back as d (distance
 * to d under half its ulp) are decided on that product, the %g layout is
 * done by hand.  A read-back decision too close to call goes to the
 * engine's exact parser; a rounding too close to call (fraction within
 * 0.006 of one half at 17 digits), an exponent out of that range or a
 * value that is not finite goes through snprintf.  So the text is
 * always the one printf would give. */
#include "facet_util.h"

#include <float.h>
#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const long double pow10_ld[28] = {1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,
                                         1e7L,  1e8L,  1e9L,  1e10L, 1e11L, 1e12L, 1e13L,
                                         1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L, 1e20L,
                                         1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L};

static const uint64_t pow10_u[18] = {1ull,
                                     10ull,
                                     100ull,
                                     1000ull,
                                     10000ull,
                                     100000ull,
                                     1000000ull,
                                     10000000ull,
                                     100000000ull,
                                     1000000000ull,
                                     10000000000ull,
                                     100000000000ull,
                                     1000000000000ull,
                                     10000000000000ull,
                                     100000000000000ull,
                                     1000000000000000ull,
                                     10000000000000000ull,
                                     100000000000000000ull};

/* printf's %.{p}g layout of sign, digits m (p of them) and exponent x. */
static int layout(char *buf, int neg, uint64_t m, int p, int x)
{
    char dg[20];
    for (int i = p - 1; i >= 0; i--) {
        dg[i] = (char)('0' + m % 10);
        m /= 10;
    }
    int nd = p; /* significant digits left after dropping trailing zeros */
    while (nd > 1 && dg[nd - 1] == '0') nd--;
    char *o = buf;
    if (neg) *o++ = '-';
    if (x < -4 || x >= p) {
        *o++ = dg[0];
        if (nd > 1) {
            *o++ = '.';
            memcpy(o, dg + 1, (size_t)nd - 1);
            o += nd - 1;
        }
        *o++ = 'e';
        *o++ = x < 0 ? '-' : '+';
        int ax = x < 0 ? -x : x;
        if (ax >= 100) *o++ = (char)('0' + ax / 100);
        *o++ = (char)('0' + ax / 10 % 10);
        *o++ = (char)('0' + ax % 10);
    } else if (x >= 0) {
        memcpy(o, dg, (size_t)x + 1);
        o += x + 1;
        if (nd > x + 1) {
            *o++ = '.';
            memcpy(o, dg + x + 1, (size_t)(nd - x - 1));
            o += nd - x - 1;
        }
    } else {
        *o++ = '0';
        *o++ = '.';
        for (int i = 0; i < -x - 1; i++) *o++ = '0';
        memcpy(o, dg, (size_t)nd);
        o += nd;
    }
    *o = '\0';
    return (int)(o - buf);
}

/* The first of %.{p}g .. %.17g that reads back as d: the reference from
 * p = 15, and the rest of the way where the fast path cannot decide. */
static int printf_from(char *buf, double d, int p)
{
    int n = 0;
    for (; p <= 17; p++) {
        n = snprintf(buf, 32, "%.*g", p, d);
        if (p == 17 || strtod(buf, NULL) == d) break;
    }
    return n;
}

int fct_format_double_printf(char *buf, double d) { return printf_from(buf, d, 15); }

/* Is long double the x87 extended format at run time?  The error bounds
 * below need a 64-bit mantissa.  Checked, not assumed: where long double is
 * double (some ABIs) or is computed as double (valgrind emulates x87 with
 * 64-bit doubles), the fast path would print wrong digits, so it is off. */
static int extended_ok(void)
{
    static _Atomic int state; /* 0 unknown, 1 yes, 2 no */
    int s = atomic_load_explicit(&state, memory_order_relaxed);
    if (s == 0) {
        volatile long double one = 1.0L, tiny = 0x1p-60L;
        s = (LDBL_MANT_DIG >= 64 && one + tiny != one) ? 1 : 2;
        atomic_store_explicit(&state, s, memory_order_relaxed);
    }
    return s == 1;
}

int fct_format_double(char *buf, double d)
{
    if (!isfinite(d) || d == 0 || !extended_ok()) return fct_format_double_printf(buf, d);
    const double a = fabs(d);
    int e2;
    (void)frexp(a, &e2); /* a in [2^(e2-1), 2^e2) */
    /* floor(log10(2^(e2-1))): floor(log10(a)) or one less */
    int e10 = (int)floor((e2 - 1) * 0.30102999566398120);
    long double s17 = 0, h = 0;
    int k = 0, ok = 0;
    for (int tries = 0; tries < 2 && !ok; tries++) {
        k = 16 - e10; /* a x 10^k has 17 digits before the point */
        if (k > 27 || k < -27 || e2 < -1021) return fct_format_double_printf(buf, d);
        s17 = k >= 0 ? (long double)a * pow10_ld[k] : (long double)a / pow10_ld[-k];
        if (s17 >= 1e17L) e10++;
        else ok = 1;
    }
    if (!ok || s17 < 1e16L) return fct_format_double_printf(buf, d);
    /* Half an ulp of d in the same units: a decimal rounds to d when it is
     * nearer than that (ties: the parser's even rule, checked exactly). */
    h = k >= 0 ? ldexpl(pow10_ld[k], e2 - 54) : ldexpl(1.0L, e2 - 54) / pow10_ld[-k];
    /* s17 < 2^57 is a x 10^k rounded once to 64 bits: off by at most 2^-8
     * (half its ulp) in these units; s17 / 10 adds half an ulp of 2^54
     * (2^-10) and s17 / 100 less.  Every decision keeps a margin of about
     * 1.5 times that error, in units of the p-th digit, or asks the exact
     * path: then printf (rare for mesh-like values) or the parser. */
    static const long double round_margin[3] = {0.0005L, 0.003L, 0.006L};
    const long double margin = 0.006L; /* read-back distances, s17 units */
    for (int p = 15; p <= 17; p++) {
        const long double q = p == 15 ? 100.0L : p == 16 ? 10.0L : 1.0L;
        long double t = s17 / q, fl = floorl(t), fr = t - fl;
        if (fabsl(fr - 0.5L) < round_margin[p - 15]) return printf_from(buf, d, p);
        uint64_t m = (uint64_t)fl + (fr > 0.5L);
        int x = e10;
        long double dist = fabsl((long double)m * q - s17);
        if (m == pow10_u[p]) { /* 9.99.. rounded up to 10.0.. */
            m = pow10_u[p - 1];
            x++;
        }
        if (p < 17) {
            if (dist > h + margin) continue; /* does not read back as d */
            if (dist >= h - margin) {        /* too close to call here */
                int n = layout(buf, d < 0, m, p, x);
                double back;
                if (fct_parse_double(&back, buf, buf + n) == buf + n && back == d) return n;
                continue;
            }
        }
        return layout(buf, d < 0, m, p, x);
    }
    return 0; /* not reached: p == 17 returns */
}
