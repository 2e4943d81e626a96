/*
 * facet_render.h - the one public header of facetdb's picture module.
 *
 * A small software rasterizer (z-buffer, flat Lambert shading, orthographic
 * views fitted to the model) that draws a mesh in grey or a polygonization
 * with every polygon in its own colour and its boundary as dark lines; PNG
 * output through libpng; SVG pictures and line plots written by hand; a
 * built-in 5x7 bitmap font for captions; and a self-contained HTML page
 * builder (images inline as base64 data URIs).  Its prefixes name its four
 * concepts: fct_image_ (pictures, PNG, text, grids), fct_render_ (drawing
 * meshes and polygonizations: views, options, colours), fct_plot_ (line
 * plots) and fct_html_ (pages).
 *
 * The module reads only the engine's (and util's) public header.  A polygonization is
 * passed as an fct_poly_view (fct_poly_view_get), so nothing here needs the
 * polygonizer itself.  Every function is reentrant and deterministic: the
 * same input and options give the same bytes.
 *
 * Conventions as in the engine: 0 or a negative fct_status, message in
 * fct_last_error(); what is written comes first; fct_x_new / fct_x_free
 * (free accepts NULL).
 */
#ifndef FACET_RENDER_H
#define FACET_RENDER_H

#include "facet_engine.h"

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Images -------------------------------------------------------------- */

/* An 8-bit RGB picture, rows top to bottom, 3 * width * height bytes. */
typedef struct fct_image {
    uint32_t width, height;
    uint8_t *rgb;
} fct_image;

/* Largest accepted width or height (pixels). */
#define FCT_IMAGE_MAX_SIDE 16384u

/*
 * A new picture filled with one colour.
 *
 * out     receives it, to release with fct_image_free; NULL on failure.
 *         Not NULL.
 * width, height  1 .. FCT_IMAGE_MAX_SIDE (else FCT_ERR_INVALID).
 * bg      3 bytes RGB; NULL is white.
 * Returns 0, FCT_ERR_INVALID or FCT_ERR_NOMEM.
 */
int fct_image_new(fct_image **out, uint32_t width, uint32_t height, const uint8_t bg[3]);

/* Release a picture.  img may be NULL. */
void fct_image_free(fct_image *img);

/* The 3 bytes of pixel (x, y) of img (not NULL), borrowed; no bounds
 * check. */
static inline uint8_t *fct_image_px(const fct_image *img, uint32_t x, uint32_t y)
{
    return img->rgb + 3 * ((size_t)y * img->width + x);
}

/* Fill the rectangle [x, x+w) x [y, y+h), clipped to img (not NULL), with
 * rgb (3 bytes, not NULL).  Any ints: the ends are computed without
 * overflow (x + w may pass INT_MAX), and w <= 0 or h <= 0 fills nothing. */
void fct_image_fill_rect(fct_image *img, int x, int y, int w, int h, const uint8_t rgb[3]);

/* Copy src into dst (neither NULL) with its top-left corner at (x, y),
 * clipped to dst.  Any int offset is valid (clipped without overflow; one
 * far off the picture copies nothing).  src may be dst: the copy reads the
 * picture as it was. */
void fct_image_blit(fct_image *dst, const fct_image *src, int x, int y);

/* Write img (not NULL) as an 8-bit RGB PNG file at path ("-": standard
 * output; not NULL).  Returns 0, FCT_ERR_IO naming the file, or
 * FCT_ERR_NOMEM. */
int fct_image_write_png(const char *path, const fct_image *img);

/*
 * Encode a picture as PNG in memory (for data URIs and tests).
 *
 * buf  receives the bytes, to release with free(); NULL on failure.  Not
 *      NULL.
 * len  receives their count; not NULL.
 * img  not NULL.
 * Returns 0, FCT_ERR_NOMEM or FCT_ERR_IO (the encoder failed).
 */
int fct_image_png_memory(uint8_t **buf, size_t *len, const fct_image *img);

