/* facetdb polygonize: merge quasi-coplanar triangles into polygons (Saha &
 * Biswas, Algorithm 1), print the paper's measures and ours, write the
 * polygon mesh and the per-face region labels. */
#include "cli.h"
#include "facet_engine.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

const char cmd_polygonize_usage[] =
    "usage: facetdb polygonize [options] MESH\n"
    "\n"
    "Grow regions of edge-adjacent triangles whose normals agree (cosine >= eps),\n"
    "fit a plane to each region's boundary, place the boundary vertices and\n"
    "report area, volume, #v, #P, polygon space P_s and compression C (Table I\n"
    "and eq. 2 of Saha & Biswas), plane distances, region sizes, the mesh check\n"
    "and the time of each phase.\n"
    "\n"
    "    -e, --eps E          merge threshold on the cosine (default 0.985;\n"
    "                         1 = exactly coplanar, within a few ulps)\n"
    "        --rule R         base: compare with the region's first triangle\n"
    "                         (paper, default); mean: with the region's running\n"
    "                         area-weighted mean normal\n"
    "        --dist D         also keep every region within D of its running plane\n"
    "        --dist-relative  D is a fraction of the bounding-box diagonal\n"
    "        --place P        average: mean of the vertex's projections on its\n"
    "                         regions' planes (paper, default); lsq: the point\n"
    "                         nearest to all those planes, pulled toward the average\n"
    "        --lsq-weight W   weight of that pull (default 0.1)\n"
    "        --smooth N       N rounds of normal filtering before growing (default 0)\n"
    "    -o, --output OUT     write the polygon mesh (format by extension, '-' for\n"
    "                         OFF on stdout): one n-gon per polygon, holes bridged\n"
    "                         to the outer loop (read back as triangles, a bridge\n"
    "                         edge is used twice: --triangulate for a closed\n"
    "                         triangle mesh; STL always gets triangles)\n"
    "        --triangulate    write ear-clipped triangles of the boundary vertices\n"
    "        --colors         give every polygon its own colour\n"
    "        --binary         binary PLY or STL output\n"
    "        --labels FILE    write the region of every input face, one per line\n"
    "                         (.seg form; -1 for faces dropped as degenerate; '-'\n"
    "                         for stdout)\n"
    "        --float-bytes N  bytes per coordinate in C (default 4)\n"
    "        --int-bytes N    bytes per index in C (default 2)\n"
    "        --json           print the report as one JSON object\n"
    "\n"
    "The report goes to stdout, or to stderr when -o - or --labels - takes stdout.\n"
    "Exit status: 0 ok, 1 when the mesh cannot be read, polygonized or written,\n"
    "2 on a usage error.\n";

enum {
    OPT_RULE = 256,
    OPT_DIST,
    OPT_DISTREL,
    OPT_PLACE,
    OPT_LSQW,
    OPT_SMOOTH,
    OPT_TRI,
    OPT_COLORS,
    OPT_BINARY,
    OPT_LABELS,
    OPT_FB,
    OPT_IB,
    OPT_JSON
};

static int write_labels(const char *path, const fct_mesh *m, const fct_poly_view *v)
{
    uint32_t *first = malloc(((size_t)m->n_faces + 1) * sizeof *first);
    if (!first) return cli_error("out of memory");
    for (uint32_t f = 0; f < m->n_faces; f++) first[f] = FCT_NONE;
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        uint32_t f = fct_mesh_tri_face(m, t);
        if (first[f] == FCT_NONE) first[f] = t;
    }
    FILE *fp = strcmp(path, "-") ? fopen(path, "w") : stdout;
    if (!fp) {
        free(first);
        return cli_error("cannot write '%s': %s", path, strerror(errno));
    }
    for (uint32_t f = 0; f < m->n_faces; f++) {
        if (first[f] == FCT_NONE) fputs("-1\n", fp);
        else fprintf(fp, "%u\n", v->tri_region[first[f]]);
    }
    int bad = ferror(fp);
    if (fp != stdout) bad |= fclose(fp) != 0;
    else bad |= fflush(fp) != 0;
    free(first);
    if (bad) return cli_error("cannot write '%s': write failed", path);
    return CLI_OK;
}

static const char *rule_name(int r) { return r == FCT_GROW_MEAN ? "mean" : "base"; }
static const char *place_name(int p) { return p == FCT_PLACE_LSQ ? "lsq" : "average"; }

