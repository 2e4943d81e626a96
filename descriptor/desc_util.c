/* Small numeric helpers shared by the descriptor's sources. */
#include "desc_internal.h"

#include <math.h>
#include <stdlib.h>

double fcti_mesh_scale(const fct_mesh *m)
{
    double mx = 0;
    for (size_t i = 0; i < 3 * (size_t)m->n_vertices; i++) {
        double x = fabs(m->positions[i]);
        mx = x > mx ? x : mx;
    }
    if (!(mx > 0) || !isfinite(mx)) return 1.0;
    return fct_pow2_scale(mx, 1);
}

double fcti_tri_area(double centroid[3], const fct_mesh *m, uint32_t t, double sc)
{
    const uint32_t *v = m->triangles + 3 * (size_t)t;
    const double *pa = m->positions + 3 * (size_t)v[0], *pb = m->positions + 3 * (size_t)v[1],
                 *pc = m->positions + 3 * (size_t)v[2];
    double a[3] = {pa[0] * sc, pa[1] * sc, pa[2] * sc}, b[3] = {pb[0] * sc, pb[1] * sc, pb[2] * sc},
           c[3] = {pc[0] * sc, pc[1] * sc, pc[2] * sc};
    double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double nx = e1[1] * e2[2] - e1[2] * e2[1], ny = e1[2] * e2[0] - e1[0] * e2[2],
           nz = e1[0] * e2[1] - e1[1] * e2[0];
    if (centroid)
        for (int k = 0; k < 3; k++) centroid[k] = (a[k] + b[k] + c[k]) / 3;
    return 0.5 * sqrt(nx * nx + ny * ny + nz * nz);
}

static void swap_idx(fcti_area_idx *a, fcti_area_idx *b)
{
    fcti_area_idx t = *a;
    *a = *b;
    *b = t;
}

static int cmp_area_desc(const void *x, const void *y)
{
    const fcti_area_idx *a = x, *b = y;
    if (a->a != b->a) return a->a > b->a ? -1 : 1;
    return a->r < b->r ? -1 : a->r > b->r;
}

/* Reorder a[0..n) so that its k first entries (k < n) are the k first in
 * cmp_area_desc order (unsorted): quickselect with a median-of-three pivot,
 * deterministic.  O(n) expected. */
static void select_top(fcti_area_idx *a, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (cmp_area_desc(&a[mid], &a[lo]) < 0) swap_idx(&a[mid], &a[lo]);
        if (cmp_area_desc(&a[hi], &a[lo]) < 0) swap_idx(&a[hi], &a[lo]);
        if (cmp_area_desc(&a[hi], &a[mid]) < 0) swap_idx(&a[hi], &a[mid]);
        fcti_area_idx pivot = a[mid];
        size_t i = lo, j = hi;
        while (i <= j) {
            while (cmp_area_desc(&a[i], &pivot) < 0) i++;
            while (cmp_area_desc(&a[j], &pivot) > 0) j--;
            if (i <= j) {
                swap_idx(&a[i], &a[j]);
                i++;
                if (j == 0) break;
                j--;
            }
        }
        if (k <= j) hi = j;
        else if (k >= i) lo = i;
        else return;
    }
}

fcti_area_idx *fcti_regions_by_area(double *total, const fct_poly_view *v, uint32_t top)
{
    uint32_t R = v->n_regions;
    fcti_area_idx *ord = malloc(sizeof *ord * (R ? R : 1));
    if (!ord) {
        fct_error_set(FCT_ERR_NOMEM, "descriptor: out of memory");
        return NULL;
    }
    double s = 0;
    for (uint32_t r = 0; r < R; r++) {
        ord[r].a = v->area[r];
        ord[r].r = r;
        s += v->area[r];
    }
    if (top < R) {
        select_top(ord, R, top);
        qsort(ord, top, sizeof *ord, cmp_area_desc);
    } else {
        qsort(ord, R, sizeof *ord, cmp_area_desc);
    }
    if (total) *total = s;
    return ord;
}

void fcti_hist_add(double *h, uint32_t n, double lo, double hi, double x, double w)
{
    double t = (x - lo) / (hi - lo) * n - 0.5;
    if (!(t > 0)) {
        h[0] += w;
        return;
    }
    if (t >= n - 1) {
        h[n - 1] += w;
        return;
    }
    uint32_t i = (uint32_t)t;
    double f = t - i;
    h[i] += w * (1 - f);
    h[i + 1] += w * f;
}

void fcti_normalize(double *h, uint32_t n, double total)
{
    double s = 0;
    for (uint32_t i = 0; i < n; i++) s += h[i];
    if (!(s > 0)) return;
    for (uint32_t i = 0; i < n; i++) h[i] *= total / s;
}
