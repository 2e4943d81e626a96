/*
 * facet_engine.h - the one public header of facetdb's engine.
 *
 * The engine reads and writes triangle/polygon meshes, builds a half-edge
 * (DCEL) view of them, checks them, and polygonizes them as in Saha & Biswas,
 * "Polygonization of 3D Objects using Norm Similarity".  It knows nothing of
 * SQLite, FLANN or the command line; it reads util's header (status codes,
 * errors, allocation) only.
 *
 * Conventions are facet_util.h's (0 or a negative fct_status, what is
 * written first, _new/_free, borrowed accessors), and every function is
 * reentrant: no globals, so models can be processed on all cores at once
 * (one object per thread, or shared read-only).  Indices are 32-bit;
 * FCT_NONE marks "no index".
 */
#ifndef FACET_ENGINE_H
#define FACET_ENGINE_H

#include "facet_util.h"

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FCT_NONE UINT32_MAX

/* ---- Meshes -------------------------------------------------------------- */

/*
 * A mesh as read from a file: vertex positions, the input faces (polygons of
 * any size) and their triangulation for the engine.  Struct of arrays with
 * 32-bit indices.  Fields are public for speed; treat them as read-only
 * unless you own the mesh, and build meshes with fct_mesh_new_* only.
 *
 * When every input face is a triangle, face_offsets, face_indices and
 * tri_face are NULL: face f is triangle f.  Otherwise face f has vertices
 * face_indices[face_offsets[f] .. face_offsets[f+1]) and triangle t came from
 * input face tri_face[t].
 */
typedef struct fct_mesh {
    uint32_t n_vertices;
    uint32_t n_faces;         /* input faces (polygons) */
    uint32_t n_triangles;     /* triangles after splitting polygons */
    double *positions;        /* 3 * n_vertices: x, y, z */
    uint32_t *triangles;      /* 3 * n_triangles vertex indices, counter-clockwise */
    uint32_t *tri_face;       /* n_triangles, or NULL (identity) */
    uint32_t *face_offsets;   /* n_faces + 1, or NULL (all triangles) */
    uint32_t *face_indices;   /* face_offsets[n_faces], or NULL */
    uint8_t *face_colors;     /* 4 * n_faces RGBA, or NULL */
    uint32_t n_dropped_faces; /* input faces with < 3 distinct vertices, not triangulated */
} fct_mesh;

/*
 * The coordinates facetdb computes with.  Within them every area, volume
 * and descriptor is right wherever it is representable: products of up to
 * three coordinates (volumes, 1e300 at most) stay finite, and where a
 * computation takes fourth powers (squared cross products, second moments
 * of area, the degeneracy test) it works in units of a power of two near
 * the size at hand, which is exact, so scale-free results keep their bits
 * (a mesh scaled by 2^320 or 2^-320 gets the descriptors of the original,
 * bit for bit).  Readers and fct_mesh_new_copy refuse a coordinate that is
 * not finite or has |x| > FCT_COORD_MAX, and a mesh whose vertices span
 * more than 0 but less than FCT_EXTENT_MIN along every axis.  Real meshes
 * lie far inside (a binary STL's floats cannot exceed 3.4e38).
 */
#define FCT_COORD_MAX 1e100
#define FCT_EXTENT_MIN 1e-100

/*
 * Check that n vertices are coordinates facetdb computes with
 * (FCT_COORD_MAX, FCT_EXTENT_MIN).
 *
 * positions  3 * n doubles; may be NULL only when n is 0.
 * Returns 0, or FCT_ERR_INVALID with a message naming the first vertex out
 * of range, or the extent.  Cost: O(n), one sequential pass.
 */
int fct_mesh_check_range(const double *positions, uint32_t n);

/*
 * Build a mesh by copying arrays.  Polygons are split into triangles (ear
 * clipping in the polygon's best-fit projection, so non-convex faces stay
 * inside their outline); a face repeating a vertex is kept for writing but
 * not triangulated (n_dropped_faces).
 *
 * out         receives the mesh, to release with fct_mesh_free; NULL on
 *             failure.  Not NULL.
 * positions   3 * n_vertices doubles, copied; may be NULL when n_vertices is 0.
 * face_sizes  n_faces vertex counts, copied; NULL when every face is a
 *             triangle.
 * indices     3 * n_faces vertex indices when face_sizes is NULL, else
 *             sum(face_sizes); copied.
 * colors      4 * n_faces RGBA bytes, copied; may be NULL.
 * Returns 0; FCT_ERR_INVALID naming the face when an index is out of range,
 * or the vertex when a coordinate is (fct_mesh_check_range); FCT_ERR_LIMIT
 * or FCT_ERR_NOMEM.  Cost: O(n), plus ear clipping of non-convex polygons
 * (quadratic in a polygon's size at worst).
 */
