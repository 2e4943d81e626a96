/* Hand-rolled number parsing for the ASCII readers.
 *
 * strtod is slow (locale look-ups, arbitrary precision) and needs a NUL
 * terminator that a mapped file does not have.  Most mesh coordinates have
 * few digits, so we use Clinger's fast path: when the decimal mantissa w is
 * at most 2^53 and |exp10| <= 22, both w and 10^|e| are exact doubles and
 * one IEEE multiplication or division gives the correctly rounded result.
 * Everything else goes to strtod on a bounded NUL-terminated copy, so the
 * result is always bit-exact (round trips keep every coordinate). */
#include "facet_util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double pow10_exact[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                       1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

#if defined(__SIZEOF_INT128__) && defined(__LDBL_MANT_DIG__) && __LDBL_MANT_DIG__ >= 64
/* 17- to 19-digit mantissas (what %.17g prints) exceed 2^53, so Clinger's
 * path does not apply; strtod is slow.  Instead: divide in 64-bit-mantissa
 * long double (w and 10^k exact, so the candidate is within one ulp), then
 * decide the correct rounding with exact 128-bit integer comparisons against
 * the two midpoints around the candidate.  Anything outside the cases this
 * can decide returns 0 and goes to strtod. */
#define FCTI_EXACT_DIV 1
__extension__ typedef unsigned __int128 u128;
static const long double pow10_ld[23] = {1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,
                                         1e8L,  1e9L,  1e10L, 1e11L, 1e12L, 1e13L, 1e14L, 1e15L,
                                         1e16L, 1e17L, 1e18L, 1e19L, 1e20L, 1e21L, 1e22L};

static u128 pow10_u128(int k)
{
    u128 p = 1;
    for (int i = 0; i < k; i++) p *= 10;
    return p;
}

/* Sign of w / 10^k - mid * 2^(q-1) for q < 0; 2 when it does not fit. */
static int cmp_mid(uint64_t w, u128 p10, uint64_t mid, int q)
{
    int s = -q;
    if (s + 1 > 63) return 2;
    u128 a = (u128)w << (s + 1);
    u128 b = (u128)mid * p10; /* < 2^54 * 2^74 */
    return a < b ? -1 : a > b;
}

static int exact_div(uint64_t w, int k, double *out)
{
    double d = (double)((long double)w / pow10_ld[k]);
    u128 p10 = pow10_u128(k);
    for (int iter = 0; iter < 3; iter++) {
        uint64_t bits;
        memcpy(&bits, &d, 8);
        int be = (int)((bits >> 52) & 0x7ff);
        uint64_t m = (bits & ((1ull << 52) - 1)) | (1ull << 52);
        int q = be - 1075;                                    /* d = m * 2^q */
        if (be == 0 || m == (1ull << 52) || q >= 0) return 0; /* uneven gaps or too big */
        int up = cmp_mid(w, p10, 2 * m + 1, q);
        if (up == 2) return 0;
        if (up > 0 || (up == 0 && (m & 1))) {
            d = nextafter(d, INFINITY);
            continue;
        }
        int lo = cmp_mid(w, p10, 2 * m - 1, q);
        if (lo == 2) return 0;
        if (lo < 0 || (lo == 0 && (m & 1))) {
            d = nextafter(d, 0.0);
            continue;
        }
        *out = d;
        return 1;
    }
    return 0;
}
#endif

static int lower_eq(const char *p, const char *end, const char *word)
{
    size_t n = strlen(word);
    if ((size_t)(end - p) < n) return 0;
    for (size_t i = 0; i < n; i++) {
        char c = p[i];
        if (c >= 'A' && c <= 'Z') c = (char)(c - 'A' + 'a');
        if (c != word[i]) return 0;
    }
    return 1;
}

static const char *slow_path(const char *start, const char *stop, double *out)
{
    char buf[128];
    size_t len = (size_t)(stop - start);
    char *s = buf;
    if (len >= sizeof buf) {
        s = malloc(len + 1);
        if (!s) return NULL;
    }
    memcpy(s, start, len);
    s[len] = '\0';
    char *e = NULL;
    *out = strtod(s, &e);
    size_t used = (size_t)(e - s);
    if (s != buf) free(s);
    /* Our grammar is a subset of strtod's, so strtod consumes it all. */
    return used == len ? stop : NULL;
}

