/* Meshes as they come: every mesh of Debian's libcgal-demo data
 * set (data/meshes/, 143 files: degenerate, self-intersecting, non-manifold,
 * polygon and open ones) is read, checked and polygonized at the paper's
 * three thresholds.  Each file either succeeds or is refused with a message
 * naming it; no NaN may reach a report or an output vertex.
 *
 * The data comes from the package's tarball (FCT_CGAL_DATA_TAR, default
 * /usr/share/doc/libcgal-dev/data.tar.gz), extracted once under
 * FCT_TEST_TMP.  Skipped when the tarball is absent.  A summary line per
 * file goes to stderr (docs/halfedge.md lists the refused ones).
 */
#include "facet_engine.h"
#include "fct_test.h"

#include <dirent.h>
#include <sys/stat.h>

#define N_EXPECTED 143

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Extract data/meshes/ into tmp when not already there.  Returns the folder
 * or NULL (reason in why). */
static const char *meshes_dir(char *buf, size_t cap, const char **why)
{
    const char *tar = getenv("FCT_CGAL_DATA_TAR");
    if (!tar || !*tar) tar = "/usr/share/doc/libcgal-dev/data.tar.gz";
    struct stat st;
    char root[1024], cmd[8192];
    fct_t_tmp_path(root, sizeof root, "cgal_data");
    snprintf(buf, cap, "%s/data/meshes", root);
    snprintf(cmd, sizeof cmd, "%s/.extracted", root);
    if (stat(cmd, &st) == 0) return buf;
    if (stat(tar, &st) != 0) {
        *why = "libcgal-demo data tarball absent (apt-get install libcgal-demo)";
        return NULL;
    }
    snprintf(cmd, sizeof cmd,
             "mkdir -p '%s' && tar xzf '%s' -C '%s' data/meshes && touch '%s/.extracted'", root,
             tar, root, root);
    if (system(cmd) != 0) {
        *why = "cannot extract data/meshes from the libcgal-demo tarball";
        return NULL;
    }
    return buf;
}

static int finite3(const double *p) { return isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]); }

/* Polygonize at eps and check the result has no NaN.  Returns 0 when it
 * succeeded, 1 when refused with a message. */
static int polygonize_ok(const char *name, const fct_mesh *m, const fct_halfedge *he, double eps,
                         int closed)
{
    fct_poly_opts o;
    fct_poly_opts_default(&o);
    o.eps = eps;
    fct_polygonization *p = NULL;
    int rc = fct_poly_new(&p, m, he, &o);
    if (rc) {
        CHECK_MSG(p == NULL && *fct_last_error(), "%s: eps %.3f: failure without a message", name,
                  eps);
        fprintf(stderr, "  %s: eps %.3f refused: %s\n", name, eps, fct_last_error());
        return 1;
    }
    fct_poly_view v;
    fct_poly_view_get(&v, p);
    size_t bad = 0;
    for (uint32_t i = 0; i < v.n_vertices; i++) bad += !finite3(v.vertices + 3 * (size_t)i);
    CHECK_MSG(bad == 0, "%s: eps %.3f: %zu output vertices not finite", name, eps, bad);
    size_t out_of_range = 0;
    for (uint32_t t = 0; t < v.n_triangles; t++) out_of_range += v.tri_region[t] >= v.n_regions;
    CHECK_MSG(out_of_range == 0, "%s: eps %.3f: %zu triangles without a region", name, eps,
              out_of_range);
    CHECK_EQ_INT(v.n_triangles, m->n_triangles);
    for (uint32_t i = 0; i < v.polygon_space; i++)
        if (v.loop_verts[i] >= v.n_vertices) {
            CHECK_MSG(0, "%s: eps %.3f: loop vertex out of range", name, eps);
            break;
        }
    fct_poly_report r;
    CHECK_EQ_INT(fct_poly_report_get(&r, p), 0);
    CHECK_MSG(isfinite(r.area_in) && isfinite(r.area_out) && isfinite(r.compression) &&
                  isfinite(r.plane_dist_max) && isfinite(r.plane_dist_mean),
              "%s: eps %.3f: NaN in report (area %g %g, C %g, dist %g %g)", name, eps, r.area_in,
              r.area_out, r.compression, r.plane_dist_max, r.plane_dist_mean);
    if (closed)
        CHECK_MSG(isfinite(r.volume_in) && isfinite(r.volume_out), "%s: eps %.3f: volume %g %g",
                  name, eps, r.volume_in, r.volume_out);
    fct_poly_free(p);
    return 0;
}