int fct_mesh_new_copy(fct_mesh **out, uint32_t n_vertices, const double *positions,
                      uint32_t n_faces, const uint32_t *face_sizes, const uint32_t *indices,
                      const uint8_t *colors);

/* Release a mesh and its arrays.  m may be NULL. */
void fct_mesh_free(fct_mesh *m);

/* Number of vertices of input face f (< m->n_faces) of m (not NULL). */
static inline uint32_t fct_mesh_face_size(const fct_mesh *m, uint32_t f)
{
    return m->face_offsets ? m->face_offsets[f + 1] - m->face_offsets[f] : 3u;
}
/* The vertex indices of input face f (fct_mesh_face_size of them),
 * borrowed from m. */
static inline const uint32_t *fct_mesh_face_verts(const fct_mesh *m, uint32_t f)
{
    return m->face_offsets ? m->face_indices + m->face_offsets[f] : m->triangles + 3u * f;
}
/* The input face triangle t (< m->n_triangles) came from. */
static inline uint32_t fct_mesh_tri_face(const fct_mesh *m, uint32_t t)
{
    return m->tri_face ? m->tri_face[t] : t;
}

/*
 * Axis-aligned bounding box of the vertices that triangles use (all
 * vertices when no triangle does; zeros for a mesh without vertices).
 *
 * lo, hi  receive 3 doubles each; not NULL.
 * m       not NULL.
 * Cost: O(triangles).
 */
void fct_mesh_bbox(double lo[3], double hi[3], const fct_mesh *m);

/*
 * Surface area (sum of triangle areas) and signed enclosed volume
 * (divergence theorem over the triangles; meaningful for closed,
 * consistently oriented meshes).
 *
 * area, volume  receive them; either may be NULL.
 * m             not NULL.
 * Cost: O(triangles).
 */
void fct_mesh_area_volume(double *area, double *volume, const fct_mesh *m);

/*
 * Apply x' = s * R x + t to every vertex of m in place.  The result is not
 * checked: keep it inside FCT_COORD_MAX.
 *
 * m  the mesh, changed; not NULL.
 * R  row-major 3x3 matrix; NULL is the identity.
 * t  translation; NULL is none.
 */
void fct_mesh_transform(fct_mesh *m, const double R[9], double s, const double t[3]);

/* ---- Reading and writing mesh files -------------------------------------- */

typedef enum fct_format {
    FCT_FMT_AUTO = 0, /* by extension, then by content sniff */
    FCT_FMT_OFF,
    FCT_FMT_PLY,
    FCT_FMT_OBJ,
    FCT_FMT_STL
} fct_format;

/*
 * The format a file name's extension names (case-insensitive).
 *
 * path  may be NULL.
 * Returns the format, FCT_FMT_AUTO when the extension is none of facetdb's.
 */
fct_format fct_format_from_path(const char *path);

/*
 * The format the bytes of a file show (magic words, the binary STL size
 * rule).
 *
 * data  size bytes; may be NULL when size is 0.
 * Returns the format, FCT_FMT_AUTO when unrecognised.
 */
fct_format fct_format_sniff(const void *data, size_t size);

/* The format's constant lower-case name ("off", "ply", ..., "auto"). */
const char *fct_format_name(fct_format f);