/*
 * Decode an 8-bit or 16-bit PNG (grey, RGB, with or without alpha, palette;
 * alpha is composited over white) into a new RGB picture.
 *
 * out   receives it, to release with fct_image_free; NULL on failure.  Not
 *       NULL.
 * path  NULL or "" is FCT_ERR_INVALID.
 * Returns 0, FCT_ERR_INVALID, FCT_ERR_IO, FCT_ERR_PARSE (not a PNG),
 * FCT_ERR_UNSUPPORTED (a layout outside those above), FCT_ERR_INVALID
 * (sides over FCT_IMAGE_MAX_SIDE) or FCT_ERR_NOMEM.
 */
int fct_image_read_png(fct_image **out, const char *path);

/* ---- Text: a built-in 5x7 bitmap font (printable ASCII) ------------------ */

/* The width and height in pixels of `text` (not NULL) drawn at integer
 * `scale` (>= 1): every glyph cell is 6 x 8 units (5 x 7 ink, one unit of
 * spacing); '\n' starts a new line.  A size over INT_MAX is given as
 * INT_MAX (computed without overflow for any scale and length).  w and h
 * may be NULL. */
void fct_image_text_size(int *w, int *h, const char *text, int scale);

/* Draw `text` (not NULL) into img (not NULL) with its top-left corner at
 * (x, y) in colour rgb (3 bytes), clipped to the image (any int x, y and
 * scale; positions are computed without overflow).  Characters outside
 * printable ASCII are drawn as '?'. */
void fct_image_text_draw(fct_image *img, int x, int y, const char *text, int scale,
                         const uint8_t rgb[3]);

/* ---- Rendering meshes and polygonizations -------------------------------- */

/*
 * Orthographic views.  The model's +y is up in front, side and iso views.
 *   front: seen from +z (screen right = +x)
 *   side:  seen from +x (screen right = -z)
 *   top:   seen from +y (screen right = +x, screen up = -z)
 *   iso:   seen from (1, 1, 1) (right = (1, 0, -1) / sqrt 2)
 */
typedef enum fct_render_view {
    FCT_RENDER_VIEW_ISO = 0,
    FCT_RENDER_VIEW_FRONT,
    FCT_RENDER_VIEW_SIDE,
    FCT_RENDER_VIEW_TOP
} fct_render_view;

/* The view named "iso", "front", "side" or "top" (name not NULL) into *out
 * (not NULL).  Returns 0, or FCT_ERR_INVALID naming the views. */
int fct_render_view_parse(fct_render_view *out, const char *name);
/* The view's constant name ("?" for an unknown value). */
const char *fct_render_view_name(fct_render_view v);

/* What fct_render_poly draws into the image. */
typedef enum fct_render_show {
    FCT_RENDER_SHOW_POLY = 0,     /* the polygonization */
    FCT_RENDER_SHOW_ORIGINAL = 1, /* the input mesh in grey */
    FCT_RENDER_SHOW_BOTH = 2      /* input left half, polygonization right half, same framing */
} fct_render_show;

typedef struct fct_render_opts {
    fct_render_view view;
    fct_render_show show;  /* fct_render_poly only */
    int supersample;       /* 1 .. 4: render at s x s and box-filter (anti-aliasing);
                              lowered for pictures over 64 M samples */
    double margin;         /* blank border, fraction of the smaller side (0.05) */
    double line_width;     /* boundary lines, output pixels (1.5); 0 = none.  Thinned
                              (to 0.35 at least) where polygons are small, left out
                              where they are under ~2.5 pixels across */
    double ambient;        /* ambient share of the shading, 0 .. 1 (0.35) */
    double light[3];       /* direction toward the light in camera terms: x right,
                              y up, z toward the viewer (-0.4, 0.6, 0.7); need not
                              be unit */
    uint8_t background[3]; /* (255, 255, 255) */
    uint8_t base_color[3]; /* the input mesh (190, 190, 190) */
    uint8_t line_color[3]; /* boundaries (25, 25, 25) */
    int face_colors;       /* fct_render_mesh: use mesh->face_colors when present (1) */
    int face_edges;        /* fct_render_mesh: outline every input face (0) */
} fct_render_opts;

