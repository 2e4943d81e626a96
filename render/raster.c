/* The software rasterizer: orthographic camera, z-buffer, flat shading,
 * depth-tested thick lines, supersampling. */
#include "render_internal.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void fct_render_opts_default(fct_render_opts *o)
{
    memset(o, 0, sizeof *o);
    o->view = FCT_RENDER_VIEW_ISO;
    o->show = FCT_RENDER_SHOW_POLY;
    o->supersample = 2;
    o->margin = 0.05;
    o->line_width = 1.5;
    o->ambient = 0.35;
    o->light[0] = -0.4;
    o->light[1] = 0.6;
    o->light[2] = 0.7;
    o->background[0] = o->background[1] = o->background[2] = 255;
    o->base_color[0] = o->base_color[1] = o->base_color[2] = 190;
    o->line_color[0] = o->line_color[1] = o->line_color[2] = 25;
    o->face_colors = 1;
    o->face_edges = 0;
}

static const char *const view_names[] = {"iso", "front", "side", "top"};

int fct_render_view_parse(fct_render_view *out, const char *name)
{
    for (int i = 0; i < 4; i++)
        if (name && !strcmp(name, view_names[i])) {
            *out = (fct_render_view)i;
            return FCT_OK;
        }
    return fct_error_set(FCT_ERR_INVALID, "unknown view '%s' (iso, front, side, top)",
                         name ? name : "");
}

const char *fct_render_view_name(fct_render_view v)
{
    return (unsigned)v < 4 ? view_names[v] : "?";
}

void fct_render_region_color(uint8_t rgb[3], uint32_t r)
{
    /* Hue by the golden ratio; saturation and value alternate over three
     * steps so that hues that come round close again still differ. */
    double h = fmod(0.13 + (double)r * 0.6180339887498949, 1.0) * 6.0;
    static const double sat[3] = {0.50, 0.65, 0.40}, val[3] = {0.98, 0.90, 0.94};
    double s = sat[r % 3], v = val[(r / 3) % 3];
    int i = (int)h;
    double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    double c[3];
    switch (i % 6) {
    case 0: c[0] = v, c[1] = t, c[2] = p; break;
    case 1: c[0] = q, c[1] = v, c[2] = p; break;
    case 2: c[0] = p, c[1] = v, c[2] = t; break;
    case 3: c[0] = p, c[1] = q, c[2] = v; break;
    case 4: c[0] = t, c[1] = p, c[2] = v; break;
    default: c[0] = v, c[1] = p, c[2] = q; break;
    }
    for (int k = 0; k < 3; k++) rgb[k] = (uint8_t)(c[k] * 255.0 + 0.5);
}

/* ---- camera ---------------------------------------------------------------- */

static void normalize3(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (l > 0) v[0] /= l, v[1] /= l, v[2] /= l;
}