/*
 * Read a mesh file.  STL vertices are welded by exact position.  Counts are
 * checked against the bytes left before anything is allocated.  Regular
 * files are memory-mapped and pages already parsed are released as reading
 * goes.  What each reader accepts is in docs/formats.md.
 *
 * out   receives the mesh, to release with fct_mesh_free; NULL on failure.
 *       Not NULL.
 * path  the file; "-" reads standard input.  NULL is FCT_ERR_INVALID.
 * fmt   FCT_FMT_AUTO picks the format by extension and falls back to
 *       sniffing the content when the extension is missing or disagrees.
 * Returns 0, or a status whose message names the file, the line (text) or
 * byte offset (binary) and the problem ("cannot read 'PATH': line N: ..."):
 * FCT_ERR_PARSE, FCT_ERR_LIMIT (a count beyond the bytes left),
 * FCT_ERR_EMPTY ("N vertices but no faces"), FCT_ERR_IO (a missing file or
 * a folder: "cannot open 'PATH': ..."), FCT_ERR_INVALID (coordinates out of
 * range), FCT_ERR_NOMEM.  Cost: O(file size).
 */
int fct_mesh_read(fct_mesh **out, const char *path, fct_format fmt);

/*
 * fct_mesh_read from memory (standard input, fuzzers).
 *
 * out   as for fct_mesh_read.
 * data  size bytes, not retained; NULL only with size 0 (FCT_ERR_EMPTY).
 * fmt   as for fct_mesh_read.
 * name  appears in messages and gives the format by extension when fmt is
 *       FCT_FMT_AUTO; may be NULL.
 * Returns as fct_mesh_read.  Cost: O(size).
 */
int fct_mesh_read_memory(fct_mesh **out, const void *data, size_t size, fct_format fmt,
                         const char *name);

typedef struct fct_mesh_write_opts {
    fct_format format; /* FCT_FMT_AUTO: by the path's extension (OFF if none) */
    int binary;        /* PLY: binary (float64 coordinates); STL: binary (float32) */
    int big_endian;    /* PLY binary only */
    int colors;        /* write face_colors when present */
} fct_mesh_write_opts;

/*
 * Write the mesh's input faces (n-gons, not the triangulation; STL gets the
 * triangulation).  Coordinates are written so that reading them back gives
 * the same doubles (ASCII uses the shortest of 15, 16 or 17 significant
 * digits that reads back exactly; binary PLY stores float64); binary STL
 * rounds them to float.  OBJ has no face colours.  A regular file is
 * written beside its path and renamed over it once complete, so on failure
 * an existing file is left as it was (its mode is kept; a symbolic link
 * keeps pointing to the new file); a device, FIFO or multiply linked file
 * is written in place and never removed.
 *
 * path  the file; "-" is standard output.  NULL is FCT_ERR_INVALID.
 * m     the mesh; NULL is FCT_ERR_INVALID.
 * opts  may be NULL: format by extension, ASCII, colours if present.
 * Returns 0; FCT_ERR_INVALID for an unknown format, or for binary STL with
 * coordinates beyond float range or every coordinate below FLT_MIN;
 * FCT_ERR_IO naming the file.  Cost: O(mesh size).
 */
int fct_mesh_write(const char *path, const fct_mesh *m, const fct_mesh_write_opts *opts);

/*
 * fct_mesh_write to an open stream, written in place.
 *
 * fp    the stream, not closed; not NULL.
 * name  used in messages; not NULL.
 * m, opts, returns: as for fct_mesh_write (opts' format FCT_FMT_AUTO is
 * taken from name).
 */
int fct_mesh_write_file(FILE *fp, const char *name, const fct_mesh *m,
                        const fct_mesh_write_opts *opts);

/* ---- Half-edge mesh (DCEL) and checks ------------------------------------ */

/*
 * Half-edges of triangle t are 3t, 3t+1, 3t+2; half-edge h runs from
 * triangles[h] to triangles[next(h)].  next, prev, origin and face are
 * arithmetic; only the twin is stored.  A border edge, and every half-edge of
 * a non-manifold edge (more than two half-edges, or two with the same
 * direction), has twin FCT_NONE: the mesh is cut there.
 */

/* The next, previous half-edge of h in its triangle, and that triangle. */
static inline uint32_t fct_halfedge_next(uint32_t h) { return h % 3u == 2u ? h - 2u : h + 1u; }
static inline uint32_t fct_halfedge_prev(uint32_t h) { return h % 3u == 0u ? h + 2u : h - 1u; }
static inline uint32_t fct_halfedge_face(uint32_t h) { return h / 3u; }

typedef struct fct_halfedge fct_halfedge;

