/* Shortest round-trip text of a double, as the ASCII writers print it.
 *
 * The text is the first of printf's %.15g, %.16g and %.17g that reads back
 * to the same double.  snprintf and strtod cost about a microsecond per
 * number, which made writing a polygonized bunny (70k coordinates) take
 * longer than reading and polygonizing it.  Here the digits come from one
 * long double product d x 10^k (10^k exact up to k = 27, so the product is
 * off by at most 2^-64 relative: under 0.006 in the 17-digit integer), the
 * %g layout is done by hand, and the read-back check uses the engine's own
 * exact parser.  Whenever the rounding of that product could differ from
 * printf's exact rounding (its fraction within 0.02 of one half), the
 * exponent is out of that range or the value is not finite, the number
 * goes through snprintf as before, so the text is always the one printf
 * would give. */
#include "engine_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const long double pow10_ld[28] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,
    1e10L, 1e11L, 1e12L, 1e13L, 1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L,
    1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L};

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

/* The p significant digits of a = |d| > 0 (p <= 17) as an integer in
 * [10^(p-1), 10^p) and the decimal exponent x of the first digit, rounded
 * to nearest as printf rounds; returns 0 when that is not certain here. */
static int digits(double a, int p, int *e10io, uint64_t *mant, int *x)
{
    int e10 = *e10io;
    for (int tries = 0; tries < 2; tries++) {
        int k = p - 1 - e10; /* a x 10^k has p digits before the point */
        if (k > 27 || k < -27) return 0;
        long double s = k >= 0 ? (long double)a * pow10_ld[k] : (long double)a / pow10_ld[-k];
        if (s < (long double)pow10_u[p - 1]) {
            e10--;
            continue;
        }
        if (s >= (long double)pow10_u[p]) {
            e10++;
            continue;
        }
        *e10io = e10; /* right for the next precision too */
        long double fl = floorl(s), fr = s - fl;
        if (fabsl(fr - 0.5L) < 0.02L) return 0;
        uint64_t m = (uint64_t)fl + (fr > 0.5L);
        if (m == pow10_u[p]) { /* 9.99.. rounded up to 10.0.. */
            m = pow10_u[p - 1];
            e10++;
        }
        *mant = m;
        *x = e10;
        return 1;
    }
    return 0;
}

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

int fcti_format_double_printf(char *buf, double d)
{
    int n = 0;
    for (int prec = 15; prec <= 17; prec++) {
        n = snprintf(buf, 32, "%.*g", prec, d);
        if (prec == 17 || strtod(buf, NULL) == d) break;
    }
    return n;
}

int fcti_format_double(char *buf, double d)
{
    if (!isfinite(d) || d == 0) return fcti_format_double_printf(buf, d);
    double a = fabs(d);
    int e10 = (int)floor(log10(a));
    for (int p = 15; p <= 17; p++) {
        uint64_t m;
        int x, n;
        if (!digits(a, p, &e10, &m, &x)) {
            /* Not certain here: printf from this precision on. */
            for (;; p++) {
                n = snprintf(buf, 32, "%.*g", p, d);
                if (p == 17 || strtod(buf, NULL) == d) return n;
            }
        }
        n = layout(buf, d < 0, m, p, x);
        double back;
        if (p == 17 || (fcti_parse_double(buf, buf + n, &back) == buf + n && back == d)) return n;
    }
    return 0; /* not reached: p == 17 returns */
}