/* Long on purpose: it is the innermost loop of the text readers (every
 * coordinate goes through it), written as one body so the digits, the
 * exponent and the fast path share registers; the rare slow paths are the
 * helpers above. */
const char *fct_parse_double(double *out, const char *p, const char *end)
{
    const char *start = p;
    int neg = 0;
    if (p < end && (*p == '-' || *p == '+')) {
        neg = *p == '-';
        p++;
    }
    if (p < end && (*p == 'n' || *p == 'N' || *p == 'i' || *p == 'I')) {
        if (lower_eq(p, end, "nan")) {
            *out = neg ? -(double)NAN : (double)NAN;
            return p + 3;
        }
        if (lower_eq(p, end, "inf")) {
            *out = neg ? -(double)INFINITY : (double)INFINITY;
            return lower_eq(p, end, "infinity") ? p + 8 : p + 3;
        }
        return NULL;
    }
    uint64_t w = 0;
    int ndig = 0;    /* significant digits accumulated into w */
    int dropped = 0; /* digits beyond 19 (w would overflow) */
    int exp10 = 0;
    int any = 0;
    while (p < end && *p == '0') {
        p++;
        any = 1;
    }
    while (p < end && (unsigned)(*p - '0') < 10) {
        if (ndig < 19) {
            w = w * 10 + (uint64_t)(*p - '0');
            ndig++;
        } else {
            dropped = 1;
            exp10++;
        }
        p++;
        any = 1;
    }
    if (p < end && *p == '.') {
        p++;
        if (ndig == 0)
            while (p < end && *p == '0') {
                p++;
                exp10--;
                any = 1;
            }
        while (p < end && (unsigned)(*p - '0') < 10) {
            if (ndig < 19) {
                w = w * 10 + (uint64_t)(*p - '0');
                ndig++;
                exp10--;
            } else {
                dropped = 1;
            }
            p++;
            any = 1;
        }
    }
    if (!any) return NULL;
    if (p < end && (*p == 'e' || *p == 'E')) {
        const char *q = p + 1;
        int eneg = 0;
        if (q < end && (*q == '-' || *q == '+')) {
            eneg = *q == '-';
            q++;
        }
        if (q < end && (unsigned)(*q - '0') < 10) {
            int e = 0;
            while (q < end && (unsigned)(*q - '0') < 10) {
                if (e < 100000) e = e * 10 + (*q - '0');
                q++;
            }
            exp10 += eneg ? -e : e;
            p = q;
        }
        /* "1e" or "1e+" without digits: the number ends before the 'e'. */
    }
    if (!dropped && w <= (1ull << 53) && exp10 >= -22 && exp10 <= 22) {
        double d = (double)w;
        d = exp10 < 0 ? d / pow10_exact[-exp10] : d * pow10_exact[exp10];
        *out = neg ? -d : d;
        return p;
    }
#ifdef FCTI_EXACT_DIV
    if (!dropped && exp10 < 0 && exp10 >= -22) {
        double d;
        if (exact_div(w, -exp10, &d)) {
            *out = neg ? -d : d;
            return p;
        }
    }
#endif
    if (w == 0 && !dropped) {
        *out = neg ? -0.0 : 0.0;
        return p;
    }
    return slow_path(start, p, out);
}

const char *fct_parse_u64(uint64_t *out, const char *p, const char *end)
{
    uint64_t v = 0;
    const char *s = p;
    int over = 0;
    while (p < end && (unsigned)(*p - '0') < 10) {
        unsigned d = (unsigned)(*p - '0');
        if (v > (UINT64_MAX - d) / 10) over = 1;
        else v = v * 10 + d;
        p++;
    }
    if (p == s) return NULL;
    *out = over ? UINT64_MAX : v;
    return p;
}

const char *fct_parse_i64(int64_t *out, const char *p, const char *end)
{
    int neg = 0;
    if (p < end && (*p == '-' || *p == '+')) {
        neg = *p == '-';
        p++;
    }
    uint64_t u;
    p = fct_parse_u64(&u, p, end);
    if (!p) return NULL;
    if (u > (uint64_t)INT64_MAX) u = (uint64_t)INT64_MAX;
    *out = neg ? -(int64_t)u : (int64_t)u;
    return p;
}