/*
 * Build the half-edge structure of m's triangles: every half-edge's twin and
 * kind, the edge counts and the cut edges.
 *
 * out  receives it, to release with fct_halfedge_free; NULL on failure.
 *      NULL is FCT_ERR_INVALID.
 * m    not NULL (FCT_ERR_INVALID); borrowed: it must outlive the result and
 *      not change while it lives.
 * Returns 0, FCT_ERR_INVALID or FCT_ERR_NOMEM.  Cost: O(n) (counting sort
 * by the smaller vertex, then matching within buckets).
 */
int fct_halfedge_new(fct_halfedge **out, const fct_mesh *m);

/* Release the half-edge structure.  he may be NULL. */
void fct_halfedge_free(fct_halfedge *he);

/* The twin of every half-edge (3 * n_triangles; FCT_NONE where there is
 * none), borrowed from he (not NULL). */
const uint32_t *fct_halfedge_twins(const fct_halfedge *he);

/* The mesh he (not NULL) was built from, borrowed. */
const fct_mesh *fct_halfedge_mesh(const fct_halfedge *he);

/* The origin vertex of half-edge h of m (not NULL). */
static inline uint32_t fct_halfedge_origin(const fct_mesh *m, uint32_t h)
{
    return m->triangles[h];
}

/* What lies across a half-edge.  Only FCT_HALFEDGE_PAIRED half-edges have a twin. */
enum fct_halfedge_kind {
    FCT_HALFEDGE_PAIRED = 0,      /* the edge has exactly two half-edges, opposite directions */
    FCT_HALFEDGE_BORDER = 1,      /* the only half-edge on its edge */
    FCT_HALFEDGE_MISORIENTED = 2, /* two half-edges on the edge, same direction */
    FCT_HALFEDGE_NONMANIFOLD = 3  /* three or more half-edges on the edge */
};

/* The kind of every half-edge (3 * n_triangles bytes, enum
 * fct_halfedge_kind), borrowed from he (not NULL). */
const uint8_t *fct_halfedge_kinds(const fct_halfedge *he);

typedef struct fct_halfedge_counts {
    uint32_t edges;             /* undirected edges */
    uint32_t border_edges;      /* one half-edge */
    uint32_t misoriented_edges; /* two half-edges, same direction */
    uint32_t nonmanifold_edges; /* three or more half-edges */
} fct_halfedge_counts;

/* The edge counts found while building he (not NULL) into *c (not NULL).
 * Cost: O(1). */
void fct_halfedge_counts_get(fct_halfedge_counts *c, const fct_halfedge *he);

/*
 * The cut edges that hold more than one half-edge (misoriented pairs and
 * non-manifold edges), as groups: group g has half-edges
 * hes[offsets[g] .. offsets[g+1]), ascending.
 *
 * offsets, hes  receive the arrays, borrowed from he; either may be NULL.
 * he            not NULL.
 * Returns the number of groups.
 */
uint32_t fct_halfedge_cut_edges(const uint32_t **offsets, const uint32_t **hes,
                                const fct_halfedge *he);

typedef struct fct_mesh_check_report {
    uint32_t vertices, faces, triangles;
    uint32_t edges;                /* undirected edges */
    uint32_t border_edges;         /* edges with one incident triangle */
    uint32_t border_loops;         /* boundary cycles holding a border edge (per fan where
                                      loops touch at a vertex; docs/halfedge.md) */
    uint32_t nonmanifold_edges;    /* edges with more than two incident triangles */
    uint32_t nonmanifold_vertices; /* vertices whose incident triangles form > 1 fan
                                      through edges with two triangles */
    uint32_t degenerate_faces;     /* triangles of (relatively) zero area, plus input faces
                                      dropped for repeating a vertex (n_dropped_faces) */
    uint32_t duplicate_faces;      /* triangles with the same vertex set as an earlier one */
    uint32_t unused_vertices;
    uint32_t misoriented_edges; /* manifold edges whose two triangles traverse it the same way */
    uint32_t components;        /* triangles connected through shared edges (any) */
    int closed;                 /* no border, no non-manifold edge */
    int orientable;             /* consistent orientation exists for every component */
    int64_t euler;              /* V - E + F over used vertices */
    int genus;                  /* (2C - euler) / 2 when closed and orientable, else -1
                                   (summed over the components) */
    double bbox_lo[3], bbox_hi[3];
    double area;
    double volume; /* signed, when closed with no misoriented edge; NAN otherwise */
} fct_mesh_check_report;

