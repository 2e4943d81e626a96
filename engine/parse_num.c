/* Hand-rolled number parsing for the ASCII readers.
 *
 * strtod is slow (locale look-ups, arbitrary precision) and needs a NUL
 * terminator that a mapped file does not have.  Most mesh coordinates have
 * few digits, so we use Clinger's fast path: when the decimal mantissa w is
 * at most 2^53 and |exp10| <= 22, both w and 10^|e| are exact doubles and
 * one IEEE multiplication or division gives the correctly rounded result.
 * Everything else goes to strtod on a bounded NUL-terminated copy, so the
 * result is always bit-exact (round trips keep every coordinate). */
#include "engine_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double pow10_exact[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                       1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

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

const char *fcti_parse_double(const char *p, const char *end, double *out)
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
    int ndig = 0;      /* significant digits accumulated into w */
    int dropped = 0;   /* digits beyond 19 (w would overflow) */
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
    if (w == 0 && !dropped) {
        *out = neg ? -0.0 : 0.0;
        return p;
    }
    return slow_path(start, p, out);
}

const char *fcti_parse_u64(const char *p, const char *end, uint64_t *out)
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

const char *fcti_parse_i64(const char *p, const char *end, int64_t *out)
{
    int neg = 0;
    if (p < end && (*p == '-' || *p == '+')) {
        neg = *p == '-';
        p++;
    }
    uint64_t u;
    p = fcti_parse_u64(p, end, &u);
    if (!p) return NULL;
    if (u > (uint64_t)INT64_MAX) u = (uint64_t)INT64_MAX;
    *out = neg ? -(int64_t)u : (int64_t)u;
    return p;
}
