/* Descriptor kinds, versions, parameters and their canonical text form, and
 * the dispatch of fct_desc_compute / fct_desc_distance. */
#include "desc_internal.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void fct_desc_params_default(fct_desc_params *p)
{
    memset(p, 0, sizeof *p);
    p->n_eps = 3;
    p->eps[0] = 0.985;
    p->eps[1] = 0.945;
    p->eps[2] = 0.905;
    p->d2_samples = 1u << 19;
    p->d2_bins = 64;
    p->seed = 0x5eed2002ull;
    p->d2_weight = 2.0;
    p->smooth = 2;
    p->rule = 1;
    p->taubin = 10;
}

/* Shortest of %.15g / %.17g that reads back as the same double. */
static int fmt_double(char *buf, size_t cap, double v)
{
    int n = snprintf(buf, cap, "%.15g", v);
    if (n >= 0 && (size_t)n < cap && strtod(buf, NULL) == v) return n;
    return snprintf(buf, cap, "%.17g", v);
}

int fct_desc_params_check(const fct_desc_params *p)
{
    if (!p) return fct_error_set(FCT_ERR_INVALID, "descriptor parameters: none given");
    if (p->n_eps < 1 || p->n_eps > FCT_DESC_MAX_EPS)
        return fct_error_set(FCT_ERR_INVALID, "descriptor parameters: %u thresholds, not 1 to %d",
                             (unsigned)p->n_eps, FCT_DESC_MAX_EPS);
    for (uint32_t i = 0; i < p->n_eps; i++) {
        if (!(p->eps[i] >= -1 && p->eps[i] <= 1))
            return fct_error_set(FCT_ERR_INVALID, "descriptor parameters: eps %g is not in [-1, 1]",
                                 p->eps[i]);
        for (uint32_t j = 0; j < i; j++)
            if (p->eps[j] == p->eps[i])
                return fct_error_set(FCT_ERR_INVALID, "descriptor parameters: eps %g given twice",
                                     p->eps[i]);
    }
    if (p->d2_samples < 2 || p->d2_samples > (1u << 26))
        return fct_error_set(FCT_ERR_INVALID, "descriptor parameters: d2_samples %u not in 2..%u",
                             (unsigned)p->d2_samples, 1u << 26);
    if (p->d2_bins < 2 || p->d2_bins > 4096)
        return fct_error_set(FCT_ERR_INVALID, "descriptor parameters: d2_bins %u not in 2..4096",
                             (unsigned)p->d2_bins);
    if (!(p->d2_weight >= 0) || !isfinite(p->d2_weight))
        return fct_error_set(FCT_ERR_INVALID, "descriptor parameters: d2_weight %g is not >= 0",
                             p->d2_weight);
    if (p->smooth > 1000 || p->taubin > 1000 || p->rule > 1)
        return fct_error_set(FCT_ERR_INVALID,
                             "descriptor parameters: smooth %u, taubin %u, rule %u (at most 1000, "
                             "1000, 1)",
                             (unsigned)p->smooth, (unsigned)p->taubin, (unsigned)p->rule);
    return FCT_OK;
}

int fct_desc_params_format(char *buf, size_t cap, const fct_desc_params *p)
{
    char tmp[512];
    size_t len = 0;
    int n = snprintf(tmp, sizeof tmp, "eps=");
    len = (size_t)n;
    for (uint32_t i = 0; i < p->n_eps && i < FCT_DESC_MAX_EPS; i++) {
        if (i) tmp[len++] = ',';
        len += (size_t)fmt_double(tmp + len, sizeof tmp - len, p->eps[i]);
    }
    n = snprintf(tmp + len, sizeof tmp - len,
                 ";d2_samples=%u;d2_bins=%u;seed=%llu;d2_weight=", (unsigned)p->d2_samples,
                 (unsigned)p->d2_bins, (unsigned long long)p->seed);
    len += (size_t)n;
    len += (size_t)fmt_double(tmp + len, sizeof tmp - len, p->d2_weight);
    n = snprintf(tmp + len, sizeof tmp - len, ";smooth=%u;rule=%u;taubin=%u", (unsigned)p->smooth,
                 (unsigned)p->rule, (unsigned)p->taubin);
    len += (size_t)n;
    if (len + 1 > cap) {
        if (cap) buf[0] = '\0';
        return fct_error_set(FCT_ERR_LIMIT, "descriptor parameters need %zu bytes, have %zu",
                             len + 1, cap);
    }
    memcpy(buf, tmp, len + 1);
    return FCT_OK;
}