static void test_cgal_meshes(void)
{
    char dir[4096];
    const char *why = NULL;
    if (!meshes_dir(dir, sizeof dir, &why)) FCT_SKIP(why);
    DIR *d = opendir(dir);
    CHECK_MSG(d != NULL, "cannot open %s", dir);
    if (!d) return;
    char *names[512];
    size_t n = 0;
    struct dirent *de;
    while ((de = readdir(d)) && n < 512)
        if (de->d_name[0] != '.') names[n++] = strdup(de->d_name);
    closedir(d);
    qsort(names, n, sizeof *names, cmp_str);
    CHECK_EQ_INT(n, N_EXPECTED);
    const int sanitized = getenv("FCT_SANITIZED") != NULL;
    static const double eps[3] = {0.985, 0.945, 0.905};
    size_t refused = 0, poly_refused = 0, closed = 0, checked = 0;
    double t0 = fct_time_now();
    for (size_t i = 0; i < n; i++) {
        char path[8192];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        fct_mesh *m = NULL;
        fct_halfedge *he = NULL;
        int rc = fct_mesh_read(&m, path, FCT_FMT_AUTO);
        if (rc) {
            refused++;
            CHECK_MSG(m == NULL, "%s", names[i]);
            CHECK_MSG(strstr(fct_last_error(), names[i]) != NULL,
                      "%s: message does not name the file: %s", names[i], fct_last_error());
            fprintf(stderr, "refused %s: %s\n", names[i], fct_last_error());
            free(names[i]);
            continue;
        }
        fct_mesh_check_report r;
        CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
        CHECK_EQ_INT(fct_mesh_check(&r, m, he), 0);
        checked++;
        closed += (size_t)r.closed;
        CHECK_MSG(isfinite(r.area) && finite3(r.bbox_lo) && finite3(r.bbox_hi),
                  "%s: area or bbox not finite", names[i]);
        CHECK_MSG(r.closed == (r.triangles > 0 && r.border_edges == 0 && r.nonmanifold_edges == 0),
                  "%s: closed", names[i]);
        CHECK_MSG(isnan(r.volume) == !(r.closed && r.misoriented_edges == 0), "%s: volume %g",
                  names[i], r.volume);
        CHECK_MSG(r.euler == (int64_t)(r.vertices - r.unused_vertices) - r.edges + r.triangles,
                  "%s: euler", names[i]);
        CHECK_MSG(r.components <= r.triangles && r.border_loops <= r.border_edges, "%s: counts",
                  names[i]);
        fprintf(stderr,
                "%-36s V %7u F %7u T %7u border %5u loops %4u nm-e %4u nm-v %4u degen %4u dup "
                "%4u unused %5u misor %4u comp %4u %s genus %d\n",
                names[i], r.vertices, r.faces, r.triangles, r.border_edges, r.border_loops,
                r.nonmanifold_edges, r.nonmanifold_vertices, r.degenerate_faces, r.duplicate_faces,
                r.unused_vertices, r.misoriented_edges, r.components, r.closed ? "closed" : "open",
                r.genus);
        /* Under sanitizers the biggest files take too long three times over. */
        int poly = !(sanitized && r.triangles > 60000);
        for (int k = 0; k < 3 && poly && r.triangles > 0; k++)
            poly_refused += (size_t)polygonize_ok(names[i], m, he, eps[k],
                                                  r.closed && r.misoriented_edges == 0);
        fct_halfedge_free(he);
        he = NULL;
        /* Orienting must not break anything either. */
        uint32_t flipped = 0;
        CHECK_MSG(fct_mesh_orient(&flipped, m) == 0, "%s: orient: %s", names[i], fct_last_error());
        fct_mesh_check_report o;
        CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
        CHECK_EQ_INT(fct_mesh_check(&o, m, he), 0);
        if (r.orientable)
            CHECK_MSG(o.misoriented_edges == 0, "%s: misoriented after orient", names[i]);
        if (r.orientable && r.closed)
            CHECK_MSG(o.volume > 0, "%s: volume %g after orient", names[i], o.volume);
        CHECK_EQ_INT(o.edges, r.edges);
        CHECK_EQ_INT(o.border_edges, r.border_edges);
        fct_halfedge_free(he);
        fct_mesh_free(m);
        free(names[i]);
    }
    fprintf(stderr,
            "%zu files: %zu read and checked (%zu closed), %zu refused, %zu "
            "polygonizations refused, %.1f s\n",
            n, checked, closed, refused, poly_refused, fct_time_now() - t0);
    CHECK(checked > 0);
}

FCT_TESTS(TEST(test_cgal_meshes))