void fcti_camera_fit(fcti_camera *c, fct_render_view view, const fct_mesh *m, double W, double H,
                     double margin)
{
    static const double basis[4][3][3] = {
        /* r, u, f (toward the viewer) */
        {{1, 0, -1}, {-1, 2, -1}, {1, 1, 1}}, /* iso */
        {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},    /* front */
        {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}},   /* side */
        {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}},   /* top */
    };
    int v = (unsigned)view < 4 ? (int)view : 0;
    memcpy(c->r, basis[v][0], sizeof c->r);
    memcpy(c->u, basis[v][1], sizeof c->u);
    memcpy(c->f, basis[v][2], sizeof c->f);
    normalize3(c->r);
    normalize3(c->u);
    normalize3(c->f);
    fcti_camera_light(c, NULL);
    c->W = W;
    c->H = H;
    double lo[2] = {DBL_MAX, DBL_MAX}, hi[2] = {-DBL_MAX, -DBL_MAX};
    size_t n = m->n_triangles ? 3 * (size_t)m->n_triangles : m->n_vertices;
    for (size_t i = 0; i < n; i++) {
        const double *p = m->positions + 3 * (size_t)(m->n_triangles ? m->triangles[i] : i);
        double x = p[0] * c->r[0] + p[1] * c->r[1] + p[2] * c->r[2];
        double y = p[0] * c->u[0] + p[1] * c->u[1] + p[2] * c->u[2];
        if (!isfinite(x) || !isfinite(y)) continue;
        if (x < lo[0]) lo[0] = x;
        if (x > hi[0]) hi[0] = x;
        if (y < lo[1]) lo[1] = y;
        if (y > hi[1]) hi[1] = y;
    }
    if (lo[0] > hi[0]) lo[0] = hi[0] = lo[1] = hi[1] = 0;
    c->cx = 0.5 * (lo[0] + hi[0]);
    c->cy = 0.5 * (lo[1] + hi[1]);
    double pad = margin * (W < H ? W : H);
    double aw = W - 2 * pad, ah = H - 2 * pad;
    if (aw < 1) aw = 1;
    if (ah < 1) ah = 1;
    double ex = hi[0] - lo[0], ey = hi[1] - lo[1];
    double sx = ex > 0 ? aw / ex : DBL_MAX, sy = ey > 0 ? ah / ey : DBL_MAX;
    c->s = sx < sy ? sx : sy;
    if (c->s == DBL_MAX) c->s = 1;
}

void fcti_camera_light(fcti_camera *c, const double cam_dir[3])
{
    /* Default: from over the viewer's left shoulder. */
    double L[3] = {-0.4, 0.6, 0.7};
    if (cam_dir && isfinite(cam_dir[0]) && isfinite(cam_dir[1]) && isfinite(cam_dir[2]) &&
        (cam_dir[0] != 0 || cam_dir[1] != 0 || cam_dir[2] != 0))
        memcpy(L, cam_dir, sizeof L);
    normalize3(L);
    for (int k = 0; k < 3; k++) c->light[k] = L[0] * c->r[k] + L[1] * c->u[k] + L[2] * c->f[k];
}

double fcti_shade(const fcti_camera *c, const double n[3], double ambient)
{
    double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(l > 0)) return ambient;
    double facing = n[0] * c->f[0] + n[1] * c->f[1] + n[2] * c->f[2];
    double d = (n[0] * c->light[0] + n[1] * c->light[1] + n[2] * c->light[2]) / l;
    if (facing < 0) d = -d;
    return ambient + (1 - ambient) * (d > 0 ? d : 0);
}

void fcti_tri_normal(double n[3], const fct_mesh *m, uint32_t t)
{
    const uint32_t *v = m->triangles + 3 * (size_t)t;
    const double *a = m->positions + 3 * (size_t)v[0], *b = m->positions + 3 * (size_t)v[1],
                 *c = m->positions + 3 * (size_t)v[2];
    double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
}

/* ---- the canvas ------------------------------------------------------------ */

typedef struct canvas {
    int w, h;     /* supersampled size */
    float *z;     /* depth, -FLT_MAX = empty */
    uint8_t *rgb; /* 3 * w * h */
    float *px;    /* 3 * n_vertices projected x, y, depth (canvas pixels) */
} canvas;

/* How each triangle gets its colour. */
typedef struct tri_paint {
    const uint8_t *base;    /* one colour for all, or */
    const uint8_t *palette; /* palette[stride * index(t)] */
    size_t stride;
    const uint32_t *index; /* per triangle, NULL = mesh input face */
} tri_paint;

static inline float min3f(float a, float b, float c)
{
    float m = a < b ? a : b;
    return m < c ? m : c;
}
static inline float max3f(float a, float b, float c)
{
    float m = a > b ? a : b;
    return m > c ? m : c;
}