static int parse_u64(const char *s, size_t n, uint64_t *out)
{
    char tmp[32];
    if (n == 0 || n >= sizeof tmp) return -1;
    memcpy(tmp, s, n);
    tmp[n] = '\0';
    if (tmp[0] < '0' || tmp[0] > '9') return -1;
    char *end;
    errno = 0;
    unsigned long long v = strtoull(tmp, &end, 10);
    if (*end || errno) return -1;
    *out = v;
    return 0;
}

static int parse_dbl(const char *s, size_t n, double *out)
{
    char tmp[64];
    if (n == 0 || n >= sizeof tmp) return -1;
    memcpy(tmp, s, n);
    tmp[n] = '\0';
    char *end;
    double v = strtod(tmp, &end);
    if (*end || !isfinite(v)) return -1;
    *out = v;
    return 0;
}

int fct_desc_params_parse(fct_desc_params *p, const char *text)
{
    fct_desc_params q;
    fct_desc_params_default(&q);
    const char *s = text;
    while (*s) {
        const char *semi = strchr(s, ';');
        size_t len = semi ? (size_t)(semi - s) : strlen(s);
        const char *eq = memchr(s, '=', len);
        if (!eq)
            return fct_error_set(FCT_ERR_PARSE, "descriptor parameters: '%.*s' is not key=value",
                                 (int)len, s);
        size_t klen = (size_t)(eq - s);
        const char *v = eq + 1;
        size_t vlen = len - klen - 1;
        uint64_t u = 0;
        int bad = 0;
        if (klen == 3 && !memcmp(s, "eps", 3)) {
            q.n_eps = 0;
            const char *t = v, *vend = v + vlen;
            while (t < vend) {
                const char *c = memchr(t, ',', (size_t)(vend - t));
                size_t tl = c ? (size_t)(c - t) : (size_t)(vend - t);
                if (q.n_eps >= FCT_DESC_MAX_EPS || parse_dbl(t, tl, &q.eps[q.n_eps]) ||
                    q.eps[q.n_eps] < -1 || q.eps[q.n_eps] > 1) {
                    bad = 1;
                    break;
                }
                q.n_eps++;
                t += tl + (c ? 1 : 0);
            }
            if (q.n_eps == 0) bad = 1;
        } else if (klen == 10 && !memcmp(s, "d2_samples", 10)) {
            bad = parse_u64(v, vlen, &u) || u < 2 || u > (1u << 26);
            q.d2_samples = (uint32_t)u;
        } else if (klen == 7 && !memcmp(s, "d2_bins", 7)) {
            bad = parse_u64(v, vlen, &u) || u < 2 || u > 4096;
            q.d2_bins = (uint32_t)u;
        } else if (klen == 4 && !memcmp(s, "seed", 4)) {
            bad = parse_u64(v, vlen, &u);
            q.seed = u;
        } else if (klen == 9 && !memcmp(s, "d2_weight", 9)) {
            bad = parse_dbl(v, vlen, &q.d2_weight) || q.d2_weight < 0;
        } else if (klen == 6 && !memcmp(s, "smooth", 6)) {
            bad = parse_u64(v, vlen, &u) || u > 1000;
            q.smooth = (uint32_t)u;
        } else if (klen == 6 && !memcmp(s, "taubin", 6)) {
            bad = parse_u64(v, vlen, &u) || u > 1000;
            q.taubin = (uint32_t)u;
        } else if (klen == 4 && !memcmp(s, "rule", 4)) {
            bad = parse_u64(v, vlen, &u) || u > 1;
            q.rule = (uint32_t)u;
        } else {
            return fct_error_set(FCT_ERR_PARSE, "descriptor parameters: unknown key '%.*s'",
                                 (int)klen, s);
        }
        if (bad)
            return fct_error_set(FCT_ERR_PARSE,
                                 "descriptor parameters: bad value for '%.*s': '%.*s'", (int)klen,
                                 s, (int)vlen, v);
        s += len + (semi ? 1 : 0);
    }
    if (fct_desc_params_check(&q)) /* what the fields cannot say alone: a repeated eps */
        return fct_error_set(FCT_ERR_PARSE, "%s", fct_last_error());
    *p = q;
    return FCT_OK;
}

