/* render_internal.h - helpers shared by the render module's sources only. */
#ifndef FACET_RENDER_INTERNAL_H
#define FACET_RENDER_INTERNAL_H

#include "facet_render.h"

/* An orthographic camera fitted to a model: screen x = W/2 + (p.r - cx) s,
 * screen y = H/2 - (p.u - cy) s, depth = (p.f) s (larger is nearer), all in
 * pixels of a W x H viewport. */
typedef struct fcti_camera {
    double r[3], u[3], f[3];
    double cx, cy, s;
    double W, H;
    double light[3]; /* unit light direction in world coordinates */
} fcti_camera;

/* Fit the camera for `view` to the vertices that the triangles use (all of
 * m's when it has no triangles) inside a W x H viewport with `margin`
 * (fraction of the smaller side) left blank. */
void fcti_camera_fit(fcti_camera *c, fct_render_view view, const fct_mesh *m, double W, double H,
                     double margin);

/* Set c->light from a camera-space direction (x right, y up, z toward the
 * viewer); a zero or non-finite vector gives the default. */
void fcti_camera_light(fcti_camera *c, const double cam_dir[3]);

static inline void fcti_project(double out[3], const fcti_camera *c, const double p[3])
{
    out[0] = c->W * 0.5 + ((p[0] * c->r[0] + p[1] * c->r[1] + p[2] * c->r[2]) - c->cx) * c->s;
    out[1] = c->H * 0.5 - ((p[0] * c->u[0] + p[1] * c->u[1] + p[2] * c->u[2]) - c->cy) * c->s;
    out[2] = (p[0] * c->f[0] + p[1] * c->f[1] + p[2] * c->f[2]) * c->s;
}

/* Flat shading factor for a face of (not necessarily unit) normal n, lit
 * from both sides: ambient + (1 - ambient) max(0, n'.L) with n' facing the
 * viewer.  Degenerate normals get the ambient share. */
double fcti_shade(const fcti_camera *c, const double n[3], double ambient);

/* rgb * shade, rounded and clamped. */
static inline void fcti_scale_rgb(uint8_t out[3], const uint8_t in[3], double shade)
{
    for (int k = 0; k < 3; k++) {
        double v = in[k] * shade + 0.5;
        out[k] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
    }
}

/* Normal (b - a) x (c - a) of triangle t of m (not normalised). */
void fcti_tri_normal(double n[3], const fct_mesh *m, uint32_t t);

/* Write s (NULL = "") with XML's five special characters escaped (and
 * control characters replaced): for SVG and HTML text and attributes. */
void fcti_xml_text(FILE *fp, const char *s);

/* Flush fp and return FCT_ERR_IO ("cannot write WHAT: ...") when the stream
 * failed, else 0. */
int fcti_stream_status(FILE *fp, const char *what);

#endif
