/* desc_internal.h - helpers shared by the descriptor module's sources only. */
#ifndef FACET_DESC_INTERNAL_H
#define FACET_DESC_INTERNAL_H

#include "facet_descriptor.h"

/* Dimension of the D2 histogram and of the poly blocks under p. */
uint32_t fcti_d2_dim(const fct_desc_params *p);
uint32_t fcti_poly_dim(const fct_desc_params *p);

/* Compute the D2 histogram (fcti_d2_dim floats) of in->mesh into out. */
int fcti_d2_compute(float *out, const fct_desc_params *p, const fct_desc_input *in);

/* Does the poly descriptor polygonize the mesh itself under p (smoothing,
 * the mean rule or a Taubin copy) rather than read in->poly? */
int fcti_poly_own(const fct_desc_params *p);

/* Compute the poly blocks (fcti_poly_dim floats) into out. */
int fcti_poly_compute(float *out, const fct_desc_params *p, const fct_desc_input *in);

/* Layout of the poly blocks within one eps: writes up to cap block lengths
 * and names, returns the number of blocks (bench_descriptor --tune). */
uint32_t fcti_poly_blocks(uint32_t *len, const char **name, uint32_t cap);

/* Area of triangle t of m with its coordinates multiplied by sc (a power
 * of two from fcti_mesh_scale, so the result is the true area times sc^2
 * to the bit); its centroid, times sc, into centroid[3] when not NULL. */
double fcti_tri_area(double centroid[3], const fct_mesh *m, uint32_t t, double sc);

/* A power of two 2^-k that brings m's largest |coordinate| into [0.5, 1)
 * (1 for an all-zero mesh).  Products of four coordinates (second moments
 * of area, squared cross products) overflow or underflow double within
 * the range the engine accepts (FCT_COORD_MAX, FCT_EXTENT_MIN); taken in
 * units of this scale they do not, and since scaling by a power of two is
 * exact, every scale-free result keeps its bits.  O(vertices). */
double fcti_mesh_scale(const fct_mesh *m);

typedef struct fcti_area_idx {
    double a;   /* region area */
    uint32_t r; /* region id */
} fcti_area_idx;

/* The regions of v, malloc'ed (the caller frees), the first min(top, R) in
 * decreasing order of area (ties by id) and the others after them in no
 * particular (but deterministic) order; their total area in *total (may be
 * NULL).  NULL with the message set when out of memory.  O(R + top log top)
 * expected; top >= R sorts all, O(R log R). */
fcti_area_idx *fcti_regions_by_area(double *total, const fct_poly_view *v, uint32_t top);

/* Perimeter, n_vertices, compactness and elongation of region r of v into s
 * (s->area must be set).  O(loop vertices). */
void fcti_region_shape(fct_sig_polygon *s, const fct_poly_view *v, uint32_t r);

/* Add weight w, spread linearly between the two nearest bin centres, to a
 * histogram of n bins covering [lo, hi) (values outside go to the end bins). */
void fcti_hist_add(double *h, uint32_t n, double lo, double hi, double x, double w);

/* Scale h[0..n) so its entries sum to `total` (left unchanged when it sums to 0). */
void fcti_normalize(double *h, uint32_t n, double total);

#endif
