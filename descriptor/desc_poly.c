/* The "poly" descriptor: blocks built from a model's polygons sorted by area,
 * per polygonization (docs/descriptor.md describes every block and what it
 * measured). */
#include "desc_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Block layout per eps. */
#define N_CUM 14   /* cumulative area share of the k largest polygons */
#define N_LOGA 16  /* area-weighted histogram of log(area share) */
#define N_ANG 12   /* normal angles between the largest polygons */
#define N_DIST 12  /* centroid distances between them over the RMS radius */
#define TOP_M 32   /* polygons that enter the pair blocks */
#define LOGA_LO (-12.0)
#define DIST_HI 2.5
#define PER_EPS (N_CUM + N_LOGA + N_ANG + N_DIST)

static const uint32_t cum_k[N_CUM] = {1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128};

uint32_t fcti_poly_dim(const fct_desc_params *p) { return p->n_eps * PER_EPS; }

/* Area-weighted centroid and RMS radius of the surface. */
static void surface_frame(const fct_mesh *m, double c[3], double *rms)
{
    double A = 0, s[3] = {0, 0, 0}, s2 = 0;
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        double g[3];
        double ar = fcti_tri_area(m, t, g);
        A += ar;
        for (int k = 0; k < 3; k++) s[k] += ar * g[k];
        s2 += ar * (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    }
    if (!(A > 0)) {
        c[0] = c[1] = c[2] = 0;
        *rms = 1;
        return;
    }
    for (int k = 0; k < 3; k++) c[k] = s[k] / A;
    double var = s2 / A - (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    *rms = var > 0 ? sqrt(var) : 1;
}

static int poly_blocks(float *out, const fct_polygonization *poly, double rms)
{
    fct_poly_view v;
    fct_poly_view_get(poly, &v);
    uint32_t R = v.n_regions;
    if (R == 0) return fct_error_set(FCT_ERR_EMPTY, "poly descriptor: no polygons");
    double total;
    fcti_area_idx *ord = fcti_regions_by_area(&v, &total);
    if (!ord) return FCT_ERR_NOMEM;
    if (!(total > 0)) total = 1;

    double cum[N_CUM], loga[N_LOGA], ang[N_ANG], dist[N_DIST];
    memset(loga, 0, sizeof loga);
    memset(ang, 0, sizeof ang);
    memset(dist, 0, sizeof dist);
    double acc = 0;
    uint32_t ki = 0;
    for (uint32_t i = 0; i < R; i++) {
        double share = ord[i].a / total;
        acc += share;
        while (ki < N_CUM && cum_k[ki] == i + 1) cum[ki++] = acc;
        if (share > 0) fcti_hist_add(loga, N_LOGA, LOGA_LO, 0, log(share), share);
    }
    while (ki < N_CUM) cum[ki++] = acc;

    uint32_t M = R < TOP_M ? R : TOP_M;
    for (uint32_t i = 0; i < M; i++) {
        uint32_t ri = ord[i].r;
        const double *ni = v.normal + 3u * ri, *ci = v.centroid + 3u * ri;
        for (uint32_t j = i + 1; j < M; j++) {
            uint32_t rj = ord[j].r;
            const double *nj = v.normal + 3u * rj, *cj = v.centroid + 3u * rj;
            double w = ord[i].a / total * (ord[j].a / total);
            double d = ni[0] * nj[0] + ni[1] * nj[1] + ni[2] * nj[2];
            d = d > 1 ? 1 : d < -1 ? -1 : d;
            fcti_hist_add(ang, N_ANG, 0, M_PI, acos(d), w);
            double dx = ci[0] - cj[0], dy = ci[1] - cj[1], dz = ci[2] - cj[2];
            fcti_hist_add(dist, N_DIST, 0, DIST_HI, sqrt(dx * dx + dy * dy + dz * dz) / rms, w);
        }
    }
    free(ord);
    fcti_normalize(loga, N_LOGA, 1);
    fcti_normalize(ang, N_ANG, 1);
    fcti_normalize(dist, N_DIST, 1);
    float *o = out;
    for (int i = 0; i < N_CUM; i++) *o++ = (float)(cum[i] / N_CUM);
    for (int i = 0; i < N_LOGA; i++) *o++ = (float)loga[i];
    for (int i = 0; i < N_ANG; i++) *o++ = (float)ang[i];
    for (int i = 0; i < N_DIST; i++) *o++ = (float)dist[i];
    return FCT_OK;
}

int fcti_poly_compute(float *out, const fct_desc_params *p, const fct_desc_input *in)
{
    if (in->n_poly != p->n_eps || (p->n_eps && !in->poly))
        return fct_error_set(FCT_ERR_INVALID,
                             "poly descriptor: %u polygonizations given, parameters expect %u",
                             (unsigned)in->n_poly, (unsigned)p->n_eps);
    if (!FCTI_HAVE_POLY())
        return fct_error_set(FCT_ERR_UNSUPPORTED, "poly descriptor: polygonization not built in");
    double c[3], rms;
    surface_frame(in->mesh, c, &rms);
    for (uint32_t e = 0; e < p->n_eps; e++) {
        if (!in->poly[e])
            return fct_error_set(FCT_ERR_INVALID, "poly descriptor: polygonization %u missing",
                                 (unsigned)e);
        int rc = poly_blocks(out + e * PER_EPS, in->poly[e], rms);
        if (rc) return rc;
    }
    return FCT_OK;
}