/* Fill triangle abc (canvas pixels and depth) in `col` where it is nearer
 * than the z-buffer.  Long on purpose: it is the rasterizer's hot loop (every
 * covered sample goes through it), with the edge functions and the depth
 * stepped incrementally in locals. */
static void fill_triangle(canvas *cv, const float *a, const float *b, const float *c,
                          const uint8_t col[3])
{
    float area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (!(fabsf(area) > 1e-12f)) return;
    if (area < 0) { /* make the winding positive */
        const float *t = b;
        b = c;
        c = t;
        area = -area;
    }
    /* Pixels whose centre (x + 0.5, y + 0.5) lies in the bounding box. */
    float fx0 = min3f(a[0], b[0], c[0]) - 0.5f, fx1 = max3f(a[0], b[0], c[0]) - 0.5f;
    float fy0 = min3f(a[1], b[1], c[1]) - 0.5f, fy1 = max3f(a[1], b[1], c[1]) - 0.5f;
    if (!(fx1 >= 0 && fy1 >= 0 && fx0 < (float)cv->w && fy0 < (float)cv->h)) return;
    int x0 = fx0 > 0 ? (int)ceilf(fx0) : 0, y0 = fy0 > 0 ? (int)ceilf(fy0) : 0;
    int x1 = fx1 < (float)(cv->w - 1) ? (int)floorf(fx1) : cv->w - 1;
    int y1 = fy1 < (float)(cv->h - 1) ? (int)floorf(fy1) : cv->h - 1;
    if (x0 > x1 || y0 > y1) return;
    /* Edge functions E_ab(p) = (b - a) x (p - a), positive inside.  The
     * top-left rule (a bias on edges that are not top or left) keeps pixels
     * on a shared edge from being drawn twice. */
    const float *V[3] = {a, b, c};
    float A[3], B[3], C[3];
    for (int k = 0; k < 3; k++) {
        const float *p = V[(k + 1) % 3], *q = V[(k + 2) % 3];
        A[k] = p[1] - q[1];
        B[k] = q[0] - p[0];
        C[k] = p[0] * q[1] - p[1] * q[0];
        int top_left = (A[k] > 0) || (A[k] == 0 && B[k] < 0);
        if (!top_left) C[k] -= 1e-7f * area;
    }
    float inv = 1.0f / area;
    float zA = (A[0] * a[2] + A[1] * b[2] + A[2] * c[2]) * inv;
    float zB = (B[0] * a[2] + B[1] * b[2] + B[2] * c[2]) * inv;
    float zC = (C[0] * a[2] + C[1] * b[2] + C[2] * c[2]) * inv;
    for (int y = y0; y <= y1; y++) {
        float py = (float)y + 0.5f;
        /* The row's span from the three edges, widened by a pixel on each
         * side so rounding never loses a pixel; the exact test below
         * decides. */
        float lo = (float)x0, hi = (float)x1;
        int empty = 0;
        for (int k = 0; k < 3 && x1 - x0 > 8; k++) { /* not worth it for small boxes */
            float r = B[k] * py + C[k];
            if (A[k] > 0) {
                float xl = -r / A[k] - 1.5f;
                if (xl > lo) lo = xl;
            } else if (A[k] < 0) {
                float xh = -r / A[k] + 0.5f;
                if (xh < hi) hi = xh;
            } else if (r < 0) {
                empty = 1;
            }
        }
        if (empty || lo > hi) continue;
        /* lo >= x0 >= 0 and hi >= lo here: truncation is floor. */
        int xs = (int)lo, xe = (int)hi;
        if ((float)xs < lo) xs++;
        if (xs < x0) xs = x0;
        if (xe > x1) xe = x1;
        float px0 = (float)xs + 0.5f;
        float e0 = A[0] * px0 + B[0] * py + C[0];
        float e1 = A[1] * px0 + B[1] * py + C[1];
        float e2 = A[2] * px0 + B[2] * py + C[2];
        float z = zA * px0 + zB * py + zC;
        float *zr = cv->z + (size_t)y * cv->w;
        uint8_t *cr = cv->rgb + 3 * (size_t)y * cv->w;
        for (int x = xs; x <= xe; x++) {
            /* Non-short-circuit tests: fewer mispredicted branches. */
            if ((e0 >= 0) & (e1 >= 0) & (e2 >= 0) & (z > zr[x])) {
                zr[x] = z;
                cr[3 * x] = col[0];
                cr[3 * x + 1] = col[1];
                cr[3 * x + 2] = col[2];
            }
            e0 += A[0];
            e1 += A[1];
            e2 += A[2];
            z += zA;
        }
    }
}