/* The defaults in the comments above (iso view) into *o (not NULL). */
void fct_render_opts_default(fct_render_opts *o);

/* The colour of region `r` into rgb (3 bytes, not NULL): hues spaced by the
 * golden ratio, so neighbouring ids differ clearly; the same r, the same
 * colour. */
void fct_render_region_color(uint8_t rgb[3], uint32_t r);

/*
 * Draw a mesh into the whole of a picture (cleared to the background
 * first): fitted to the projection of the vertices that triangles use,
 * flat-shaded: colour * (ambient + (1 - ambient) max(0, n.L)) with n the
 * unit triangle normal turned toward the viewer (orientation does not
 * matter) and L the unit opts->light (by default over the viewer's left
 * shoulder).  Triangles take mesh->face_colors of their input face when
 * opts->face_colors is set and the mesh has colours, else base_color.
 * With opts->face_edges the outline of every input face is drawn as lines
 * (a polygon mesh then shows its polygons).
 *
 * img   the picture, drawn into; not NULL.
 * m     NULL or without positions is FCT_ERR_INVALID.
 * opts  NULL: fct_render_opts_default.
 * Returns 0, FCT_ERR_INVALID or FCT_ERR_NOMEM.  Cost: O(triangles + pixels
 * * supersample^2).
 */
int fct_render_mesh(fct_image *img, const fct_mesh *m, const fct_render_opts *opts);

/*
 * Draw a polygonization of a mesh: each input triangle is filled in the
 * colour of its region and shaded by its own normal at the original
 * positions, which is exact; the polygons' boundary loops are drawn as
 * lines through the original positions of their vertices
 * (v->vertex_source), depth-tested with a small bias.  opts->show selects
 * the polygonization, the input, or both side by side.
 *
 * img   the picture, drawn into; not NULL.
 * m     NULL is FCT_ERR_INVALID.
 * v     the view of a polygonization of m (v->tri_region must cover
 *       m->n_triangles, else FCT_ERR_INVALID); not NULL.
 * opts  NULL: fct_render_opts_default.
 * Returns 0, FCT_ERR_INVALID or FCT_ERR_NOMEM.  Cost: as fct_render_mesh,
 * plus the loops' lines.
 */
int fct_render_poly(fct_image *img, const fct_mesh *m, const fct_poly_view *v,
                    const fct_render_opts *opts);

/*
 * Draw the polygonization (v non-NULL) or the mesh into a new width x
 * height picture and encode it as PNG in memory, for HTML cards.
 *
 * png, len   receive the bytes (to release with free(); NULL on failure)
 *            and their count; not NULL.
 * m, v, opts as for fct_render_poly (v NULL: fct_render_mesh).
 * Returns 0, FCT_ERR_INVALID or FCT_ERR_NOMEM.
 */
int fct_render_png_memory(uint8_t **png, size_t *len, const fct_mesh *m, const fct_poly_view *v,
                          uint32_t width, uint32_t height, const fct_render_opts *opts);

/*
 * Read a mesh file, polygonize it and draw it as a PNG in memory, for the
 * cards of stored models in HTML pages.
 *
 * png, len  receive the bytes (to release with free(); NULL on failure) and
 *           their count; not NULL.
 * rep       receives the polygonization's measures, for a caption; may be
 *           NULL.
 * path      the mesh file; not NULL.
 * eps       the threshold (the paper's rules otherwise); NAN draws the
 *           input in grey instead.
 * opts      NULL: fct_render_opts_default.
 * Returns 0, or the errors of fct_mesh_read, fct_poly_new and the drawing.
 * Cost: reading, an O(n) polygonization and a render.
 */
int fct_render_file_png(uint8_t **png, size_t *len, fct_poly_report *rep, const char *path,
                        double eps, uint32_t width, uint32_t height, const fct_render_opts *opts);

