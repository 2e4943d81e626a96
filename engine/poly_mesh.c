/* The polygonization as a mesh for the writers (fct_poly_to_mesh).
 *
 * Each polygon's loops are projected on its region's plane (orthonormal
 * u, v with u x v = n, about the region centroid) and handed to the 2D
 * helpers of engine/geom_bridge.c and geom_earclip.c:
 *  - FCT_POLYMESH_BRIDGE: holes joined to the outer loop by bridge edges into
 *    one ring, written as one n-gon face (so viewers without hole support
 *    show the polygon with its holes); the ring runs counter-clockwise seen
 *    from the plane normal.
 *  - FCT_POLYMESH_TRIANGULATE: ear clipping of the polygon with holes, from
 *    its boundary vertices only: a simplified triangle mesh.
 * Regions without loops (closed pieces) give no face.  Colours: polygon k
 * gets hue frac(k * 0.618...) (golden ratio), saturation 0.65, value 0.95:
 * deterministic, and neighbours in region order differ strongly. */
#include "poly_mesh.h"

#include <math.h>
#include <string.h>

static void polygon_color(uint32_t k, uint8_t rgba[4])
{
    double h = fmod((double)k * 0.6180339887498949, 1.0) * 6.0, s = 0.65, v = 0.95;
    int i = (int)h;
    double f = h - i, pp = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    double r, g, b;
    switch (i % 6) {
    case 0: r = v, g = t, b = pp; break;
    case 1: r = q, g = v, b = pp; break;
    case 2: r = pp, g = v, b = t; break;
    case 3: r = pp, g = q, b = v; break;
    case 4: r = t, g = pp, b = v; break;
    default: r = v, g = pp, b = q; break;
    }
    rgba[0] = (uint8_t)lrint(r * 255);
    rgba[1] = (uint8_t)lrint(g * 255);
    rgba[2] = (uint8_t)lrint(b * 255);
    rgba[3] = 255;
}

/* The faces fct_poly_to_mesh builds, with the scratch of one region. */
typedef struct out_faces {
    double *pts;         /* 2 (max ring + 1): the region's loop points in its plane */
    uint32_t *buf;       /* 3 max ring + 3: one region's ring or triangles */
    uint32_t *loff;      /* max loops + 1: loop offsets into pts */
    uint32_t *idx;       /* the faces' output vertex ids */
    uint32_t *sizes;     /* per face (n-gon modes), else NULL */
    uint8_t *col;        /* 4 per face, or NULL */
    uint32_t *region_of; /* per face (triangulate mode), else NULL */
    size_t f, k;         /* faces and indices written */
} out_faces;

/* Faces and indices the mode makes, and the longest bridged ring and the
 * most loops of a region, for the buffers.  Regions without loops give no
 * face. */
static void count_faces(const fct_polygonization *p, int tri_mode, size_t *n_faces, size_t *n_idx,
                        size_t *max_ring, size_t *max_loops)
{
    *n_faces = *n_idx = *max_ring = *max_loops = 0;
    for (uint32_t r = 0; r < p->n_regions; r++) {
        uint32_t l0 = p->region_loops[r], l1 = p->region_loops[r + 1];
        if (l1 == l0) continue;
        size_t n = p->loop_offsets[l1] - p->loop_offsets[l0];
        size_t ring = n + 2 * (size_t)(l1 - l0 - 1);
        if (ring > *max_ring) *max_ring = ring;
        if (l1 - l0 > *max_loops) *max_loops = l1 - l0;
        if (tri_mode) {
            size_t nt = ring >= 3 ? ring - 2 : 0;
            *n_faces += nt;
            *n_idx += 3 * nt;
        } else {
            (*n_faces)++;
            *n_idx += ring;
        }
    }
}

/* Region r's loops projected on its plane into o->pts (loop offsets into
 * o->loff), outer loop counter-clockwise. */
