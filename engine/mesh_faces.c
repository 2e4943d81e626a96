/* Installing faces into a mesh: index checks, degenerate triangles kept
 * for writing but left out of the triangulation, and polygon faces split
 * into triangles (a fan when convex, ear clipping in the polygon's
 * best-fit projection otherwise), so non-convex faces stay inside their
 * outline (fcti_mesh_take_faces, fcti_mesh_set_faces). */
#include "geom_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* Bytes of scratch triangulate_polygon needs for a face of n vertices. */
static size_t face_scratch_size(uint32_t n)
{
    return (size_t)n * 2 * sizeof(double) + 2 * sizeof(uint32_t);
}

static int tri_ok(const uint32_t *t) { return t[0] != t[1] && t[1] != t[2] && t[0] != t[2]; }

/* Fan of v[0..n), skipping triangles that repeat a vertex id. */
static uint32_t fan(const uint32_t *v, uint32_t n, uint32_t *tri)
{
    uint32_t k = 0;
    for (uint32_t i = 1; i + 1 < n; i++) {
        uint32_t *t = tri + 3 * (size_t)k;
        t[0] = v[0];
        t[1] = v[i];
        t[2] = v[i + 1];
        if (tri_ok(t)) k++;
    }
    return k;
}

/* Triangulate one polygon face (vertex ids v[0..n), positions pos) into
 * tri (room for 3 (n - 2) ids), skipping triangles that repeat a vertex id;
 * returns the number written.  Uses a fan for convex faces and ear clipping
 * in the Newell-normal projection otherwise.  `scratch` must hold
 * face_scratch_size(n) bytes. */
static uint32_t triangulate_polygon(const uint32_t *v, uint32_t n, const double *pos, uint32_t *tri,
                                    void *scratch)
{
    if (n < 3) return 0;
    if (n == 3) return fan(v, n, tri);
    /* Newell normal: robust for non-planar and non-convex polygons. */
    double nx = 0, ny = 0, nz = 0;
    for (uint32_t i = 0; i < n; i++) {
        const double *a = pos + 3 * (size_t)v[i], *b = pos + 3 * (size_t)v[(i + 1) % n];
        nx += (a[1] - b[1]) * (a[2] + b[2]);
        ny += (a[2] - b[2]) * (a[0] + b[0]);
        nz += (a[0] - b[0]) * (a[1] + b[1]);
    }
    const double nn[3] = {nx, ny, nz};
    double len = fcti_norm3(nn);
    if (!(len > 0) || !isfinite(len)) return fan(v, n, tri);
    nx /= len;
    ny /= len;
    nz /= len;
    /* Orthonormal u, w with u x w = normal, so CCW in (u, w) is CCW about n. */
    double ux, uy, uz;
    if (fabs(nx) < 0.6) {
        ux = 0;
        uy = nz;
        uz = -ny; /* (1,0,0) x n */
    } else {
        ux = -nz;
        uy = 0;
        uz = nx; /* (0,1,0) x n */
    }
    double ul = sqrt(ux * ux + uy * uy + uz * uz);
    ux /= ul;
    uy /= ul;
    uz /= ul;
    double wx = ny * uz - nz * uy, wy = nz * ux - nx * uz, wz = nx * uy - ny * ux;
    double *pts = scratch;
    const double *o = pos + 3 * (size_t)v[0];
    for (uint32_t i = 0; i < n; i++) {
        const double *a = pos + 3 * (size_t)v[i];
        double dx = a[0] - o[0], dy = a[1] - o[1], dz = a[2] - o[2];
        pts[2 * i] = dx * ux + dy * uy + dz * uz;
        pts[2 * i + 1] = dx * wx + dy * wy + dz * wz;
    }
    if (n == 4) {
        /* A quad turning left at every corner is convex: keep the fan. */
        int convex = 1;
        for (uint32_t i = 0; i < 4 && convex; i++) {
            const double *a = pts + 2 * i, *b = pts + 2 * ((i + 1) & 3),
                         *c = pts + 2 * ((i + 2) & 3);
            double cr = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
            if (!(cr > 0)) convex = 0;
        }
        if (convex) return fan(v, n, tri);
    }
    uint32_t *lo = (uint32_t *)(pts + 2 * (size_t)n);
    lo[0] = 0;
    lo[1] = n;
    int nt = fcti_earclip(tri, pts, lo, 1);
    if (nt < 0) return fan(v, n, tri); /* out of memory: still a valid cover */
    uint32_t k = 0;
    for (int i = 0; i < nt; i++) {
        uint32_t t[3] = {v[tri[3 * i]], v[tri[3 * i + 1]], v[tri[3 * i + 2]]};
        if (!tri_ok(t)) continue;
        memcpy(tri + 3 * (size_t)k++, t, sizeof t);
    }
    return k;
}