/*
 * The facts and defects of a mesh (see the fields).
 *
 * rep  receives them; not NULL.
 * m    not NULL.
 * he   built from m; NULL or another mesh's is FCT_ERR_INVALID.
 * Returns 0, FCT_ERR_INVALID or FCT_ERR_NOMEM.  Cost: O(n) time; temporary
 * memory up to about 40 bytes per triangle.
 */
int fct_mesh_check(fct_mesh_check_report *rep, const fct_mesh *m, const fct_halfedge *he);

/*
 * Flip triangles so that every orientable component is consistently
 * oriented (the smaller side of each flips) and, when closed, outward
 * (positive volume).  Non-orientable components are left as they are.
 * Input polygon faces are reversed with their triangles (first vertex
 * kept).  Any fct_halfedge built from m must be rebuilt afterwards.
 *
 * n_flipped  receives the number of triangles flipped; may be NULL.
 * m          the mesh, changed; NULL is FCT_ERR_INVALID.
 * Returns 0, FCT_ERR_INVALID or FCT_ERR_NOMEM.  Cost: O(n).
 */
int fct_mesh_orient(uint32_t *n_flipped, fct_mesh *m);

/* ---- Polygonization (Saha & Biswas, Algorithm 1, and better) ------------- */

typedef enum fct_grow_rule {
    FCT_GROW_BASE = 0, /* compare with the region's base face (paper) */
    FCT_GROW_MEAN = 1  /* compare with the region's running area-weighted mean normal */
} fct_grow_rule;

typedef enum fct_place_rule {
    FCT_PLACE_AVERAGE = 0, /* mean of the vertex's projections on its regions' planes (paper) */
    FCT_PLACE_LSQ = 1      /* point nearest to all its regions' planes, regularised */
} fct_place_rule;

typedef struct fct_poly_opts {
    double eps; /* merge when cos(angle) >= eps; 1.0 = exactly coplanar (few ulps) */
    fct_grow_rule rule;
    double dist;       /* > 0: every region vertex within dist of the region's plane */
    int dist_relative; /* dist is a fraction of the bounding-box diagonal */
    fct_place_rule place;
    double lsq_weight;  /* FCT_PLACE_LSQ: weight of the pull toward the average */
    int smooth_normals; /* iterations of normal filtering before growth (0 = paper) */
    int float_bytes;    /* eq. 2 sizes: bytes per coordinate (4) */
    int int_bytes;      /* bytes per index (2) */
} fct_poly_opts;

/*
 * The paper's defaults into *o (not NULL): eps 0.985, base-face rule, no
 * distance bound, averaging, no smoothing, 4-byte floats and 2-byte
 * integers (lsq_weight 0.1 for FCT_PLACE_LSQ).  docs/polygonization.md
 * describes every option.
 */
void fct_poly_opts_default(fct_poly_opts *o);

typedef struct fct_polygonization fct_polygonization;

/*
 * Polygonize: grow regions breadth-first from the first face without a
 * region (face order, deterministic), find each region's boundary loops,
 * fit a total-least-squares plane per region and place the boundary
 * vertices.
 *
 * out   receives the polygonization, to release with fct_poly_free; NULL
 *       on failure.  NULL is FCT_ERR_INVALID.
 * m     the mesh; borrowed, must outlive the result.  NULL is
 *       FCT_ERR_INVALID.
 * he    built from m; borrowed, must outlive the result.  NULL or another
 *       mesh's is FCT_ERR_INVALID.
 * opts  may be NULL (fct_poly_opts_default); values out of their ranges
 *       are FCT_ERR_INVALID naming the option.
 * Returns 0, FCT_ERR_INVALID or FCT_ERR_NOMEM.  Cost: O(n) time and memory.
 */
int fct_poly_new(fct_polygonization **out, const fct_mesh *m, const fct_halfedge *he,
                 const fct_poly_opts *opts);

/* Release a polygonization.  p may be NULL. */
void fct_poly_free(fct_polygonization *p);

