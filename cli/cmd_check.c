/* facetdb check: the facts and defects of a mesh, and re-orientation. */
#include "cli.h"
#include "facet_engine.h"

#include <getopt.h>
#include <math.h>
#include <string.h>

const char cmd_check_usage[] =
    "usage: facetdb check [--json] [--orient [-o OUT]] MESH\n"
    "\n"
    "Read MESH (OFF, PLY, OBJ or STL; '-' for standard input) and report its\n"
    "vertices, faces, edges, border edges and loops, non-manifold edges and\n"
    "vertices, degenerate, duplicate and misoriented faces, unused vertices,\n"
    "components, Euler characteristic, genus (closed orientable meshes),\n"
    "bounding box, area and volume (closed, consistently oriented meshes).\n"
    "\n"
    "    --json        print the report as one JSON object\n"
    "    --orient      make each component's winding consistent (outward when\n"
    "                  closed) and report how many triangles were flipped\n"
    "    -o, --output OUT\n"
    "                  with --orient: write the re-oriented mesh to OUT\n"
    "                  (format by extension; '-': OFF on standard output,\n"
    "                  and the report on standard error)\n"
    "\n"
    "Exit status: 0 when the mesh was read (whatever its defects), 1 when it\n"
    "could not be read or written, 2 on a usage error.\n";

typedef struct row {
    const char *name; /* human label */
    const char *key;  /* JSON key */
    double value;
    int kind; /* 0 count, 1 bool, 2 real, 3 integer or "-" when < 0 */
} row;

static void print_human(FILE *fp, const char *path, const fct_mesh_check_report *r, const row *rows,
                        size_t n)
{
    fprintf(fp, "%-22s %s\n", "mesh", path);
    for (size_t i = 0; i < n; i++) {
        fprintf(fp, "%-22s ", rows[i].name);
        double v = rows[i].value;
        switch (rows[i].kind) {
        case 1: fprintf(fp, "%s\n", v != 0 ? "yes" : "no"); break;
        case 2:
            if (isnan(v)) fprintf(fp, "-\n");
            else fprintf(fp, "%.9g\n", v);
            break;
        case 3:
            if (v < 0) fprintf(fp, "-\n");
            else fprintf(fp, "%.0f\n", v);
            break;
        default: fprintf(fp, "%.0f\n", v);
        }
    }
    fprintf(fp, "%-22s %.9g %.9g %.9g\n", "bbox min", r->bbox_lo[0], r->bbox_lo[1], r->bbox_lo[2]);
    fprintf(fp, "%-22s %.9g %.9g %.9g\n", "bbox max", r->bbox_hi[0], r->bbox_hi[1], r->bbox_hi[2]);
}

static void print_json(FILE *fp, const char *path, const fct_mesh_check_report *r, const row *rows,
                       size_t n)
{
    fprintf(fp, "{\"mesh\": ");
    cli_json_string(fp, path);
    for (size_t i = 0; i < n; i++) {
        fprintf(fp, ", \"%s\": ", rows[i].key);
        double v = rows[i].value;
        switch (rows[i].kind) {
        case 1: fputs(v != 0 ? "true" : "false", fp); break;
        case 3:
            if (v < 0) fputs("null", fp);
            else fprintf(fp, "%.0f", v);
            break;
        case 2: cli_json_number(fp, v); break;
        default: fprintf(fp, "%.0f", v);
        }
    }
    fprintf(fp, ", \"bbox_min\": [");
    for (int k = 0; k < 3; k++) {
        if (k) fputs(", ", fp);
        cli_json_number(fp, r->bbox_lo[k]);
    }
    fprintf(fp, "], \"bbox_max\": [");
    for (int k = 0; k < 3; k++) {
        if (k) fputs(", ", fp);
        cli_json_number(fp, r->bbox_hi[k]);
    }
    fprintf(fp, "]");
}

/* What --orient did: triangles flipped, the volume after, where written. */
typedef struct orient_result {
    int done;
    uint32_t flipped;
    double volume;
    const char *outpath;
} orient_result;

/* Orient m's components (fct_mesh_orient), check it again for the volume
 * and write it to outpath (may be NULL).  *he is rebuilt for the new
 * orientation. */