static const char *const kind_names[FCT_DESC_N_KINDS + 1] = {NULL, "poly", "d2", "combo"};

const char *fct_desc_kind_name(fct_desc_kind k)
{
    return (int)k >= 1 && (int)k <= FCT_DESC_N_KINDS ? kind_names[k] : NULL;
}

int fct_desc_kind_parse(fct_desc_kind *out, const char *name)
{
    for (int k = 1; k <= FCT_DESC_N_KINDS; k++)
        if (name && !strcmp(name, kind_names[k])) {
            *out = (fct_desc_kind)k;
            return FCT_OK;
        }
    return fct_error_set(FCT_ERR_INVALID, "unknown descriptor kind '%s' (poly, d2, combo)",
                         name ? name : "");
}

/* Encoding versions, bumped whenever the vectors change: a stored vector
 * of another version is refused (re-index).  poly 5: seven weighted blocks
 * per eps from its own polygonizations, square-rooted histogram bins, shape
 * blocks from the 128 largest polygons, pair blocks from the 12 largest.
 * d2 2: all pairs of sqrt(2 d2_samples) points. */
#define POLY_VERSION 5u
#define D2_VERSION 2u

uint32_t fct_desc_version(fct_desc_kind k)
{
    switch (k) {
    case FCT_DESC_POLY: return POLY_VERSION;
    case FCT_DESC_D2: return D2_VERSION;
    case FCT_DESC_COMBO: return POLY_VERSION * 1000u + D2_VERSION;
    }
    return 0;
}

uint32_t fct_desc_dim(fct_desc_kind k, const fct_desc_params *p)
{
    /* Checked, the sizes are small: no sum can wrap (it could with any
     * d2_bins, and a wrapped dimension let compute write past cap). */
    if (fct_desc_params_check(p)) return 0;
    switch (k) {
    case FCT_DESC_POLY: return fcti_poly_dim(p);
    case FCT_DESC_D2: return fcti_d2_dim(p);
    case FCT_DESC_COMBO: return fcti_poly_dim(p) + fcti_d2_dim(p);
    }
    return 0;
}

unsigned fct_desc_reads(fct_desc_kind k, const fct_desc_params *p)
{
    if (!p || (k != FCT_DESC_POLY && k != FCT_DESC_COMBO)) return 0; /* D2 reads the mesh only */
    /* As fcti_poly_compute: its own polygonizations grow on a Taubin copy
     * (own half-edges) or on the mesh itself (in->he when given). */
    if (!fcti_poly_own(p)) return FCT_DESC_READS_POLY;
    return p->taubin > 0 ? 0u : FCT_DESC_READS_HE;
}

int fct_desc_compute(float *out, uint32_t cap, fct_desc_kind k, const fct_desc_params *params,
                     const fct_desc_input *in)
{
    if (!params || !in || !in->mesh) return fct_error_set(FCT_ERR_INVALID, "descriptor: no mesh");
    int rc = fct_desc_params_check(params);
    if (rc) return rc;
    uint32_t dim = fct_desc_dim(k, params);
    if (dim == 0) return fct_error_set(FCT_ERR_INVALID, "descriptor: unknown kind %d", (int)k);
    if (cap < dim)
        return fct_error_set(FCT_ERR_LIMIT, "descriptor '%s' needs %u floats, have %u",
                             fct_desc_kind_name(k), (unsigned)dim, (unsigned)cap);
    if (k == FCT_DESC_POLY || k == FCT_DESC_COMBO) rc = fcti_poly_compute(out, params, in);
    if (rc == FCT_OK && k == FCT_DESC_D2) rc = fcti_d2_compute(out, params, in);
    if (rc == FCT_OK && k == FCT_DESC_COMBO) {
        uint32_t off = fcti_poly_dim(params), n = fcti_d2_dim(params);
        rc = fcti_d2_compute(out + off, params, in);
        for (uint32_t i = 0; rc == FCT_OK && i < n; i++)
            out[off + i] = (float)(out[off + i] * params->d2_weight);
    }
    return rc < 0 ? rc : (int)dim;
}

float fct_desc_distance(fct_desc_kind k, const float *a, const float *b, uint32_t dim)
{
    (void)k; /* every kind is compared with L1 */
    double s = 0;
    for (uint32_t i = 0; i < dim; i++) s += fabs((double)a[i] - (double)b[i]);
    return (float)s;
}