static void print_human(FILE *fp, const char *path, const fct_poly_report *r,
                        const fct_mesh_check_report *c, double t_read, double t_write)
{
    fprintf(fp, "%-24s %s\n", "mesh", path);
    fprintf(fp, "%-24s %.6g  (rule %s, place %s", "eps", r->eps, rule_name(r->rule),
            place_name(r->place));
    if (r->place == FCT_PLACE_LSQ) fprintf(fp, " weight %g", r->lsq_weight);
    if (r->smooth_normals) fprintf(fp, ", smooth %d", r->smooth_normals);
    if (r->dist > 0) fprintf(fp, ", dist %.6g", r->dist);
    fprintf(fp, ")\n");
    fprintf(fp, "%-24s %14s %14s %10s\n", "", "input", "output", "change");
    fprintf(fp, "%-24s %14.6g %14.6g %9.3f%%\n", "area A", r->area_in, r->area_out, r->dA_pct);
    if (isnan(r->volume_in)) fprintf(fp, "%-24s %14s %14s %10s\n", "volume V", "-", "-", "-");
    else
        fprintf(fp, "%-24s %14.6g %14.6g %9.3f%%\n", "volume V", r->volume_in, r->volume_out,
                r->dV_pct);
    fprintf(fp, "%-24s %14u %14u\n", "vertices #v", r->v_in, r->v_out);
    fprintf(fp, "%-24s %14u %14u\n", "faces / polygons #P", r->f_in, r->n_polygons);
    fprintf(fp, "%-24s %14llu %14u\n", "polygon space P_s", 3ull * r->f_in, r->polygon_space);
    fprintf(fp, "%-24s %14s %14.4f\n", "compression C", "1", r->compression);
    fprintf(fp, "%-24s %u loops, %u holes, %u closed regions\n", "boundaries", r->n_loops,
            r->n_holes, r->n_closed_regions);
    fprintf(fp, "%-24s #v %u, P_s %u (the paper walks one loop per polygon)\n", "outer loops only",
            r->v_out_outer, r->polygon_space_outer);
    fprintf(fp, "%-24s max %.3g, mean %.3g\n", "plane distance", r->plane_dist_max,
            r->plane_dist_mean);
    fprintf(fp, "%-24s min %u, median %u, mean %.2f, max %u (triangles)\n", "region size",
            r->region_min, r->region_median, r->region_mean, r->region_max);
    if (c)
        fprintf(fp,
                "%-24s %s, %u border edges, %u non-manifold edges, %u degenerate, %u duplicate, "
                "%u components\n",
                "mesh check", c->closed ? "closed" : "open", c->border_edges, c->nonmanifold_edges,
                c->degenerate_faces, c->duplicate_faces, c->components);
    fprintf(fp, "%-24s read %.1f, grow %.1f, boundary %.1f, fit %.1f, place %.1f, write %.1f ms\n",
            "time", 1e3 * t_read, 1e3 * r->t_grow, 1e3 * r->t_boundary, 1e3 * r->t_fit,
            1e3 * r->t_place, 1e3 * t_write);
}

static void jnum(FILE *fp, const char *key, double v)
{
    fprintf(fp, ", \"%s\": ", key);
    cli_json_number(fp, v);
}

static void print_json(FILE *fp, const char *path, const fct_poly_report *r,
                       const fct_mesh_check_report *c, double t_read, double t_write)
{
    fprintf(fp, "{\"mesh\": ");
    cli_json_string(fp, path);
    jnum(fp, "eps", r->eps);
    fprintf(fp, ", \"rule\": \"%s\", \"place\": \"%s\"", rule_name(r->rule), place_name(r->place));
    jnum(fp, "lsq_weight", r->lsq_weight);
    jnum(fp, "smooth", r->smooth_normals);
    jnum(fp, "dist", r->dist);
    jnum(fp, "area_in", r->area_in);
    jnum(fp, "area", r->area_out);
    jnum(fp, "dA_pct", r->dA_pct);
    jnum(fp, "volume_in", r->volume_in);
    jnum(fp, "volume", r->volume_out);
    jnum(fp, "dV_pct", r->dV_pct);
    jnum(fp, "vertices_in", r->v_in);
    jnum(fp, "faces_in", r->f_in);
    jnum(fp, "vertices", r->v_out);
    jnum(fp, "polygons", r->n_polygons);
    jnum(fp, "polygon_space", r->polygon_space);
    jnum(fp, "compression", r->compression);
    jnum(fp, "polygon_space_outer", r->polygon_space_outer);
    jnum(fp, "vertices_outer", r->v_out_outer);
    jnum(fp, "regions", r->n_regions);
    jnum(fp, "closed_regions", r->n_closed_regions);
    jnum(fp, "loops", r->n_loops);
    jnum(fp, "holes", r->n_holes);
    jnum(fp, "plane_dist_max", r->plane_dist_max);
    jnum(fp, "plane_dist_mean", r->plane_dist_mean);
    jnum(fp, "region_min", r->region_min);
    jnum(fp, "region_median", r->region_median);
    jnum(fp, "region_mean", r->region_mean);
    jnum(fp, "region_max", r->region_max);
    if (c) {
        fprintf(fp, ", \"check\": {\"closed\": %s", c->closed ? "true" : "false");
        jnum(fp, "edges", c->edges);
        jnum(fp, "border_edges", c->border_edges);
        jnum(fp, "border_loops", c->border_loops);
        jnum(fp, "nonmanifold_edges", c->nonmanifold_edges);
        jnum(fp, "nonmanifold_vertices", c->nonmanifold_vertices);
        jnum(fp, "degenerate_faces", c->degenerate_faces);
        jnum(fp, "duplicate_faces", c->duplicate_faces);
        jnum(fp, "misoriented_edges", c->misoriented_edges);
        jnum(fp, "components", c->components);
        fprintf(fp, "}");
    }
    fprintf(fp, ", \"time\": {\"read\": ");
    cli_json_number(fp, t_read);
    jnum(fp, "grow", r->t_grow);
    jnum(fp, "boundary", r->t_boundary);
    jnum(fp, "fit", r->t_fit);
    jnum(fp, "place", r->t_place);
    jnum(fp, "write", t_write);
    fprintf(fp, "}}\n");
}