static void project_region(out_faces *o, const fct_polygonization *p, uint32_t r)
{
    uint32_t l0 = p->region_loops[r], l1 = p->region_loops[r + 1];
    uint32_t a = p->loop_offsets[l0], b = p->loop_offsets[l1];
    double *pts = o->pts;
    const double *pl = p->plane + 4 * (size_t)r, *c = p->centroid + 3 * (size_t)r;
    double u[3], v[3];
    fcti_plane_basis(u, v, pl);
    for (uint32_t i = a; i < b; i++) {
        const double *x = p->vertices + 3 * (size_t)p->loop_verts[i];
        double d[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]};
        pts[2 * (size_t)(i - a)] = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
        pts[2 * (size_t)(i - a) + 1] = d[0] * v[0] + d[1] * v[1] + d[2] * v[2];
    }
    /* The loops' orientation comes from the half-edges (outer loop
     * counter-clockwise about the normal, holes clockwise) and is kept:
     * placement can fold a small polygon over, so that its outer loop
     * runs clockwise on its own plane; reversing it there (as the 2D
     * helpers do for loops of unknown orientation) would turn the
     * polygon against its neighbours.  Mirroring the projection instead
     * gives the 2D helpers the counter-clockwise outer loop they need. */
    double area2 = 0;
    for (uint32_t i = 0, n0 = p->loop_offsets[l0 + 1] - a; i < n0; i++) {
        const double *q0 = pts + 2 * (size_t)i, *q1 = pts + 2 * (size_t)((i + 1) % n0);
        area2 += q0[0] * q1[1] - q1[0] * q0[1];
    }
    if (area2 < 0)
        for (uint32_t i = 0; i < b - a; i++) pts[2 * (size_t)i + 1] = -pts[2 * (size_t)i + 1];
    for (uint32_t l = l0; l <= l1; l++) o->loff[l - l0] = p->loop_offsets[l] - a;
}

/* Region r (projected) as ear-clipped triangles of its loop vertices. */
static int emit_triangles(out_faces *o, const fct_polygonization *p, uint32_t r,
                          const uint8_t rgba[4], fcti_avoid_ctx *ac, fcti_edge_set *es)
{
    uint32_t l0 = p->region_loops[r], l1 = p->region_loops[r + 1], a = p->loop_offsets[l0];
    ac->ids = p->loop_verts + a;
    fcti_clip_opts co = fcti_avoid_opts(ac);
    int nt = fcti_earclip_opts(o->buf, o->pts, o->loff, l1 - l0, &co);
    if (nt < 0 || ac->nomem || es->nomem) return nt < 0 ? nt : FCT_ERR_NOMEM;
    for (int t = 0; t < nt; t++) {
        for (int j = 0; j < 3; j++) o->idx[o->k++] = p->loop_verts[a + o->buf[3 * t + j]];
        /* An ear at a pinch or a bridge end can repeat a vertex:
         * (x, y, y) covers nothing and runs x-y both ways, so it
         * would make x-y an edge of four triangles. */
        const uint32_t *q = o->idx + o->k - 3;
        if (q[0] == q[1] || q[1] == q[2] || q[2] == q[0]) {
            o->k -= 3;
            continue;
        }
        if (o->col) memcpy(o->col + 4 * o->f, rgba, 4);
        o->region_of[o->f] = r;
        o->f++;
    }
    return FCT_OK;
}

/* Region r (projected) as one n-gon, its holes bridged to the outer loop. */
static int emit_ngon(out_faces *o, const fct_polygonization *p, uint32_t r, const uint8_t rgba[4])
{
    uint32_t l0 = p->region_loops[r], l1 = p->region_loops[r + 1], a = p->loop_offsets[l0];
    int len = fcti_bridge_holes_oriented(o->buf, o->pts, o->loff, l1 - l0, 1);
    if (len < 0) return len;
    for (int j = 0; j < len; j++) o->idx[o->k++] = p->loop_verts[a + o->buf[j]];
    o->sizes[o->f] = (uint32_t)len;
    if (o->col) memcpy(o->col + 4 * o->f, rgba, 4);
    o->f++;
    return FCT_OK;
}

/* The mesh of the faces: the n-gons as they are (NGONS), or copied and
 * triangulated like input faces. */
