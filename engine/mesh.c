/* The fct_mesh container: construction, triangulation of polygon faces,
 * bounding box, area/volume and rigid transforms. */
#include "engine_internal.h"

#include <math.h>
#include <string.h>

void *fcti_malloc_array(size_t n, size_t size)
{
    if (size && n > SIZE_MAX / size) {
        fct_error_set(FCT_ERR_NOMEM, "allocation of %zu x %zu bytes overflows", n, size);
        return NULL;
    }
    void *p = malloc(n && size ? n * size : 1);
    if (!p) fct_error_set(FCT_ERR_NOMEM, "out of memory allocating %zu bytes", n * size);
    return p;
}

void *fcti_calloc_array(size_t n, size_t size)
{
    void *p = calloc(n ? n : 1, size ? size : 1);
    if (!p) fct_error_set(FCT_ERR_NOMEM, "out of memory allocating %zu x %zu bytes", n, size);
    return p;
}

int fcti_mesh_alloc(fct_mesh **out, uint32_t n_vertices)
{
    *out = NULL;
    fct_mesh *m = calloc(1, sizeof *m);
    if (!m) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    m->positions = fcti_malloc_array((size_t)n_vertices, 3 * sizeof(double));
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

/* Fan triangulation of one polygon, skipping consecutive repeated vertices.
 * Returns the number of triangles written. */
static uint32_t triangulate_face(const uint32_t *v, uint32_t n, uint32_t *tri)
{
    uint32_t k = 0;
    for (uint32_t i = 1; i + 1 < n; i++) {
        if (v[0] == v[i] || v[i] == v[i + 1] || v[0] == v[i + 1]) continue;
        tri[3 * k] = v[0];
        tri[3 * k + 1] = v[i];
        tri[3 * k + 2] = v[i + 1];
        k++;
    }
    return k;
}

int fcti_mesh_set_faces(fct_mesh *m, uint32_t n_faces, const uint32_t *face_sizes,
                        const uint32_t *indices, const uint8_t *colors, const char *name)
{
    const char *nm = name ? name : "mesh";
    size_t n_idx = 0, n_tri = 0;
    int all_tri = 1;
    for (uint32_t f = 0; f < n_faces; f++) {
        uint32_t s = face_sizes ? face_sizes[f] : 3;
        if (s != 3) all_tri = 0;
        n_idx += s;
        if (s >= 3) n_tri += s - 2;
    }
    if (n_tri > UINT32_MAX / 3 || n_idx > UINT32_MAX)
        return fct_error_set(FCT_ERR_LIMIT, "%s: too many faces (%zu triangles)", nm, n_tri);
    for (size_t i = 0; i < n_idx; i++)
        if (indices[i] >= m->n_vertices) {
            uint32_t f = 0;
            if (face_sizes) {
                size_t acc = 0;
                while (f < n_faces && acc + face_sizes[f] <= i) acc += face_sizes[f++];
            } else {
                f = (uint32_t)(i / 3);
            }
            return fct_error_set(FCT_ERR_INVALID,
                                 "%s: face %u: vertex index %u out of range (%u vertices)", nm, f,
                                 indices[i], m->n_vertices);
        }
    if (colors) {
        m->face_colors = fcti_malloc_array(n_faces, 4);
        if (!m->face_colors) return FCT_ERR_NOMEM;
        memcpy(m->face_colors, colors, (size_t)n_faces * 4);
    }
    m->n_faces = n_faces;
    if (all_tri) {
        /* Drop triangles that repeat a vertex: they have no edges to share. */
        uint32_t k = 0;
        int dropped = 0;
        for (uint32_t f = 0; f < n_faces; f++) {
            const uint32_t *v = indices + 3 * (size_t)f;
            if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) dropped = 1;
        }
        m->triangles = fcti_malloc_array(n_tri, 3 * sizeof(uint32_t));
        if (!m->triangles) return FCT_ERR_NOMEM;
        if (!dropped) {
            memcpy(m->triangles, indices, n_tri * 3 * sizeof(uint32_t));
            m->n_triangles = (uint32_t)n_tri;
            return FCT_OK;
        }
        /* Keep the input faces for writing, with a tri_face map. */
        m->tri_face = fcti_malloc_array(n_tri, sizeof(uint32_t));
        m->face_offsets = fcti_malloc_array((size_t)n_faces + 1, sizeof(uint32_t));
        m->face_indices = fcti_malloc_array(n_idx, sizeof(uint32_t));
        if (!m->tri_face || !m->face_offsets || !m->face_indices) return FCT_ERR_NOMEM;
        memcpy(m->face_indices, indices, n_idx * sizeof(uint32_t));
        for (uint32_t f = 0; f <= n_faces; f++) m->face_offsets[f] = 3 * f;
        for (uint32_t f = 0; f < n_faces; f++) {
            const uint32_t *v = indices + 3 * (size_t)f;
            if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
                m->n_dropped_faces++;
                continue;
            }
            memcpy(m->triangles + 3 * (size_t)k, v, 3 * sizeof(uint32_t));
            m->tri_face[k++] = f;
        }
        m->n_triangles = k;
        return FCT_OK;
    }
    m->face_offsets = fcti_malloc_array((size_t)n_faces + 1, sizeof(uint32_t));
    m->face_indices = fcti_malloc_array(n_idx, sizeof(uint32_t));
    m->triangles = fcti_malloc_array(n_tri, 3 * sizeof(uint32_t));
    m->tri_face = fcti_malloc_array(n_tri, sizeof(uint32_t));
    if (!m->face_offsets || !m->face_indices || !m->triangles || !m->tri_face)
        return FCT_ERR_NOMEM;
    memcpy(m->face_indices, indices, n_idx * sizeof(uint32_t));
    uint32_t off = 0, k = 0;
    for (uint32_t f = 0; f < n_faces; f++) {
        uint32_t s = face_sizes[f];
        m->face_offsets[f] = off;
        uint32_t nt = s >= 3 ? triangulate_face(indices + off, s, m->triangles + 3 * (size_t)k) : 0;
        if (nt == 0) m->n_dropped_faces++;
        for (uint32_t i = 0; i < nt; i++) m->tri_face[k + i] = f;
        k += nt;
        off += s;
    }
    m->face_offsets[n_faces] = off;
    m->n_triangles = k;
    return FCT_OK;
}

int fct_mesh_new_copy(fct_mesh **out, uint32_t n_vertices, const double *positions,
                      uint32_t n_faces, const uint32_t *face_sizes, const uint32_t *indices,
                      const uint8_t *colors)
{
    fct_mesh *m = NULL;
    int rc = fcti_mesh_alloc(&m, n_vertices);
    if (rc) goto done;
    memcpy(m->positions, positions, (size_t)n_vertices * 3 * sizeof(double));
    rc = fcti_mesh_set_faces(m, n_faces, face_sizes, indices, colors, NULL);
done:
    if (rc) {
        fct_mesh_free(m);
        m = NULL;
    }
    *out = m;
    return rc;
}

void fct_mesh_bbox(const fct_mesh *m, double lo[3], double hi[3])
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

void fct_mesh_area_volume(const fct_mesh *m, double *area, double *volume)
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
        a += 0.5 * sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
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
