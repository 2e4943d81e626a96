/* Pictures of mesh files in one call, for pages of stored models. */
#include "facet_render.h"

#include <math.h>
#include <stdlib.h>

int fct_render_file_png(uint8_t **png, size_t *len, fct_poly_report *rep, const char *path,
                        double eps, uint32_t width, uint32_t height, const fct_render_opts *opts)
{
    *png = NULL;
    *len = 0;
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    fct_polygonization *p = NULL;
    int rc = fct_mesh_read(&m, path, FCT_FMT_AUTO);
    if (rc) goto done;
    if (m->n_triangles == 0) {
        rc = fct_error_set(FCT_ERR_EMPTY, "cannot render '%s': no faces", path);
        goto done;
    }
    if (isnan(eps)) {
        rc = fct_render_png_memory(png, len, m, NULL, width, height, opts);
        goto done;
    }
    fct_poly_opts po;
    fct_poly_opts_default(&po);
    po.eps = eps;
    if ((rc = fct_halfedge_new(&he, m)) || (rc = fct_poly_new(&p, m, he, &po))) goto done;
    if (rep && (rc = fct_poly_report_get(rep, p))) goto done;
    fct_poly_view v;
    fct_poly_view_get(&v, p);
    rc = fct_render_png_memory(png, len, m, &v, width, height, opts);
done:
    fct_poly_free(p);
    fct_halfedge_free(he);
    fct_mesh_free(m);
    return rc;
}