/*
 * Read-only view of a polygonization; all pointers borrowed from `p`.
 * Region r owns loops region_loops[r] .. region_loops[r+1]); the first is
 * its outer loop (largest projected area), the others holes.  Loop l has
 * output vertices loop_verts[loop_offsets[l] .. loop_offsets[l+1]), in the
 * region's counter-clockwise order seen from its normal.  A region with no
 * boundary (a closed piece) has no loops.  Every loop keeps its region on the
 * left: the outer loop runs counter-clockwise, holes clockwise, so summing
 * loop vector areas subtracts the holes.  A loop may pass a vertex twice
 * where the region touches itself (docs/polygonization.md).
 */
typedef struct fct_poly_view {
    uint32_t n_regions;
    uint32_t n_loops;
    uint32_t polygon_space;             /* P_s: loop_offsets[n_loops] */
    uint32_t n_vertices;                /* output vertices (#v) */
    uint32_t n_triangles;               /* input triangles */
    const uint32_t *tri_region;         /* n_triangles: region of each input triangle */
    const uint32_t *region_base;        /* n_regions: base (first) triangle of each region */
    const uint32_t *region_size;        /* n_regions: triangles in each region */
    const uint32_t *region_loops;       /* n_regions + 1 offsets into loops */
    const uint32_t *loop_offsets;       /* n_loops + 1 offsets into loop_verts */
    const uint32_t *loop_verts;         /* polygon_space output vertex ids */
    const double *vertices;             /* 3 * n_vertices final positions */
    const uint32_t *vertex_source;      /* n_vertices: input vertex of each output vertex */
    const double *plane;                /* 4 * n_regions: unit n and d with n.x + d = 0 */
    const double *area;                 /* n_regions: area of the region's input triangles */
    const double *normal;               /* 3 * n_regions: unit area-weighted mean normal */
    const double *centroid;             /* 3 * n_regions: area-weighted centroid */
    const uint32_t *region_tri_offsets; /* n_regions + 1 offsets into region_tris */
    const uint32_t *region_tris;        /* n_triangles: triangles grouped by region, BFS order */
    const double *poly_area;            /* n_regions: area of the output polygon (|vector area|,
                                           holes subtracted, final vertices; 0 without loops) */
    const double *poly_vecarea;         /* 3 * n_regions: vector area of the output polygon */
} fct_poly_view;

/* Fill *v (not NULL) with borrowed pointers into p (not NULL).  Cost:
 * O(1). */
void fct_poly_view_get(fct_poly_view *v, const fct_polygonization *p);

typedef struct fct_poly_report {
    double eps;
    uint32_t v_in, f_in; /* input vertices (used) and triangles */
    uint32_t v_out, n_polygons, polygon_space;
    uint32_t n_loops, n_holes;
    double area_in, area_out, dA_pct;       /* dA_pct signed: 100 (out - in) / in */
    double volume_in, volume_out, dV_pct;   /* volumes NAN when the input is not closed */
    double compression;                     /* eq. 2 with opts' float/int sizes */
    double plane_dist_max, plane_dist_mean; /* output vertices from their polygons' planes */
    uint32_t region_min, region_max, region_median; /* triangles per region */
    double region_mean;
    double t_grow, t_boundary, t_fit, t_place; /* seconds per phase */
    uint32_t n_regions;                        /* regions; n_polygons counts those with a loop */
    uint32_t n_closed_regions; /* regions with no boundary (closed flat pieces): no polygon */
    int input_closed;          /* every input half-edge has a twin */
    double lsq_weight;         /* opts used */
    int rule, place, smooth_normals;
    double dist; /* absolute distance bound used (0 = none) */
    /* The paper walks one loop per polygon from its anchor edge; counting
     * only each polygon's outer loop gives its P_s and #v more closely: */
    uint32_t polygon_space_outer; /* sum of outer-loop sizes */
    uint32_t v_out_outer;         /* distinct vertices on outer loops */
} fct_poly_report;

/* The mesh p (not NULL) was built from: what fct_poly_new was given,
 * borrowed. */
const fct_mesh *fct_poly_mesh(const fct_polygonization *p);

/* The options p (not NULL) was built with into *o (not NULL). */
void fct_poly_opts_get(fct_poly_opts *o, const fct_polygonization *p);

/*
 * The paper's measures and ours for a polygonization.  The area of the
 * result is the sum of the polygons' vector areas (holes subtracted), its
 * volume the divergence theorem over the polygons (docs/polygonization.md).
 *
 * rep  receives the measures; NULL is FCT_ERR_INVALID.
 * p    NULL is FCT_ERR_INVALID.
 * Returns 0, FCT_ERR_INVALID or FCT_ERR_NOMEM.  Cost: O(n).
 */
