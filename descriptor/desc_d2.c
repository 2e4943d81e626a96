/* D2 shape distribution (Osada, Funkhouser, Chazelle, Dobkin 2002): distances
 * between pairs of random surface points (area-weighted, fixed seed; all pairs
 * of sqrt(2 d2_samples) points), as a
 * histogram of d / mean(d) over [0, D2_RANGE), normalised to sum 1. */
#include "desc_internal.h"

#include <math.h>
#include <stdlib.h>

#define D2_RANGE 3.0

uint32_t fcti_d2_dim(const fct_desc_params *p) { return p->d2_bins; }

/* A uniform random point on the surface: pick a triangle by area (binary
 * search in the cumulative areas), then a uniform point inside it. */
static void sample_point(const fct_mesh *m, const double *cdf, double sc, uint64_t *rng,
                         double x[3])
{
    uint32_t n = m->n_triangles;
    double u = fct_rand_unit(rng) * cdf[n - 1];
    uint32_t lo = 0, hi = n - 1;
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2;
        if (cdf[mid] > u) hi = mid;
        else lo = mid + 1;
    }
    const uint32_t *t = m->triangles + 3 * (size_t)lo;
    const double *a = m->positions + 3 * (size_t)t[0], *b = m->positions + 3 * (size_t)t[1],
                 *c = m->positions + 3 * (size_t)t[2];
    double r1 = sqrt(fct_rand_unit(rng)), r2 = fct_rand_unit(rng);
    double wa = 1 - r1, wb = r1 * (1 - r2), wc = r1 * r2;
    for (int k = 0; k < 3; k++) x[k] = wa * (a[k] * sc) + wb * (b[k] * sc) + wc * (c[k] * sc);
}

int fcti_d2_compute(float *out, const fct_desc_params *p, const fct_desc_input *in)
{
    const fct_mesh *m = in->mesh;
    uint32_t nb = p->d2_bins, ns = p->d2_samples;
    if (nb < 2 || ns < 2) return fct_error_set(FCT_ERR_INVALID, "d2: bad parameters");
    if (m->n_triangles == 0) return fct_error_set(FCT_ERR_EMPTY, "d2: mesh has no triangles");
    int rc = FCT_OK;
    double *pts = NULL;
    double *cdf = malloc(sizeof(double) * m->n_triangles);
    float *d = malloc(sizeof(float) * ns);
    double *h = calloc(nb, sizeof(double));
    if (!cdf || !d || !h) {
        rc = fct_error_set(FCT_ERR_NOMEM, "d2: out of memory");
        goto done;
    }
    /* In units of the mesh's scale: the distances are kept as floats, whose
     * range ends at 3.4e38 (and 1.2e-38), far inside the engine's. */
    const double sc = fcti_mesh_scale(m);
    double acc = 0;
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        acc += fcti_tri_area(NULL, m, t, sc);
        cdf[t] = acc;
    }
    if (!(acc > 0) || !isfinite(acc)) {
        rc = fct_error_set(FCT_ERR_INVALID, "d2: mesh has no area");
        goto done;
    }
    /* P points and all their pairs (P(P-1)/2 >= d2_samples): sampling is the
     * expensive part, so this costs sqrt(2 ns) samples instead of 2 ns. */
    uint32_t np = 2;
    while ((uint64_t)np * (np - 1) / 2 < ns) np++;
    pts = malloc(sizeof(double) * 3 * np);
    if (!pts) {
        rc = fct_error_set(FCT_ERR_NOMEM, "d2: out of memory");
        goto done;
    }
    uint64_t rng = p->seed;
    for (uint32_t i = 0; i < np; i++) sample_point(m, cdf, sc, &rng, pts + 3 * (size_t)i);
    double sum = 0;
    uint32_t k = 0;
    for (uint32_t i = 1; i < np && k < ns; i++)
        for (uint32_t j = 0; j < i && k < ns; j++) {
            const double *x = pts + 3 * (size_t)i, *y = pts + 3 * (size_t)j;
            double dx = x[0] - y[0], dy = x[1] - y[1], dz = x[2] - y[2];
            d[k] = (float)sqrt(dx * dx + dy * dy + dz * dz);
            sum += d[k++];
        }
    double mean = sum / ns;
    if (!(mean > 0)) mean = 1;
    for (uint32_t i = 0; i < ns; i++) fcti_hist_add(h, nb, 0, D2_RANGE, d[i] / mean, 1.0);
    fcti_normalize(h, nb, 1.0);
    for (uint32_t i = 0; i < nb; i++) out[i] = (float)h[i];
done:
    free(cdf);
    free(pts);
    free(d);
    free(h);
    return rc;
}