/* What take_faces learns of the faces before installing them. */
typedef struct face_counts {
    size_t n_idx, n_tri; /* indices, and triangles once split */
    uint32_t max_size;
    int all_tri;
} face_counts;

/* Count the faces and check them: no face without vertices, counts within
 * 32 bits, every index below m->n_vertices.  nm and sep prefix messages. */
static int count_faces(face_counts *c, const fct_mesh *m, uint32_t n_faces,
                       const uint32_t *face_sizes, const uint32_t *indices, const char *nm,
                       const char *sep)
{
    c->n_idx = c->n_tri = 0;
    c->max_size = 3;
    c->all_tri = 1;
    for (uint32_t f = 0; face_sizes && f < n_faces; f++) {
        uint32_t s = face_sizes[f];
        if (s == 0) /* No file format can hold it (OBJ has no 'f' without vertices). */
            return fct_error_set(FCT_ERR_INVALID, "%s%sface %u has no vertices", nm, sep, f);
        if (s != 3) c->all_tri = 0;
        if (s > c->max_size) c->max_size = s;
        c->n_idx += s;
        if (s >= 3) c->n_tri += s - 2;
    }
    if (c->all_tri) {
        c->n_idx = 3 * (size_t)n_faces;
        c->n_tri = n_faces;
    }
    if (c->n_tri > UINT32_MAX / 3 || c->n_idx > UINT32_MAX)
        return fct_error_set(FCT_ERR_LIMIT, "%s%stoo many faces (%zu triangles)", nm, sep,
                             c->n_tri);
    for (size_t i = 0; i < c->n_idx; i++)
        if (indices[i] >= m->n_vertices) {
            uint32_t f = 0;
            if (face_sizes && !c->all_tri) {
                size_t acc = 0;
                while (f < n_faces && acc + face_sizes[f] <= i) acc += face_sizes[f++];
            } else {
                f = (uint32_t)(i / 3);
            }
            return fct_error_set(FCT_ERR_INVALID,
                                 "%s%sface %u: vertex index %u out of range (%u vertices)", nm, sep,
                                 f, indices[i], m->n_vertices);
        }
    return FCT_OK;
}

/* All faces triangles: the reader's array is the triangle list, unless
 * some triangle repeats a vertex.  Takes *indices. */
static int install_triangles(fct_mesh *m, uint32_t n_faces, uint32_t **indices)
{
    uint32_t *idx = *indices;
    uint32_t n_bad = 0;
    for (uint32_t f = 0; f < n_faces; f++) n_bad += !tri_ok(idx + 3 * (size_t)f);
    if (!n_bad) {
        /* The common case: the reader's array is the triangle list. */
        m->triangles = idx;
        *indices = NULL;
        m->n_triangles = n_faces;
        return FCT_OK;
    }
    /* Triangles that repeat a vertex have no edges to share: keep them as
     * input faces for writing, drop them from the triangulation. */
    m->face_offsets = fct_malloc_array((size_t)n_faces + 1, sizeof(uint32_t));
    m->triangles = fct_malloc_array((size_t)(n_faces - n_bad), 3 * sizeof(uint32_t));
    m->tri_face = fct_malloc_array((size_t)(n_faces - n_bad), sizeof(uint32_t));
    if (!m->face_offsets || !m->triangles || !m->tri_face) return FCT_ERR_NOMEM;
    uint32_t k = 0;
    for (uint32_t f = 0; f <= n_faces; f++) m->face_offsets[f] = 3 * f;
    for (uint32_t f = 0; f < n_faces; f++) {
        const uint32_t *v = idx + 3 * (size_t)f;
        if (!tri_ok(v)) continue;
        memcpy(m->triangles + 3 * (size_t)k, v, 3 * sizeof(uint32_t));
        m->tri_face[k++] = f;
    }
    m->n_triangles = k;
    m->n_dropped_faces = n_bad;
    m->face_indices = idx;
    *indices = NULL;
    return FCT_OK;
}

/* The faces as they are, not triangulated (n_triangles stays 0).  Takes
 * *indices. */
static int install_ngons(fct_mesh *m, uint32_t n_faces, const uint32_t *face_sizes,
                         uint32_t **indices)
{
    if (!(m->face_offsets = fct_malloc_array((size_t)n_faces + 1, sizeof(uint32_t))))
        return FCT_ERR_NOMEM;
    uint32_t off = 0;
    for (uint32_t f = 0; f < n_faces; f++) {
        m->face_offsets[f] = off;
        off += face_sizes[f];
    }
    m->face_offsets[n_faces] = off;
    m->face_indices = *indices;
    *indices = NULL;
    return FCT_OK;
}