typedef struct poly_args {
    fct_poly_opts o;
    const char *path, *outpath, *labels;
    int tri, colors, binary, json;
} poly_args;

/* The long options, for getopt_long. */
static const struct option lo[] = {{"eps", required_argument, NULL, 'e'},
                                   {"rule", required_argument, NULL, OPT_RULE},
                                   {"dist", required_argument, NULL, OPT_DIST},
                                   {"dist-relative", no_argument, NULL, OPT_DISTREL},
                                   {"place", required_argument, NULL, OPT_PLACE},
                                   {"lsq-weight", required_argument, NULL, OPT_LSQW},
                                   {"smooth", required_argument, NULL, OPT_SMOOTH},
                                   {"output", required_argument, NULL, 'o'},
                                   {"triangulate", no_argument, NULL, OPT_TRI},
                                   {"colors", no_argument, NULL, OPT_COLORS},
                                   {"colours", no_argument, NULL, OPT_COLORS},
                                   {"binary", no_argument, NULL, OPT_BINARY},
                                   {"labels", required_argument, NULL, OPT_LABELS},
                                   {"float-bytes", required_argument, NULL, OPT_FB},
                                   {"int-bytes", required_argument, NULL, OPT_IB},
                                   {"json", no_argument, NULL, OPT_JSON},
                                   {NULL, 0, NULL, 0}};

static int parse_args(poly_args *a, int argc, char **argv)
{
    memset(a, 0, sizeof *a);
    fct_poly_opts_default(&a->o);
    int c, one;
    long n;
    double d;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":e:o:", lo, NULL)) != -1) {
        switch (c) {
        case 'e':
            if ((c = cli_parse_eps(&a->o.eps, &one, 1, optarg, CLI_EPS_POLYGONIZE)) != CLI_OK)
                return c;
            break;
        case OPT_RULE:
            if (!strcmp(optarg, "base")) a->o.rule = FCT_GROW_BASE;
            else if (!strcmp(optarg, "mean")) a->o.rule = FCT_GROW_MEAN;
            else return cli_usage_error("polygonize", "rule '%s' is not base or mean", optarg);
            break;
        case OPT_DIST:
            if (cli_parse_doubles(optarg, &d, 1) != 1 || d < 0)
                return cli_usage_error("polygonize", "distance '%s' is not a number >= 0", optarg);
            a->o.dist = d;
            break;
        case OPT_DISTREL: a->o.dist_relative = 1; break;
        case OPT_PLACE:
            if (!strcmp(optarg, "average")) a->o.place = FCT_PLACE_AVERAGE;
            else if (!strcmp(optarg, "lsq")) a->o.place = FCT_PLACE_LSQ;
            else
                return cli_usage_error("polygonize", "placement '%s' is not average or lsq",
                                       optarg);
            break;
        case OPT_LSQW:
            if (cli_parse_doubles(optarg, &d, 1) != 1 || !(d > 0))
                return cli_usage_error("polygonize", "lsq weight '%s' is not a number > 0", optarg);
            a->o.lsq_weight = d;
            break;
        case OPT_SMOOTH:
            if (cli_parse_long(optarg, 0, 1000, &n))
                return cli_usage_error("polygonize", "smoothing '%s' is not in 0..1000", optarg);
            a->o.smooth_normals = (int)n;
            break;
        case 'o': a->outpath = optarg; break;
        case OPT_TRI: a->tri = 1; break;
        case OPT_COLORS: a->colors = 1; break;
        case OPT_BINARY: a->binary = 1; break;
        case OPT_LABELS: a->labels = optarg; break;
        case OPT_FB:
        case OPT_IB:
            if (cli_parse_long(optarg, 1, 64, &n))
                return cli_usage_error("polygonize", "byte size '%s' is not in 1..64", optarg);
            if (c == OPT_FB) a->o.float_bytes = (int)n;
            else a->o.int_bytes = (int)n;
            break;
        case OPT_JSON: a->json = 1; break;
        default: return cli_option_error("polygonize", c, argv);
        }
    }
    if (optind != argc - 1)
        return cli_usage_error("polygonize",
                               optind >= argc ? "missing MESH" : "too many arguments");
    a->path = argv[optind];
    return CLI_OK;
}

