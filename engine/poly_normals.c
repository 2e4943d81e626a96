/* Face normals and their optional filtering before region growth.
 *
 * Filtering (opts.smooth_normals > 0) makes growth robust to noise: each
 * round replaces a triangle's normal by the normalised sum of its own and its
 * edge neighbours' normals, each weighted by the neighbour's area and by
 * max(0, n_t . n_j)^4 (a bilateral-style similarity weight, so creases of 90
 * degrees or more do not blur and 45-degree ones only a little).  Jacobi
 * rounds (reads the previous round only): the result does not depend on the
 * triangle order.  Only the normals used for the angle test are filtered;
 * areas, centroids and planes use the true geometry. */
#include "poly_internal.h"

#include <math.h>
#include <string.h>

/* Triangle t's cross product into c; returns its length (twice the area). */
static double tri_cross(const fct_mesh *m, uint32_t t, double c[3])
{
    fcti_tri_cross_raw(c, m, t);
    return fcti_norm3(c);
}

uint32_t fcti_face_normals(double *n, const fct_mesh *m)
{
    uint32_t degenerate = 0;
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        double c[3];
        double len = tri_cross(m, t, c);
        double *o = n + 3 * (size_t)t;
        if (len > 0 && isfinite(len)) {
            o[0] = c[0] / len;
            o[1] = c[1] / len;
            o[2] = c[2] / len;
        } else {
            o[0] = o[1] = o[2] = 0.0;
            degenerate++;
        }
    }
    return degenerate;
}

static double sim_weight(const double *a, const double *b)
{
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    if (d <= 0) return 0.0;
    d *= d;
    return d * d;
}

void fcti_filter_normals(const fct_mesh *m, const uint32_t *twins, double *n, double *tmp,
                         int iters)
{
    uint32_t nt = m->n_triangles;
    for (int it = 0; it < iters; it++) {
        for (uint32_t t = 0; t < nt; t++) {
            const double *nt0 = n + 3 * (size_t)t;
            double *o = tmp + 3 * (size_t)t;
            double c[3];
            double a = 0.5 * tri_cross(m, t, c);
            if (!(a > 0) || !isfinite(a)) {
                o[0] = nt0[0];
                o[1] = nt0[1];
                o[2] = nt0[2];
                continue;
            }
            double s[3] = {a * nt0[0], a * nt0[1], a * nt0[2]};
            for (uint32_t k = 0; k < 3; k++) {
                uint32_t tw = twins[3 * (size_t)t + k];
                if (tw == FCT_NONE) continue;
                uint32_t j = fct_halfedge_face(tw);
                const double *nj = n + 3 * (size_t)j;
                double cj[3];
                double aj = 0.5 * tri_cross(m, j, cj);
                if (!(aj > 0) || !isfinite(aj)) continue;
                double w = aj * sim_weight(nt0, nj);
                s[0] += w * nj[0];
                s[1] += w * nj[1];
                s[2] += w * nj[2];
            }
            double len = fcti_norm3(s);
            if (len > 0 && isfinite(len)) {
                o[0] = s[0] / len;
                o[1] = s[1] / len;
                o[2] = s[2] / len;
            } else {
                o[0] = nt0[0];
                o[1] = nt0[1];
                o[2] = nt0[2];
            }
        }
        memcpy(n, tmp, (size_t)nt * 3 * sizeof(double));
    }
}