int fct_poly_report_get(fct_poly_report *rep, const fct_polygonization *p);

enum {
    FCT_POLYMESH_BRIDGE = 0,      /* one n-gon per region; holes bridged to the outer loop */
    FCT_POLYMESH_TRIANGULATE = 1, /* ear-clipped triangles from boundary vertices only */
    FCT_POLYMESH_NGONS = 2        /* the n-gons of BRIDGE, not split into triangles */
};

/*
 * The polygonization as a mesh of its output vertices, for the writers.
 * Regions without loops give no face.  NGONS has the faces of BRIDGE but
 * no triangles (n_triangles 0 unless every face is a triangle), which is
 * all the OFF, OBJ and PLY writers read.
 *
 * out     receives the mesh, to release with fct_mesh_free; NULL on
 *         failure.  NULL is FCT_ERR_INVALID.
 * p       NULL is FCT_ERR_INVALID.
 * mode    FCT_POLYMESH_*; another value is FCT_ERR_INVALID.
 * colors  non-zero gives every polygon its own deterministic colour.
 * Returns 0, FCT_ERR_INVALID, FCT_ERR_LIMIT or FCT_ERR_NOMEM.  Cost: O(P_s)
 * plus the bridging of holes; BRIDGE and TRIANGULATE add ear clipping,
 * which grows quadratically with a polygon's size at worst.
 */
int fct_poly_to_mesh(fct_mesh **out, const fct_polygonization *p, int mode, int colors);

/* ---- Generated meshes (tests, samples, benchmarks) ----------------------- */

/* Every fct_gen_* makes a new mesh into *out (not NULL), to release with
 * fct_mesh_free (NULL on failure), and returns 0, FCT_ERR_INVALID (counts
 * out of range), FCT_ERR_LIMIT or FCT_ERR_NOMEM.  Cost: O(triangles made). */

/* Axis-aligned box [-sx/2,sx/2] x ... centred at the origin, each side split
 * into an n x n grid of quads, two triangles each: 12 n^2 triangles, closed
 * and outward-oriented. */
int fct_gen_box(fct_mesh **out, double sx, double sy, double sz, uint32_t n);

/* UV sphere of radius r with `stacks` (>= 2) and `slices` (>= 3): closed. */
int fct_gen_sphere(fct_mesh **out, double r, uint32_t stacks, uint32_t slices);

/* Closed cylinder along z, radius r, height h, `slices` around, `stacks`
 * rings along the side; caps are fans from a centre vertex. */
int fct_gen_cylinder(fct_mesh **out, double r, double h, uint32_t slices, uint32_t stacks);

/* Closed cone along z (apex at +h/2), base radius r, capped. */
int fct_gen_cone(fct_mesh **out, double r, double h, uint32_t slices, uint32_t stacks);

/* Torus around z: major radius R, minor r, nu x nv quads split: genus 1. */
int fct_gen_torus(fct_mesh **out, double R, double r, uint32_t nu, uint32_t nv);

/* Flat square [-1,1]^2 at z = 0 in an n x n grid with the cells inside
 * [-h,h]^2 removed (0 < h < 1): one border loop outside, one inside.
 * h <= 0 gives the plain plate. */
int fct_gen_plate_hole(fct_mesh **out, uint32_t n, double h);

/* Flat square [-1,1]^2 in an n x n grid whose cells inside [-h,h]^2 are
 * raised to a smooth bump of the given height: a plane with a bump. */
int fct_gen_plate_bump(fct_mesh **out, uint32_t n, double h, double height);

/*
 * Randomly permute the vertices and faces of m (not NULL; changed) and
 * rotate each face's vertex list, from `seed` (fct_rand_next): the shape is
 * unchanged, the same seed gives the same order.
 *
 * Returns 0 or FCT_ERR_NOMEM.  Cost: O(n).
 */
int fct_mesh_shuffle(fct_mesh *m, uint64_t seed);

/* The rotation by `angle` radians about `axis` (need not be unit; zero is
 * +z) into R (row-major, not NULL). */
void fct_rotation_axis_angle(double R[9], const double axis[3], double angle);

#ifdef __cplusplus
}
#endif
#endif /* FACET_ENGINE_H */