/* Output options need an output that takes them. */
static int check_args(const poly_args *a)
{
    if ((a->tri || a->colors || a->binary) && !a->outpath)
        return cli_usage_error("polygonize", "--triangulate, --colors and --binary need -o");
    if (a->o.dist_relative && !(a->o.dist > 0))
        return cli_usage_error("polygonize", "--dist-relative needs --dist");
    if (a->binary && fct_format_from_path(a->outpath) != FCT_FMT_PLY &&
        fct_format_from_path(a->outpath) != FCT_FMT_STL)
        return cli_usage_error("polygonize", "--binary is for PLY and STL output, not '%s'",
                               a->outpath);
    if (a->outpath && a->labels && !strcmp(a->outpath, "-") && !strcmp(a->labels, "-"))
        return cli_usage_error("polygonize", "-o - and --labels - would both write to stdout");
    return CLI_OK;
}

/* The polygon mesh (-o) and the region labels (--labels). */
static int write_outputs(const poly_args *a, const fct_mesh *m, const fct_polygonization *p)
{
    if (a->outpath) {
        fct_mesh_write_opts wo = {FCT_FMT_AUTO, a->binary, 0, a->colors};
        /* STL holds triangles only: it gets the ear-clipped polygons with
         * their holes, closed where the input is (the bridged n-gons, split
         * as an input face would be, would use every bridge edge twice and
         * come out non-manifold). */
        int mode = a->tri || fct_format_from_path(a->outpath) == FCT_FMT_STL
                       ? FCT_POLYMESH_TRIANGULATE
                       : FCT_POLYMESH_NGONS;
        fct_mesh *out = NULL;
        int st = fct_poly_to_mesh(&out, p, mode, a->colors);
        if (!st) st = fct_mesh_write(a->outpath, out, &wo);
        fct_mesh_free(out);
        if (st) return cli_error_last();
    }
    if (a->labels) {
        fct_poly_view v;
        fct_poly_view_get(&v, p);
        if (write_labels(a->labels, m, &v) != CLI_OK) return CLI_FAIL;
    }
    return CLI_OK;
}

int cmd_polygonize(int argc, char **argv)
{
    poly_args a;
    int ret = parse_args(&a, argc, argv);
    if (ret == CLI_OK) ret = check_args(&a);
    if (ret != CLI_OK) return ret;
    ret = CLI_FAIL;
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    fct_polygonization *p = NULL;
    fct_mesh_check_report chk;
    fct_poly_report rep;
    double t0 = fct_time_now();
    if (fct_mesh_read(&m, a.path, FCT_FMT_AUTO) != 0 || fct_halfedge_new(&he, m) != 0) {
        ret = cli_error_last();
        goto done;
    }
    double t_read = fct_time_now() - t0;
    if (fct_poly_new(&p, m, he, &a.o) != 0) {
        ret = cli_error_last();
        goto done;
    }
    int have_chk = fct_mesh_check(&chk, m, he) == 0;
    if (fct_poly_report_get(&rep, p) != 0) {
        ret = cli_error_last();
        goto done;
    }
    double t1 = fct_time_now();
    if (write_outputs(&a, m, p) != CLI_OK) goto done;
    double t_write = fct_time_now() - t1;
    /* Standard output holds the mesh or labels when asked for with "-";
     * the report then goes to standard error (as check --orient -o -). */
    FILE *rfp = (a.outpath && !strcmp(a.outpath, "-")) || (a.labels && !strcmp(a.labels, "-"))
                    ? stderr
                    : stdout;
    if (a.json) print_json(rfp, a.path, &rep, have_chk ? &chk : NULL, t_read, t_write);
    else print_human(rfp, a.path, &rep, have_chk ? &chk : NULL, t_read, t_write);
    ret = CLI_OK;
done:
    fct_poly_free(p);
    fct_halfedge_free(he);
    fct_mesh_free(m);
    return ret;
}