/* A line of half-width hw from p to q (canvas pixels), drawn where its depth
 * is within `bias` of the surface; the z-buffer is not written, so lines do
 * not hide one another.  Walks the major axis one pixel at a time and fills
 * the band of the minor axis the line covers there (square caps, which the
 * loops' shared corners hide). */
static void draw_segment(canvas *cv, const float *p, const float *q, float hw, float bias,
                         const uint8_t col[3])
{
    float dx = q[0] - p[0], dy = q[1] - p[1];
    int xmajor = fabsf(dx) >= fabsf(dy);
    float pa = xmajor ? p[0] : p[1], pb = xmajor ? p[1] : p[0];
    float qa = xmajor ? q[0] : q[1], qb = xmajor ? q[1] : q[0];
    float da = qa - pa, db = qb - pb;
    if (!(fabsf(da) < 4.0f * (float)(cv->w + cv->h))) return; /* not finite or absurd */
    float slope = da != 0 ? db / da : 0, dz = da != 0 ? (q[2] - p[2]) / da : 0;
    float band = hw * sqrtf(1 + slope * slope);
    float amin = pa < qa ? pa : qa, amax = pa < qa ? qa : pa;
    int lim_major = xmajor ? cv->w - 1 : cv->h - 1, lim_minor = xmajor ? cv->h - 1 : cv->w - 1;
    int lo = (int)floorf(amin - hw), hi = (int)ceilf(amax + hw);
    if (lo < 0) lo = 0;
    if (hi > lim_major) hi = lim_major;
    for (int i = lo; i <= hi; i++) {
        float ca = (float)i + 0.5f;
        float cl = ca < amin ? amin : ca > amax ? amax : ca;
        float cb = pb + (cl - pa) * slope, z = p[2] + (cl - pa) * dz + bias;
        int j0 = (int)ceilf(cb - band - 0.5f), j1 = (int)floorf(cb + band - 0.5f);
        if (j0 < 0) j0 = 0;
        if (j1 > lim_minor) j1 = lim_minor;
        for (int j = j0; j <= j1; j++) {
            size_t k = xmajor ? (size_t)j * cv->w + i : (size_t)i * cv->w + j;
            if (z >= cv->z[k]) {
                cv->rgb[3 * k] = col[0];
                cv->rgb[3 * k + 1] = col[1];
                cv->rgb[3 * k + 2] = col[2];
            }
        }
    }
}

/* Segments to draw: pairs of mesh vertex ids, as loops or face outlines. */
typedef struct line_set {
    const fct_mesh *m;
    const fct_poly_view *v; /* loops of v (vertex_source ids), or */
    int face_outlines;      /* outlines of m's input faces */
} line_set;

/* A canvas of vw x height pixels at ss x ss samples each, cleared to the
 * background, with room for m's projected vertices.  ss is lowered to keep
 * the canvas under 64 M samples (about 450 MB): large pictures get less
 * supersampling rather than an allocation failure. */