/*
 * Compose pictures into a grid with a caption under each and an optional
 * title line above; cells as large as the largest picture.
 *
 * out         receives the grid, to release with fct_image_free; NULL on
 *             failure.  Not NULL.
 * imgs        n pictures; NULL, or a NULL picture, is FCT_ERR_INVALID.
 * captions    n captions (may contain '\n'); the array and any entry may be
 *             NULL.
 * cols        pictures per row; 0: all in one row.
 * pad         pixels between cells.
 * text_scale  integer scale of the captions and title (>= 1).
 * title       may be NULL.
 * bg          3 bytes RGB; NULL is white.
 * Returns 0; FCT_ERR_INVALID when n is 0 or a picture is missing;
 * FCT_ERR_LIMIT when the grid would be over FCT_IMAGE_MAX_SIDE on a side,
 * as a large pad or text_scale (with a caption or title to draw) makes it;
 * FCT_ERR_NOMEM.
 */
int fct_image_grid(fct_image **out, const fct_image *const *imgs, const char *const *captions,
                   uint32_t n, uint32_t cols, int pad, int text_scale, const char *title,
                   const uint8_t bg[3]);

/*
 * Write an SVG picture of a mesh (every triangle, grey) or of a
 * polygonization (one <path> per region through its loops at the final
 * vertex positions, holes cut by the even-odd rule, boundary stroked):
 * elements sorted back to front by centroid depth (painter's algorithm, so
 * deeply interlocking shapes can show errors), flat-shaded as in
 * fct_render_mesh, width x height user units.
 *
 * fp    the stream, not closed; not NULL.
 * m     NULL or without positions is FCT_ERR_INVALID.
 * v     the polygonization's view; NULL draws the mesh.
 * opts  NULL: fct_render_opts_default.
 * Returns 0, FCT_ERR_INVALID, FCT_ERR_NOMEM, or FCT_ERR_IO when writing
 * failed.  Cost: O(n log n) for the depth sort.
 */
int fct_render_svg(FILE *fp, const fct_mesh *m, const fct_poly_view *v, uint32_t width,
                   uint32_t height, const fct_render_opts *opts);

/* ---- Line plots (SVG) ---------------------------------------------------- */

/* One line of a plot: n points (x[i], y[i]); points with a non-finite
 * coordinate are skipped and break the line. */
typedef struct fct_plot_series {
    const char *name; /* legend entry; NULL = none */
    uint32_t n;
    const double *x, *y;
} fct_plot_series;

/* One set of axes. */
typedef struct fct_plot_panel {
    const char *title, *xlabel, *ylabel; /* each may be NULL */
    const fct_plot_series *series;
    uint32_t n_series;
    int x_reverse;   /* x grows to the left (eps from 1 down, as in the paper) */
    int y_from_zero; /* include 0 in the y range */
} fct_plot_panel;

/*
 * Write an SVG of line plots, the panels side by side: axes with "nice"
 * ticks (1, 2, 5 x 10^k) and grid lines, a line with markers per series in
 * a fixed palette, a legend when a panel has named series.
 *
 * fp        the stream, not closed; not NULL.
 * title     the overall title; may be NULL.
 * panels    n_panels panels; not NULL.
 * panel_w, panel_h  each panel's size in user units; 0 is 420 x 320.
 * Returns 0, FCT_ERR_INVALID when no panel has a finite point, or
 * FCT_ERR_IO when writing failed.
 */
int fct_plot_svg(FILE *fp, const char *title, const fct_plot_panel *panels, uint32_t n_panels,
                 uint32_t panel_w, uint32_t panel_h);

/* The paper's Figs. 2-4 for one model: compression (eq. 2), |%dA| and |%dV|
 * against eps (x decreasing to the right as in the paper), three panels in
 * one SVG to fp (not NULL).  eps, compression and dA hold n values (not
 * NULL); dV may be NULL or hold NaN (open meshes); title may be NULL.
 * Returns as fct_plot_svg. */
