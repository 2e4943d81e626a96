/* The fct_mesh container: allocation, the coordinate range, copying
 * construction, bounding box, area/volume and rigid transforms.  Installing
 * faces (and triangulating polygon faces) is mesh_faces.c's. */
#include "engine_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

double fcti_norm3_scaled(const double v[3])
{
    double a = fabs(v[0]), b = fabs(v[1]), c = fabs(v[2]);
    if (isnan(a) || isnan(b) || isnan(c)) return a + b + c;
    double m = a > b ? a : b;
    m = m > c ? m : c;
    if (m == 0 || isinf(m)) return m;
    /* By a power of two (exact): the same bits as the plain formula would
     * give in range, so results do not depend on which side of it a
     * mesh's scale puts a vector. */
    double sc = fct_pow2_scale(m, 1);
    a *= sc, b *= sc, c *= sc;
    return sqrt(a * a + b * b + c * c) / sc;
}

int fcti_mesh_alloc(fct_mesh **out, uint32_t n_vertices)
{
    *out = NULL;
    fct_mesh *m = calloc(1, sizeof *m);
    if (!m) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    m->positions = fct_malloc_array((size_t)n_vertices, 3 * sizeof(double));
    if (!m->positions) {
        free(m);
        return FCT_ERR_NOMEM;
    }
    m->n_vertices = n_vertices;
    *out = m;
    return FCT_OK;
}

void fct_mesh_free(fct_mesh *m)
{
    if (!m) return;
    free(m->positions);
    free(m->triangles);
    free(m->tri_face);
    free(m->face_offsets);
    free(m->face_indices);
    free(m->face_colors);
    free(m);
}

const char *fcti_coord_problem(char *buf, size_t size, double x)
{
    if (!isfinite(x)) snprintf(buf, size, "coordinate is not finite");
    else
        snprintf(buf, size, "coordinate %g is beyond +-%g, the range facetdb computes in", x,
                 FCT_COORD_MAX);
    return buf;
}

int fcti_check_extent(const double *positions, uint32_t n)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < 3 * (size_t)n; i += 3)
        for (int k = 0; k < 3; k++) {
            double x = positions[i + k];
            lo[k] = x < lo[k] ? x : lo[k];
            hi[k] = x > hi[k] ? x : hi[k];
        }
    double ext = 0.0;
    for (int k = 0; n && k < 3; k++)
        if (hi[k] - lo[k] > ext) ext = hi[k] - lo[k];
    if (ext > 0 && ext < FCT_EXTENT_MIN)
        return fct_error_set(FCT_ERR_INVALID,
                             "the vertices span only %g, below %g, the smallest extent facetdb "
                             "computes with (scale the mesh up)",
                             ext, FCT_EXTENT_MIN);
    return FCT_OK;
}

int fct_mesh_check_range(const double *positions, uint32_t n)
{
    if (n && !positions) return fct_error_set(FCT_ERR_INVALID, "no vertex positions");
    int bad = 0;
    for (size_t i = 0; i < 3 * (size_t)n; i++) bad |= !fcti_coord_ok(positions[i]);
    if (bad) {
        for (size_t i = 0; i < 3 * (size_t)n; i++)
            if (!fcti_coord_ok(positions[i])) {
                char why[128];
                return fct_error_set(FCT_ERR_INVALID, "vertex %zu: %s", i / 3,
                                     fcti_coord_problem(why, sizeof why, positions[i]));
            }
    }
    return fcti_check_extent(positions, n);
}

int fct_mesh_new_copy(fct_mesh **out, uint32_t n_vertices, const double *positions,
                      uint32_t n_faces, const uint32_t *face_sizes, const uint32_t *indices,
                      const uint8_t *colors)
{
    fct_mesh *m = NULL;
    int rc = fct_mesh_check_range(positions, n_vertices);
    if (rc) goto done;
    if ((rc = fcti_mesh_alloc(&m, n_vertices))) goto done;
    if (n_vertices) memcpy(m->positions, positions, (size_t)n_vertices * 3 * sizeof(double));
    rc = fcti_mesh_set_faces(m, n_faces, face_sizes, indices, colors, NULL);
done:
    if (rc) {
        fct_mesh_free(m);
        m = NULL;
    }
    *out = m;
    return rc;
}

void fct_mesh_bbox(double lo[3], double hi[3], const fct_mesh *m)
{
    for (int k = 0; k < 3; k++) {
        lo[k] = INFINITY;
        hi[k] = -INFINITY;
    }
    int any = 0;
    for (size_t i = 0; i < 3 * (size_t)m->n_triangles; i++) {
        const double *p = m->positions + 3 * (size_t)m->triangles[i];
        for (int k = 0; k < 3; k++) {
            if (p[k] < lo[k]) lo[k] = p[k];
            if (p[k] > hi[k]) hi[k] = p[k];
        }
        any = 1;
    }
    if (!any)
        for (uint32_t v = 0; v < m->n_vertices; v++)
            for (int k = 0; k < 3; k++) {
                double c = m->positions[3 * (size_t)v + k];
                if (c < lo[k]) lo[k] = c;
                if (c > hi[k]) hi[k] = c;
            }
    if (!m->n_vertices)
        for (int k = 0; k < 3; k++) lo[k] = hi[k] = 0.0;
}

void fct_mesh_area_volume(double *area, double *volume, const fct_mesh *m)
{
    double a = 0.0, vol = 0.0;
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        const double *p = m->positions + 3 * (size_t)m->triangles[3 * (size_t)t];
        const double *q = m->positions + 3 * (size_t)m->triangles[3 * (size_t)t + 1];
        const double *r = m->positions + 3 * (size_t)m->triangles[3 * (size_t)t + 2];
        double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
        double w[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
        double c[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                       u[0] * w[1] - u[1] * w[0]};
        a += 0.5 * fcti_norm3(c);
        /* p . (q x r) / 6 */
        vol += (p[0] * (q[1] * r[2] - q[2] * r[1]) + p[1] * (q[2] * r[0] - q[0] * r[2]) +
                p[2] * (q[0] * r[1] - q[1] * r[0])) /
               6.0;
    }
    if (area) *area = a;
    if (volume) *volume = vol;
}

void fct_mesh_transform(fct_mesh *m, const double R[9], double s, const double t[3])
{
    static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    static const double Z[3] = {0, 0, 0};
    if (!R) R = I;
    if (!t) t = Z;
    for (uint32_t v = 0; v < m->n_vertices; v++) {
        double *p = m->positions + 3 * (size_t)v;
        double x = p[0], y = p[1], z = p[2];
        for (int k = 0; k < 3; k++)
            p[k] = s * (R[3 * k] * x + R[3 * k + 1] * y + R[3 * k + 2] * z) + t[k];
    }
}

void fct_rotation_axis_angle(double R[9], const double axis[3], double angle)
{
    double n = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    double x = n > 0 ? axis[0] / n : 0, y = n > 0 ? axis[1] / n : 0, z = n > 0 ? axis[2] / n : 1;
    double c = cos(angle), s = sin(angle), C = 1 - c;
    R[0] = c + x * x * C;
    R[1] = x * y * C - z * s;
    R[2] = x * z * C + y * s;
    R[3] = y * x * C + z * s;
    R[4] = c + y * y * C;
    R[5] = y * z * C - x * s;
    R[6] = z * x * C - y * s;
    R[7] = z * y * C + x * s;
    R[8] = c + z * z * C;
}
