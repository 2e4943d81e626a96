/* The polygon-size signature: a polygonization's regions in decreasing order
 * of area with their shape numbers. */
#include "desc_internal.h"

#include <math.h>
#include <stdlib.h>

/* Perimeter, boundary vertex count and elongation of region r from its loops:
 * the loops are projected on the region's plane and their area moments
 * summed (Green's theorem; holes run the other way and subtract). */
void fcti_region_shape(fct_sig_polygon *s, const fct_poly_view *v, uint32_t r)
{
    const double *n = v->normal + 3 * (size_t)r;
    /* In-plane basis u, w with u _|_ n. */
    double u[3], w[3];
    if (fabs(n[0]) < 0.6) {
        u[0] = 0, u[1] = n[2], u[2] = -n[1];
    } else {
        u[0] = -n[2], u[1] = 0, u[2] = n[0];
    }
    double ul = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (int k = 0; k < 3; k++) u[k] /= ul;
    w[0] = n[1] * u[2] - n[2] * u[1];
    w[1] = n[2] * u[0] - n[0] * u[2];
    w[2] = n[0] * u[1] - n[1] * u[0];
    /* The moments below are fourth powers of lengths: taken in units of a
     * power of two near the polygon's size (exact, so the ratio that is the
     * elongation keeps its bits) they neither overflow nor underflow. */
    double sc = 1.0;
    if (s->area > 0 && isfinite(s->area)) sc = fct_pow2_scale(s->area, 2);
    double per = 0, A = 0, Sx = 0, Sy = 0, Sxx = 0, Syy = 0, Sxy = 0;
    uint32_t nv = 0;
    /* A local origin keeps the sums well conditioned. */
    const double *o = v->centroid + 3 * (size_t)r;
    for (uint32_t l = v->region_loops[r]; l < v->region_loops[r + 1]; l++) {
        uint32_t b = v->loop_offsets[l], e = v->loop_offsets[l + 1];
        nv += e - b;
        for (uint32_t i = b; i < e; i++) {
            const double *p = v->vertices + 3 * (size_t)v->loop_verts[i];
            const double *q = v->vertices + 3 * (size_t)v->loop_verts[i + 1 < e ? i + 1 : b];
            double dp[3] = {(p[0] - o[0]) * sc, (p[1] - o[1]) * sc, (p[2] - o[2]) * sc};
            double dq[3] = {(q[0] - o[0]) * sc, (q[1] - o[1]) * sc, (q[2] - o[2]) * sc};
            per += sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                        (p[2] - q[2]) * (p[2] - q[2]));
            double x0 = dp[0] * u[0] + dp[1] * u[1] + dp[2] * u[2];
            double y0 = dp[0] * w[0] + dp[1] * w[1] + dp[2] * w[2];
            double x1 = dq[0] * u[0] + dq[1] * u[1] + dq[2] * u[2];
            double y1 = dq[0] * w[0] + dq[1] * w[1] + dq[2] * w[2];
            double cr = x0 * y1 - x1 * y0;
            A += cr / 2;
            Sx += (x0 + x1) * cr / 6;
            Sy += (y0 + y1) * cr / 6;
            Sxx += (x0 * x0 + x0 * x1 + x1 * x1) * cr / 12;
            Syy += (y0 * y0 + y0 * y1 + y1 * y1) * cr / 12;
            Sxy += (x0 * y1 + 2 * x0 * y0 + 2 * x1 * y1 + x1 * y0) * cr / 24;
        }
    }
    s->perimeter = per;
    s->n_vertices = nv;
    s->compactness = per > 0 ? 4 * M_PI * s->area / (per * per) : 0;
    s->elongation = 0;
    if (A < 0) A = -A, Sx = -Sx, Sy = -Sy, Sxx = -Sxx, Syy = -Syy, Sxy = -Sxy;
    if (A > 0) {
        double cx = Sx / A, cy = Sy / A;
        double a = Sxx / A - cx * cx, c = Syy / A - cy * cy, b = Sxy / A - cx * cy;
        double tr = a + c, det = a * c - b * b;
        double disc = sqrt(fmax(tr * tr / 4 - det, 0));
        double l1 = tr / 2 + disc, l2 = tr / 2 - disc;
        if (l1 > 0) s->elongation = 1 - sqrt(fmax(l2, 0) / l1);
    }
}

uint32_t fct_desc_signature(fct_sig_polygon *out, uint32_t cap, const fct_polygonization *p)
{
    fct_poly_view v;
    fct_poly_view_get(&v, p);
    uint32_t R = v.n_regions;
    if (cap == 0 || R == 0) return R;
    double total;
    fcti_area_idx *key = fcti_regions_by_area(&total, &v, cap);
    if (!key) { /* 0 with regions present says it (see the header) */
        fct_error_set(FCT_ERR_NOMEM, "signature: out of memory sorting %u regions", R);
        return 0;
    }
    uint32_t n = R < cap ? R : cap;
    for (uint32_t i = 0; i < n; i++) {
        uint32_t r = key[i].r;
        fct_sig_polygon *s = &out[i];
        s->rank = i;
        s->region = r;
        s->area = v.area[r];
        s->area_share = total > 0 ? v.area[r] / total : 0;
        s->n_triangles = v.region_size[r];
        uint32_t nl = v.region_loops[r + 1] - v.region_loops[r];
        s->n_holes = nl > 1 ? nl - 1 : 0;
        for (int k = 0; k < 3; k++) {
            s->normal[k] = v.normal[3 * (size_t)r + k];
            s->centroid[k] = v.centroid[3 * (size_t)r + k];
        }
        fcti_region_shape(s, &v, r);
    }
    free(key);
    return R;
}