static int canvas_new(canvas *cv, int *ss, uint32_t vw, uint32_t height, const fct_mesh *m,
                      const uint8_t background[3])
{
    while (*ss > 1 && (uint64_t)vw * height * (uint64_t)(*ss * *ss) > (1u << 26)) (*ss)--;
    *cv = (canvas){(int)vw * *ss, (int)height * *ss, NULL, NULL, NULL};
    size_t npx = (size_t)cv->w * cv->h;
    cv->z = malloc(npx * sizeof *cv->z);
    cv->rgb = malloc(3 * npx);
    cv->px = malloc(3 * (size_t)(m->n_vertices ? m->n_vertices : 1) * sizeof *cv->px);
    if (!cv->z || !cv->rgb || !cv->px) {
        free(cv->z);
        free(cv->rgb);
        free(cv->px);
        return fct_error_set(FCT_ERR_NOMEM, "out of memory for a %dx%d canvas", cv->w, cv->h);
    }
    for (size_t i = 0; i < npx; i++) cv->z[i] = -FLT_MAX;
    for (int x = 0; x < cv->w; x++) memcpy(cv->rgb + 3 * (size_t)x, background, 3);
    for (int y = 1; y < cv->h; y++)
        memcpy(cv->rgb + 3 * (size_t)y * cv->w, cv->rgb, 3 * (size_t)cv->w);
    return FCT_OK;
}

/* Project m's vertices with a camera fitted to the canvas and fill every
 * triangle in its paint, flat-shaded. */
static void fill_mesh(canvas *cv, const fct_mesh *m, const tri_paint *paint,
                      const fct_render_opts *o)
{
    fcti_camera cam;
    fcti_camera_fit(&cam, o->view, m, cv->w, cv->h, o->margin);
    fcti_camera_light(&cam, o->light);
    for (uint32_t i = 0; i < m->n_vertices; i++) {
        double q[3];
        fcti_project(q, &cam, m->positions + 3 * (size_t)i);
        cv->px[3 * (size_t)i] = (float)q[0];
        cv->px[3 * (size_t)i + 1] = (float)q[1];
        cv->px[3 * (size_t)i + 2] = (float)q[2];
    }
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        const uint32_t *tv = m->triangles + 3 * (size_t)t;
        const uint8_t *base = paint->base;
        if (!base) {
            uint32_t idx = paint->index ? paint->index[t] : fct_mesh_tri_face(m, t);
            base = paint->palette + paint->stride * idx;
        }
        double n[3];
        fcti_tri_normal(n, m, t);
        uint8_t col[3];
        fcti_scale_rgb(col, base, fcti_shade(&cam, n, o->ambient));
        fill_triangle(cv, cv->px + 3 * (size_t)tv[0], cv->px + 3 * (size_t)tv[1],
                      cv->px + 3 * (size_t)tv[2], col);
    }
}

/* The half-width of the lines in canvas samples: the asked width, thinned
 * where polygons are small so a dense polygonization is not drawn black (at
 * most a sixth of a typical polygon's width: its share of the covered
 * pixels, about half the polygons facing the viewer; no thinner than 0.35
 * pixels), and none under ~2.5 pixels across (lines would only darken the
 * picture; the colours show the polygons). */
static float line_half_width(const canvas *cv, int ss, const fct_mesh *m, const line_set *lines,
                             const fct_render_opts *o)
{
    float hw = (float)(0.5 * o->line_width * ss);
    if (!lines || !(hw > 0)) return hw;
    size_t covered = 0, npx = (size_t)cv->w * cv->h;
    for (size_t i = 0; i < npx; i++) covered += cv->z[i] > -FLT_MAX;
    uint32_t items = lines->v ? lines->v->n_regions : m->n_faces;
    double per = (double)covered / ((double)ss * ss) / (items > 2 ? items / 2.0 : 1.0);
    double lw = sqrt(per) / 6;
    if (lw < 0.35) lw = 0.35;
    if (lw < o->line_width) hw = (float)(0.5 * lw * ss);
    if (per < 6.25) hw = 0;
    return hw;
}

