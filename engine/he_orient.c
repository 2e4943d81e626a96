/* fct_mesh_orient: consistent winding per component, outward when closed.
 *
 * The orientation classes (he_internal.h) say, for each triangle,
 * whether it agrees with its class's root.  In each consistent class the
 * smaller side is flipped (fewest changes; a tie keeps the root's side).
 * Then a class with no border and no non-manifold edge encloses a volume;
 * if that volume is negative the whole class is flipped.  Classes that
 * cannot be oriented (Moebius-like) are left as they are.
 */
#include "engine_internal.h"
#include "he_internal.h"

#include <string.h>

/* Reverse input face f in place, keeping its first vertex (so a fan from it
 * is still a fan): v0 v1 .. vk-1 -> v0 vk-1 .. v1. */
static void reverse_face(fct_mesh *m, uint32_t f)
{
    uint32_t *v = m->face_indices + m->face_offsets[f];
    uint32_t n = m->face_offsets[f + 1] - m->face_offsets[f];
    for (uint32_t i = 1, j = n - 1; i < j; i++, j--) {
        uint32_t t = v[i];
        v[i] = v[j];
        v[j] = t;
    }
}

/* The flips that make each consistent class agree on its smaller side:
 * flip[t] for every triangle.  count and vol are scratch of nt entries. */
static void smaller_side(uint8_t *flip, uint32_t *count, double *vol, uint32_t nt,
                         const uint32_t *root, const uint8_t *parity, const uint8_t *bad)
{
    /* count[r]: triangles of class r; vol[r] (before it holds volumes): how
     * many of them have parity 1. */
    for (uint32_t t = 0; t < nt; t++) {
        count[root[t]]++;
        vol[root[t]] += parity[t];
    }
    for (uint32_t t = 0; t < nt; t++) {
        uint32_t r = root[t];
        if (bad[r]) continue;
        /* Flip the parity-1 side unless it is the strict majority. */
        int flip_ones = 2.0 * vol[r] <= (double)count[r];
        flip[t] = (uint8_t)(flip_ones ? parity[t] : !parity[t]);
    }
    memset(vol, 0, nt * sizeof *vol);
}

/* Signed volume of each class after the flips, into vol[root], about the
 * bbox centre (translation-invariant when closed; the centre keeps it
 * accurate), and open[root] set for a class with a border or non-manifold
 * edge. */
static void class_volumes(double *vol, uint8_t *open, const fct_mesh *m, const fct_halfedge *he,
                          const uint32_t *root, const uint8_t *flip)
{
    const uint8_t *kind = fct_halfedge_kinds(he);
    double lo[3], hi[3], c[3];
    fct_mesh_bbox(lo, hi, m);
    for (int k = 0; k < 3; k++) c[k] = 0.5 * (lo[k] + hi[k]);
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        uint32_t r = root[t];
        const uint32_t *v = m->triangles + 3 * (size_t)t;
        for (int k = 0; k < 3; k++)
            if (kind[3 * (size_t)t + k] == FCT_HALFEDGE_BORDER ||
                kind[3 * (size_t)t + k] == FCT_HALFEDGE_NONMANIFOLD)
                open[r] = 1;
        const double *P = m->positions + 3 * (size_t)v[0], *Q = m->positions + 3 * (size_t)v[1],
                     *R = m->positions + 3 * (size_t)v[2];
        double p[3] = {P[0] - c[0], P[1] - c[1], P[2] - c[2]};
        double q[3] = {Q[0] - c[0], Q[1] - c[1], Q[2] - c[2]};
        double s[3] = {R[0] - c[0], R[1] - c[1], R[2] - c[2]};
        double d = p[0] * (q[1] * s[2] - q[2] * s[1]) + p[1] * (q[2] * s[0] - q[0] * s[2]) +
                   p[2] * (q[0] * s[1] - q[1] * s[0]);
        vol[r] += flip[t] ? -d : d;
    }
}

/* Apply the flips: swap two corners of each flipped triangle; reverse each
 * input polygon whose first triangle flipped.  Returns the number flipped. */
static uint32_t apply_flips(fct_mesh *m, const uint8_t *flip)
{
    uint32_t flipped = 0, nt = m->n_triangles;
    for (uint32_t t = 0; t < nt; t++) {
        if (!flip[t]) continue;
        uint32_t *v = m->triangles + 3 * (size_t)t;
        uint32_t x = v[1];
        v[1] = v[2];
        v[2] = x;
        flipped++;
    }
    if (m->face_offsets) {
        uint32_t prev_face = FCT_NONE;
        for (uint32_t t = 0; t < nt; t++) {
            uint32_t f = fct_mesh_tri_face(m, t);
            if (f == prev_face) continue;
            prev_face = f;
            if (flip[t]) reverse_face(m, f);
        }
    }
    return flipped;
}

int fct_mesh_orient(uint32_t *n_flipped, fct_mesh *m)
{
    int rc = FCT_OK;
    fct_halfedge *he = NULL;
    uint32_t *root = NULL, *count = NULL;
    uint8_t *parity = NULL, *bad = NULL, *open = NULL, *flip = NULL;
    double *vol = NULL;
    uint32_t flipped = 0;
    if (n_flipped) *n_flipped = 0;
    if (!m) return fct_error_set(FCT_ERR_INVALID, "orient: NULL mesh");
    const uint32_t nt = m->n_triangles;
    if (nt == 0) return FCT_OK;
    if ((rc = fct_halfedge_new(&he, m))) goto done;
    root = fct_malloc_array(nt, sizeof *root);
    count = fct_calloc_array(nt, sizeof *count);
    parity = fct_malloc_array(nt, 1);
    bad = fct_calloc_array(nt, 1);
    open = fct_calloc_array(nt, 1);
    flip = fct_calloc_array(nt, 1);
    vol = fct_calloc_array(nt, sizeof *vol);
    if (!root || !count || !parity || !bad || !open || !flip || !vol) {
        rc = FCT_ERR_NOMEM;
        goto done;
    }
    fcti_orientation_classes(root, parity, bad, m, he);
    smaller_side(flip, count, vol, nt, root, parity, bad);
    class_volumes(vol, open, m, he, root, flip);
    /* A closed class of negative volume faces inward: flip it whole. */
    for (uint32_t t = 0; t < nt; t++) {
        uint32_t r = root[t];
        if (!bad[r] && !open[r] && vol[r] < 0) flip[t] = !flip[t];
    }
    flipped = apply_flips(m, flip);
done:
    fct_halfedge_free(he);
    free(root);
    free(count);
    free(parity);
    free(bad);
    free(open);
    free(flip);
    free(vol);
    if (n_flipped && rc == FCT_OK) *n_flipped = flipped;
    return rc;
}
