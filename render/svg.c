/* SVG pictures of meshes and polygonizations: projected polygons painted
 * back to front. */
#include "render_internal.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void fcti_xml_text(FILE *fp, const char *s)
{
    for (const char *p = s ? s : ""; *p; p++) {
        switch (*p) {
        case '<': fputs("&lt;", fp); break;
        case '>': fputs("&gt;", fp); break;
        case '&': fputs("&amp;", fp); break;
        case '"': fputs("&quot;", fp); break;
        case '\'': fputs("&#39;", fp); break;
        default:
            /* Control characters are not allowed in XML 1.0. */
            if ((unsigned char)*p < 0x20 && *p != '\n' && *p != '\t') fputc('?', fp);
            else fputc(*p, fp);
        }
    }
}

int fcti_stream_status(FILE *fp, const char *what)
{
    if (fflush(fp) != 0 || ferror(fp))
        return fct_error_set(FCT_ERR_IO, "cannot write %s: %s", what, strerror(errno));
    return FCT_OK;
}

/* One element to paint: its depth (larger is nearer) and id. */
typedef struct depth_item {
    double depth;
    uint32_t id;
} depth_item;

static int by_depth(const void *a, const void *b)
{
    const depth_item *x = a, *y = b;
    if (x->depth < y->depth) return -1;
    if (x->depth > y->depth) return 1;
    return x->id < y->id ? -1 : x->id > y->id; /* stable, so deterministic */
}

static void svg_point(FILE *fp, const fcti_camera *c, const double *p, char lead)
{
    double q[3];
    fcti_project(q, c, p);
    fprintf(fp, "%c%.2f %.2f", lead, q[0], q[1]);
}

static void rgb_attr(FILE *fp, const char *name, const uint8_t c[3])
{
    fprintf(fp, " %s=\"#%02x%02x%02x\"", name, c[0], c[1], c[2]);
}

static int svg_mesh(FILE *fp, const fct_mesh *m, const fcti_camera *cam, const fct_render_opts *o)
{
    depth_item *items = malloc(sizeof *items * (m->n_triangles ? m->n_triangles : 1));
    if (!items) return fct_error_set(FCT_ERR_NOMEM, "out of memory for the svg");
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        const uint32_t *v = m->triangles + 3 * (size_t)t;
        double c[3] = {0, 0, 0};
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) c[k] += m->positions[3 * (size_t)v[i] + k] / 3;
        double q[3];
        fcti_project(q, cam, c);
        items[t] = (depth_item){q[2], t};
    }
    qsort(items, m->n_triangles, sizeof *items, by_depth);
    for (uint32_t i = 0; i < m->n_triangles; i++) {
        uint32_t t = items[i].id;
        const uint32_t *v = m->triangles + 3 * (size_t)t;
        const uint8_t *base = o->base_color;
        if (o->face_colors && m->face_colors)
            base = m->face_colors + 4 * (size_t)fct_mesh_tri_face(m, t);
        double n[3];
        fcti_tri_normal(n, m, t);
        uint8_t col[3];
        fcti_scale_rgb(col, base, fcti_shade(cam, n, o->ambient));
        fputs("<path d=\"", fp);
        for (int k = 0; k < 3; k++)
            svg_point(fp, cam, m->positions + 3 * (size_t)v[k], k ? 'L' : 'M');
        fputs("Z\"", fp);
        rgb_attr(fp, "fill", col);
        /* A hairline in the fill colour hides the seams that anti-aliasing
         * leaves between neighbouring triangles. */
        rgb_attr(fp, "stroke", col);
        fputs(" stroke-width=\"0.5\"/>\n", fp);
    }
    free(items);
    return FCT_OK;
}

static int svg_poly(FILE *fp, const fct_poly_view *v, const fcti_camera *cam,
                    const fct_render_opts *o)
{
    for (uint32_t i = 0; i < v->polygon_space; i++)
        if (v->loop_verts[i] >= v->n_vertices)
            return fct_error_set(FCT_ERR_INVALID, "svg: loop vertex %u out of range", i);
    depth_item *items = malloc(sizeof *items * (v->n_regions ? v->n_regions : 1));
    if (!items) return fct_error_set(FCT_ERR_NOMEM, "out of memory for the svg");
    for (uint32_t r = 0; r < v->n_regions; r++) {
        double q[3];
        fcti_project(q, cam, v->centroid + 3 * (size_t)r);
        items[r] = (depth_item){q[2], r};
    }
    qsort(items, v->n_regions, sizeof *items, by_depth);
    for (uint32_t i = 0; i < v->n_regions; i++) {
        uint32_t r = items[i].id;
        uint32_t l0 = v->region_loops[r], l1 = v->region_loops[r + 1];
        if (l0 >= l1) continue; /* a closed piece without boundary */
        uint8_t base[3], col[3];
        fct_render_region_color(base, r);
        fcti_scale_rgb(col, base, fcti_shade(cam, v->normal + 3 * (size_t)r, o->ambient));
        fputs("<path d=\"", fp);
        for (uint32_t l = l0; l < l1; l++) {
            for (uint32_t k = v->loop_offsets[l]; k < v->loop_offsets[l + 1]; k++)
                svg_point(fp, cam, v->vertices + 3 * (size_t)v->loop_verts[k],
                          k == v->loop_offsets[l] ? 'M' : 'L');
            fputc('Z', fp);
        }
        fputc('"', fp);
        rgb_attr(fp, "fill", col);
        if (o->line_width > 0) {
            rgb_attr(fp, "stroke", o->line_color);
            fprintf(fp, " stroke-width=\"%.2f\"", o->line_width);
        }
        fputs("/>\n", fp);
    }
    free(items);
    return FCT_OK;
}

int fct_render_svg(FILE *fp, const fct_mesh *m, const fct_poly_view *v, uint32_t width,
                   uint32_t height, const fct_render_opts *opts)
{
    fct_render_opts def;
    if (!opts) fct_render_opts_default(&def), opts = &def;
    if (!m || !m->positions) return fct_error_set(FCT_ERR_INVALID, "svg: no mesh");
    if (width < 1 || height < 1 || width > FCT_IMAGE_MAX_SIDE || height > FCT_IMAGE_MAX_SIDE)
        return fct_error_set(FCT_ERR_INVALID, "svg: size %ux%u out of range", width, height);
    for (size_t i = 0; i < 3 * (size_t)m->n_triangles; i++)
        if (m->triangles[i] >= m->n_vertices)
            return fct_error_set(FCT_ERR_INVALID, "svg: triangle %zu: vertex out of range", i / 3);
    if (v && (!v->vertices || !v->centroid || !v->normal || !v->region_loops ||
              (v->n_loops && (!v->loop_offsets || !v->loop_verts))))
        return fct_error_set(FCT_ERR_INVALID, "svg: incomplete polygonization");
    fcti_camera cam;
    fcti_camera_fit(&cam, opts->view, m, width, height, opts->margin);
    fcti_camera_light(&cam, opts->light);
    fprintf(fp,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%u\" height=\"%u\" "
            "viewBox=\"0 0 %u %u\">\n",
            width, height, width, height);
    fprintf(fp, "<rect width=\"%u\" height=\"%u\"", width, height);
    rgb_attr(fp, "fill", opts->background);
    fputs("/>\n<g stroke-linejoin=\"round\" fill-rule=\"evenodd\">\n", fp);
    int rc = v ? svg_poly(fp, v, &cam, opts) : svg_mesh(fp, m, &cam, opts);
    if (rc) return rc;
    fputs("</g>\n</svg>\n", fp);
    return fcti_stream_status(fp, "the svg");
}