/* The polygons' loops, or the input faces' outlines, as lines. */
static void draw_lines(canvas *cv, const fct_mesh *m, const line_set *lines, float hw, int ss,
                       const uint8_t color[3])
{
    float bias = 2.0f * hw + 2.0f * (float)ss;
    if (lines->v) {
        const fct_poly_view *v = lines->v;
        for (uint32_t l = 0; l < v->n_loops; l++) {
            uint32_t b = v->loop_offsets[l], e = v->loop_offsets[l + 1];
            for (uint32_t i = b; i < e; i++) {
                uint32_t a = v->vertex_source[v->loop_verts[i]];
                uint32_t c = v->vertex_source[v->loop_verts[i + 1 < e ? i + 1 : b]];
                draw_segment(cv, cv->px + 3 * (size_t)a, cv->px + 3 * (size_t)c, hw, bias, color);
            }
        }
    } else if (lines->face_outlines) {
        for (uint32_t f = 0; f < m->n_faces; f++) {
            uint32_t k = fct_mesh_face_size(m, f);
            const uint32_t *fv = fct_mesh_face_verts(m, f);
            if (!m->face_offsets && f >= m->n_triangles) break;
            for (uint32_t i = 0; i < k; i++)
                draw_segment(cv, cv->px + 3 * (size_t)fv[i], cv->px + 3 * (size_t)fv[(i + 1) % k],
                             hw, bias, color);
        }
    }
}

/* Box filter the canvas down to the viewport [vx, vx + vw) of img; sums
 * divided through a table. */
static void downsample(fct_image *img, uint32_t vx, uint32_t vw, const canvas *cv, int ss)
{
    uint32_t area = (uint32_t)(ss * ss);
    uint8_t div[255 * 16 + 1];
    for (uint32_t i = 0; i <= 255 * area; i++) div[i] = (uint8_t)((i + area / 2) / area);
    for (uint32_t y = 0; y < img->height; y++) {
        uint8_t *dst = fct_image_px(img, vx, y);
        for (uint32_t x = 0; x < vw; x++, dst += 3) {
            uint32_t acc[3] = {0, 0, 0};
            for (int j = 0; j < ss; j++) {
                const uint8_t *s = cv->rgb + 3 * ((size_t)(y * ss + j) * cv->w + (size_t)x * ss);
                for (int i = 0; i < ss; i++, s += 3) {
                    acc[0] += s[0];
                    acc[1] += s[1];
                    acc[2] += s[2];
                }
            }
            for (int k = 0; k < 3; k++) dst[k] = div[acc[k]];
        }
    }
}

/* Render m into the viewport [vx, vx + vw) x [0, img->height) of img. */
static int render_view(fct_image *img, uint32_t vx, uint32_t vw, const fct_mesh *m,
                       const tri_paint *paint, const line_set *lines, const fct_render_opts *o)
{
    int ss = o->supersample < 1 ? 1 : o->supersample > 4 ? 4 : o->supersample;
    canvas cv;
    int rc = canvas_new(&cv, &ss, vw, img->height, m, o->background);
    if (rc) return rc;
    fill_mesh(&cv, m, paint, o);
    float hw = line_half_width(&cv, ss, m, lines, o);
    if (lines && hw > 0) draw_lines(&cv, m, lines, hw, ss, o->line_color);
    downsample(img, vx, vw, &cv, ss);
    free(cv.z);
    free(cv.rgb);
    free(cv.px);
    return FCT_OK;
}

static int check_mesh(const fct_mesh *m)
{
    if (!m || !m->positions || (m->n_triangles && !m->triangles))
        return fct_error_set(FCT_ERR_INVALID, "render: no mesh");
    for (size_t i = 0; i < 3 * (size_t)m->n_triangles; i++)
        if (m->triangles[i] >= m->n_vertices)
            return fct_error_set(FCT_ERR_INVALID, "render: triangle %zu: vertex out of range",
                                 i / 3);
    return FCT_OK;
}