static int make_mesh(fct_mesh **out, out_faces *o, const fct_polygonization *p, int mode)
{
    if (mode != FCT_POLYMESH_NGONS)
        return fct_mesh_new_copy(out, p->n_vout, p->vertices, (uint32_t)o->f, o->sizes, o->idx,
                                 o->col);
    fct_mesh *m = NULL;
    int rc = fcti_mesh_alloc(&m, p->n_vout);
    if (rc) return rc;
    memcpy(m->positions, p->vertices, (size_t)p->n_vout * 3 * sizeof(double));
    rc = fcti_mesh_take_ngons(m, (uint32_t)o->f, o->sizes, o->idx, o->col);
    o->sizes = NULL, o->idx = NULL, o->col = NULL; /* taken, also on failure */
    if (rc) fct_mesh_free(m);
    else *out = m;
    return rc;
}

int fct_poly_to_mesh(fct_mesh **out, const fct_polygonization *p, int mode, int colors)
{
    if (!out) return fct_error_set(FCT_ERR_INVALID, "poly to mesh: no output pointer");
    *out = NULL;
    if (!p) return fct_error_set(FCT_ERR_INVALID, "poly to mesh: no polygonization");
    if (mode != FCT_POLYMESH_BRIDGE && mode != FCT_POLYMESH_TRIANGULATE &&
        mode != FCT_POLYMESH_NGONS)
        return fct_error_set(FCT_ERR_INVALID, "poly to mesh: unknown mode %d", mode);
    const int tri_mode = mode == FCT_POLYMESH_TRIANGULATE;
    int rc = FCT_OK;
    size_t n_faces, n_idx, max_ring, max_loops;
    count_faces(p, tri_mode, &n_faces, &n_idx, &max_ring, &max_loops);
    if (n_faces > UINT32_MAX || n_idx > UINT32_MAX)
        return fct_error_set(FCT_ERR_LIMIT, "poly to mesh: too many faces");
    out_faces o;
    memset(&o, 0, sizeof o);
    o.pts = fct_malloc_array(max_ring + 1, 2 * sizeof(double));
    o.buf = fct_malloc_array(3 * max_ring + 3, sizeof(uint32_t));
    o.loff = fct_malloc_array(max_loops + 1, sizeof(uint32_t));
    o.idx = fct_malloc_array(n_idx + 1, sizeof(uint32_t));
    o.sizes = tri_mode ? NULL : fct_malloc_array(n_faces + 1, sizeof(uint32_t));
    o.col = colors ? fct_malloc_array(n_faces + 1, 4) : NULL;
    o.region_of = tri_mode ? fct_malloc_array(n_faces + 1, sizeof(uint32_t)) : NULL;
    fcti_edge_set es;
    memset(&es, 0, sizeof es);
    fcti_avoid_ctx ac = {&es, NULL, NULL, 0, 0, 0};
    if (!o.pts || !o.buf || !o.loff || !o.idx || (!tri_mode && !o.sizes) || (colors && !o.col) ||
        (tri_mode && !o.region_of)) {
        rc = FCT_ERR_NOMEM;
        goto done;
    }
    if (tri_mode && (rc = fcti_loop_edges(&es, p, n_faces))) goto done;
    uint32_t poly = 0;
    for (uint32_t r = 0; r < p->n_regions && !rc; r++) {
        if (p->region_loops[r + 1] == p->region_loops[r]) continue;
        project_region(&o, p, r);
        uint8_t rgba[4];
        if (colors) polygon_color(poly, rgba);
        poly++;
        rc = tri_mode ? emit_triangles(&o, p, r, rgba, &ac, &es) : emit_ngon(&o, p, r, rgba);
    }
    if (rc) goto done;
    if (tri_mode && ac.n_rep &&
        (rc = fcti_fix_repeats(&o.f, o.idx, o.col, o.region_of, p, &es, &ac)))
        goto done;
    rc = make_mesh(out, &o, p, mode);
done:
    free(ac.rep);
    fcti_edge_set_free(&es);
    free(o.region_of);
    free(o.pts);
    free(o.buf);
    free(o.loff);
    free(o.idx);
    free(o.sizes);
    free(o.col);
    return rc;
}