/* Polygon faces, each split into triangles (triangulate_polygon).  Takes
 * *indices. */
static int install_split(fct_mesh *m, uint32_t n_faces, const uint32_t *face_sizes,
                         uint32_t **indices, const face_counts *c)
{
    m->face_offsets = fct_malloc_array((size_t)n_faces + 1, sizeof(uint32_t));
    m->triangles = fct_malloc_array(c->n_tri, 3 * sizeof(uint32_t));
    m->tri_face = fct_malloc_array(c->n_tri, sizeof(uint32_t));
    void *scratch = malloc(face_scratch_size(c->max_size));
    if (!m->face_offsets || !m->triangles || !m->tri_face || !scratch) {
        free(scratch);
        return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    }
    const uint32_t *idx = *indices;
    uint32_t off = 0, k = 0;
    for (uint32_t f = 0; f < n_faces; f++) {
        uint32_t s = face_sizes[f];
        m->face_offsets[f] = off;
        uint32_t nt =
            triangulate_polygon(idx + off, s, m->positions, m->triangles + 3 * (size_t)k, scratch);
        if (nt == 0) m->n_dropped_faces++;
        for (uint32_t i = 0; i < nt; i++) m->tri_face[k + i] = f;
        k += nt;
        off += s;
    }
    m->face_offsets[n_faces] = off;
    m->n_triangles = k;
    m->face_indices = *indices;
    *indices = NULL;
    free(scratch);
    return FCT_OK;
}

/* fcti_mesh_take_faces and, with split 0, fcti_mesh_take_ngons. */
static int take_faces(fct_mesh *m, uint32_t n_faces, uint32_t *face_sizes, uint32_t *indices,
                      uint8_t *colors, const char *name, int split)
{
    const char *nm = name ? name : "";
    const char *sep = name ? ": " : "";
    face_counts c;
    int rc = count_faces(&c, m, n_faces, face_sizes, indices, nm, sep);
    if (rc) goto done;
    if (c.all_tri) {
        free(face_sizes);
        face_sizes = NULL;
    }
    m->face_colors = colors;
    colors = NULL;
    m->n_faces = n_faces;
    if (c.all_tri) rc = install_triangles(m, n_faces, &indices);
    else if (!split) rc = install_ngons(m, n_faces, face_sizes, &indices);
    else rc = install_split(m, n_faces, face_sizes, &indices, &c);
done:
    free(face_sizes);
    free(indices);
    free(colors);
    return rc;
}

int fcti_mesh_take_faces(fct_mesh *m, uint32_t n_faces, uint32_t *face_sizes, uint32_t *indices,
                         uint8_t *colors, const char *name)
{
    return take_faces(m, n_faces, face_sizes, indices, colors, name, 1);
}

int fcti_mesh_take_ngons(fct_mesh *m, uint32_t n_faces, uint32_t *face_sizes, uint32_t *indices,
                         uint8_t *colors)
{
    return take_faces(m, n_faces, face_sizes, indices, colors, NULL, 0);
}

int fcti_mesh_set_faces(fct_mesh *m, uint32_t n_faces, const uint32_t *face_sizes,
                        const uint32_t *indices, const uint8_t *colors, const char *name)
{
    size_t n_idx = face_sizes ? 0 : 3 * (size_t)n_faces;
    for (uint32_t f = 0; face_sizes && f < n_faces; f++) n_idx += face_sizes[f];
    if (n_idx > UINT32_MAX)
        return fct_error_set(FCT_ERR_LIMIT, "%s: too many faces", name ? name : "mesh");
    uint32_t *sz = NULL, *idx = fct_malloc_array(n_idx, sizeof(uint32_t));
    uint8_t *col = NULL;
    if (face_sizes) sz = fct_malloc_array(n_faces, sizeof(uint32_t));
    if (colors) col = fct_malloc_array(n_faces, 4);
    if (!idx || (face_sizes && !sz) || (colors && !col)) {
        free(idx);
        free(sz);
        free(col);
        return FCT_ERR_NOMEM;
    }
    if (n_idx) memcpy(idx, indices, n_idx * sizeof(uint32_t)); /* indices may be NULL when 0 */
    if (sz) memcpy(sz, face_sizes, (size_t)n_faces * sizeof(uint32_t));
    if (col) memcpy(col, colors, (size_t)n_faces * 4);
    return fcti_mesh_take_faces(m, n_faces, sz, idx, col, name ? name : "mesh");
}