int fct_render_mesh(fct_image *img, const fct_mesh *m, const fct_render_opts *opts)
{
    fct_render_opts def;
    if (!opts) fct_render_opts_default(&def), opts = &def;
    int rc = check_mesh(m);
    if (rc) return rc;
    tri_paint paint = {opts->base_color, NULL, 0, NULL};
    if (opts->face_colors && m->face_colors) paint = (tri_paint){NULL, m->face_colors, 4, NULL};
    line_set lines = {m, NULL, opts->face_edges};
    return render_view(img, 0, img->width, m, &paint, &lines, opts);
}

static int check_view(const fct_mesh *m, const fct_poly_view *v)
{
    if (!v || v->n_triangles != m->n_triangles || (m->n_triangles && !v->tri_region))
        return fct_error_set(FCT_ERR_INVALID,
                             "render: the polygonization does not belong to the mesh");
    for (uint32_t t = 0; t < v->n_triangles; t++)
        if (v->tri_region[t] >= v->n_regions)
            return fct_error_set(FCT_ERR_INVALID, "render: triangle %u: region out of range", t);
    if (v->n_loops && (!v->loop_offsets || !v->loop_verts || !v->vertex_source))
        return fct_error_set(FCT_ERR_INVALID, "render: polygonization without loops");
    for (uint32_t i = 0; i < v->polygon_space; i++)
        if (v->loop_verts[i] >= v->n_vertices ||
            v->vertex_source[v->loop_verts[i]] >= m->n_vertices)
            return fct_error_set(FCT_ERR_INVALID, "render: loop vertex %u out of range", i);
    return FCT_OK;
}

int fct_render_poly(fct_image *img, const fct_mesh *m, const fct_poly_view *v,
                    const fct_render_opts *opts)
{
    fct_render_opts def;
    if (!opts) fct_render_opts_default(&def), opts = &def;
    int rc = check_mesh(m);
    if (rc) return rc;
    if (opts->show == FCT_RENDER_SHOW_ORIGINAL) {
        tri_paint grey = {opts->base_color, NULL, 0, NULL};
        return render_view(img, 0, img->width, m, &grey, NULL, opts);
    }
    if ((rc = check_view(m, v))) return rc;
    uint8_t *pal = malloc(3 * (size_t)(v->n_regions ? v->n_regions : 1));
    if (!pal) return fct_error_set(FCT_ERR_NOMEM, "out of memory for %u colours", v->n_regions);
    for (uint32_t r = 0; r < v->n_regions; r++) fct_render_region_color(pal + 3 * (size_t)r, r);
    tri_paint paint = {NULL, pal, 3, v->tri_region};
    line_set lines = {m, v, 0};
    if (opts->show == FCT_RENDER_SHOW_BOTH && img->width >= 2) {
        tri_paint grey = {opts->base_color, NULL, 0, NULL};
        uint32_t half = img->width / 2;
        rc = render_view(img, 0, half, m, &grey, NULL, opts);
        if (!rc) rc = render_view(img, half, img->width - half, m, &paint, &lines, opts);
    } else {
        rc = render_view(img, 0, img->width, m, &paint, &lines, opts);
    }
    free(pal);
    return rc;
}

int fct_render_png_memory(uint8_t **png, size_t *len, const fct_mesh *m, const fct_poly_view *v,
                          uint32_t width, uint32_t height, const fct_render_opts *opts)
{
    *png = NULL;
    *len = 0;
    fct_render_opts o;
    if (opts) o = *opts;
    else fct_render_opts_default(&o);
    fct_image *img = NULL;
    int rc = fct_image_new(&img, width, height, o.background);
    if (rc) return rc;
    rc = v ? fct_render_poly(img, m, v, &o) : fct_render_mesh(img, m, &o);
    if (!rc) rc = fct_image_png_memory(png, len, img);
    fct_image_free(img);
    return rc;
}