int fct_plot_sweep_svg(FILE *fp, const char *title, uint32_t n, const double *eps,
                       const double *compression, const double *dA, const double *dV);

/* The same for several models in one figure, as the paper draws it: one
 * series per model named names[k] (names may be NULL), all at the same n
 * thresholds; compression, dA and dV hold n_models * n values, model k's
 * at [k * n, (k + 1) * n).  dV may be NULL.  Returns as fct_plot_svg. */
int fct_plot_sweep_models_svg(FILE *fp, const char *title, uint32_t n_models,
                              const char *const *names, uint32_t n, const double *eps,
                              const double *compression, const double *dA, const double *dV);

/* The paper's Fig. 5: run time (n seconds, plotted in ms) against faces (n
 * counts), to fp (not NULL); title may be NULL.  Returns as fct_plot_svg. */
int fct_plot_time_svg(FILE *fp, const char *title, uint32_t n, const double *faces,
                      const double *seconds);

/* ---- HTML pages (self-contained: CSS inline, images as data URIs) -------- */

/* One picture with its facts.  Every pointer may be NULL (then the field is
 * not shown); rank <= 0 and a NaN distance are not shown either. */
typedef struct fct_html_card {
    const uint8_t *png; /* PNG bytes, embedded as data:image/png;base64 */
    size_t png_len;
    int rank;
    double distance;
    const char *label;
    const char *path;
    const char *note; /* one extra line (e.g. "#P=52 C=0.61") */
} fct_html_card;

/*
 * The building blocks of a page, written in order to fp (not NULL): begin
 * (doctype, CSS, <h1>title</h1> and an optional subtitle paragraph), any
 * sections, end.  Text is HTML-escaped (NULL text is empty).  The stream's
 * error state is reported by fct_html_end.
 */
void fct_html_begin(FILE *fp, const char *title, const char *subtitle);

/* A section heading. */
void fct_html_heading(FILE *fp, const char *text);

/* A row of n cards (cards may be NULL when n is 0); highlight_label
 * non-NULL marks cards whose label equals it as hits (green) and others as
 * misses (red). */
void fct_html_cards(FILE *fp, const fct_html_card *cards, uint32_t n, const char *highlight_label);
/* A table: n_cols column names, n_rows * n_cols cell texts (row-major;
 * NULL cells are empty). */
void fct_html_table(FILE *fp, uint32_t n_cols, const char *const *col_names, uint32_t n_rows,
                    const char *const *cells);
/* Raw markup (an inline <svg>, for instance), written as is; NULL writes
 * nothing. */
void fct_html_raw(FILE *fp, const char *markup);
/* Close the page and flush fp.  Returns 0, or FCT_ERR_IO when writing to fp
 * failed at any point. */
int fct_html_end(FILE *fp);

/* The query page, whole, to fp (not NULL): the query model's card (may be
 * NULL) in a header, then its n nearest models as cards (results NULL only
 * with n 0: FCT_ERR_INVALID), hits and misses marked by label when the
 * query has one.  Returns 0, FCT_ERR_INVALID or FCT_ERR_IO. */
int fct_html_results_write(FILE *fp, const char *title, const fct_html_card *query,
                           const fct_html_card *results, uint32_t n);

/* One query row of the eval page. */
typedef struct fct_html_row {
    const char *heading; /* e.g. the class name */
    const fct_html_card *query;
    const fct_html_card *results;
    uint32_t n_results;
} fct_html_row;

/* The eval page, whole, to fp (not NULL): a table (see fct_html_table) then
 * n_rows query rows (rows NULL only with n_rows 0: FCT_ERR_INVALID).
 * Returns 0, FCT_ERR_INVALID or FCT_ERR_IO. */
int fct_html_eval_write(FILE *fp, const char *title, uint32_t n_cols, const char *const *col_names,
                        uint32_t n_table_rows, const char *const *cells, const fct_html_row *rows,
                        uint32_t n_rows);

#ifdef __cplusplus
}
#endif
#endif /* FACET_RENDER_H */