static int orient_mesh(orient_result *o, fct_mesh *m, fct_halfedge **he, const char *outpath)
{
    fct_halfedge_free(*he);
    *he = NULL;
    fct_mesh_check_report after;
    o->done = 1;
    o->outpath = outpath;
    if (fct_mesh_orient(&o->flipped, m) != 0 || fct_halfedge_new(he, m) != 0 ||
        fct_mesh_check(&after, m, *he) != 0)
        return cli_error_last();
    o->volume = after.volume;
    if (outpath && fct_mesh_write(outpath, m, NULL) != 0) return cli_error_last();
    return CLI_OK;
}

/* The report (and --orient's result), human or JSON, to fp. */
static int print_report(FILE *fp, const char *path, const fct_mesh_check_report *r,
                        const orient_result *o, int json)
{
    const row rows[] = {
        {"vertices", "vertices", r->vertices, 0},
        {"faces", "faces", r->faces, 0},
        {"triangles", "triangles", r->triangles, 0},
        {"edges", "edges", r->edges, 0},
        {"border edges", "border_edges", r->border_edges, 0},
        {"border loops", "border_loops", r->border_loops, 0},
        {"non-manifold edges", "nonmanifold_edges", r->nonmanifold_edges, 0},
        {"non-manifold vertices", "nonmanifold_vertices", r->nonmanifold_vertices, 0},
        {"degenerate faces", "degenerate_faces", r->degenerate_faces, 0},
        {"duplicate faces", "duplicate_faces", r->duplicate_faces, 0},
        {"unused vertices", "unused_vertices", r->unused_vertices, 0},
        {"misoriented edges", "misoriented_edges", r->misoriented_edges, 0},
        {"components", "components", r->components, 0},
        {"closed", "closed", r->closed, 1},
        {"orientable", "orientable", r->orientable, 1},
        {"euler", "euler", (double)r->euler, 0},
        {"genus", "genus", r->genus, 3},
        {"area", "area", r->area, 2},
        {"volume", "volume", r->volume, 2},
    };
    const size_t nrows = sizeof rows / sizeof rows[0];
    if (json) {
        print_json(fp, path, r, rows, nrows);
        if (o->done) {
            fprintf(fp, ", \"orient\": {\"flipped\": %u, \"volume\": ", o->flipped);
            cli_json_number(fp, o->volume);
            fprintf(fp, ", \"output\": ");
            cli_json_string(fp, o->outpath);
            fprintf(fp, "}");
        }
        fprintf(fp, "}\n");
    } else {
        print_human(fp, path, r, rows, nrows);
        if (o->done) {
            fprintf(fp, "%-22s %u\n", "flipped triangles", o->flipped);
            if (isnan(o->volume)) fprintf(fp, "%-22s -\n", "volume after orient");
            else fprintf(fp, "%-22s %.9g\n", "volume after orient", o->volume);
            if (o->outpath) fprintf(fp, "%-22s %s\n", "written", o->outpath);
        }
    }
    return fflush(fp) == 0 ? CLI_OK : cli_error("cannot write the report");
}

int cmd_check(int argc, char **argv)
{
    static const struct option opts[] = {{"json", no_argument, NULL, 'j'},
                                         {"orient", no_argument, NULL, 'r'},
                                         {"output", required_argument, NULL, 'o'},
                                         {NULL, 0, NULL, 0}};
    int json = 0, orient = 0, c;
    const char *outpath = NULL;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":o:", opts, NULL)) != -1) {
        switch (c) {
        case 'j': json = 1; break;
        case 'r': orient = 1; break;
        case 'o': outpath = optarg; break;
        default: return cli_option_error("check", c, argv);
        }
    }
    if (optind != argc - 1)
        return cli_usage_error("check", optind >= argc ? "missing MESH" : "too many arguments");
    if (outpath && !orient) return cli_usage_error("check", "-o needs --orient");
    const char *path = argv[optind];

    int ret = CLI_FAIL;
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    fct_mesh_check_report r;
    orient_result o = {0, 0, NAN, NULL};
    if (fct_mesh_read(&m, path, FCT_FMT_AUTO) != 0) {
        ret = cli_error_last();
        goto done;
    }
    if (fct_halfedge_new(&he, m) != 0 || fct_mesh_check(&r, m, he) != 0) {
        ret = cli_error_last();
        goto done;
    }
    if (orient && (ret = orient_mesh(&o, m, &he, outpath)) != CLI_OK) goto done;
    /* With "-o -" the mesh went to standard output: the report goes to
     * standard error so the two do not mix. */
    FILE *fp = outpath && !strcmp(outpath, "-") ? stderr : stdout;
    ret = print_report(fp, path, &r, &o, json);
done:
    fct_halfedge_free(he);
    fct_mesh_free(m);
    return ret;
}
