/* facetdb signature: a model's polygons in decreasing order of area with
 * their shape numbers, per eps - from a mesh file or from a database. */
#include "cli.h"
#include "facet_pipeline.h"

#include <getopt.h>
#include <stdlib.h>
#include <string.h>

const char cmd_signature_usage[] =
    "usage: facetdb signature MESH [--eps 0.985,...] [--format csv|json]\n"
    "       facetdb signature --db DB (--all | --id ID) [--format csv|json]\n"
    "\n"
    "The polygon-size signature: the polygons of each polygonization in decreasing\n"
    "order of area, with area share, perimeter, vertex count, holes, triangles,\n"
    "compactness (4 pi A / P^2), elongation, unit normal and centroid.\n"
    "\n"
    "  --eps LIST      thresholds for MESH (default 0.985,0.945,0.905); not with\n"
    "                  --db, whose signatures are at the database's thresholds\n"
    "  --db DB         read the stored signatures instead (--all or --id ID,\n"
    "                  which need --db)\n"
    "  --format F      csv (default) or json\n";

typedef struct out_ctx {
    FILE *fp;
    int json, first;
    int opened;        /* the JSON array's '[' is out */
    const char *model; /* name printed in the model column */
    int64_t id;        /* 0 for a file */
    fct_db *db;
    int64_t cur_id;
    char *cur_path;
} out_ctx;

static void print_header(out_ctx *o)
{
    if (o->json) {
        fputc('[', o->fp);
        o->opened = 1;
    } else
        fprintf(o->fp, "model,id,eps,rank,area,area_share,perimeter,n_vertices,n_holes,"
                       "n_triangles,compactness,elongation,nx,ny,nz,cx,cy,cz\n");
}

static void print_polygon(out_ctx *o, double eps, const fct_sig_polygon *p)
{
    FILE *fp = o->fp;
    const double nums[] = {p->area,        p->area_share,  p->perimeter,  p->compactness,
                           p->elongation,  p->normal[0],   p->normal[1],  p->normal[2],
                           p->centroid[0], p->centroid[1], p->centroid[2]};
    if (o->json) {
        fprintf(fp, "%s{\"model\":", o->first ? "" : ",");
        cli_json_string(fp, o->model);
        fprintf(fp, ",\"id\":%lld,\"eps\":", (long long)o->id);
        cli_json_number(fp, eps);
        fprintf(fp, ",\"rank\":%u,\"n_vertices\":%u,\"n_holes\":%u,\"n_triangles\":%u", p->rank,
                p->n_vertices, p->n_holes, p->n_triangles);
        static const char *const names[] = {"area",       "area_share", "perimeter", "compactness",
                                            "elongation", "nx",         "ny",        "nz",
                                            "cx",         "cy",         "cz"};
        for (size_t i = 0; i < sizeof nums / sizeof nums[0]; i++) {
            fprintf(fp, ",\"%s\":", names[i]);
            cli_json_number(fp, nums[i]);
        }
        fputc('}', fp);
    } else {
        cli_csv_field(fp, o->model);
        fprintf(fp,
                ",%lld,%.15g,%u,%.9g,%.9g,%.9g,%u,%u,%u,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                (long long)o->id, eps, p->rank, nums[0], nums[1], nums[2], p->n_vertices,
                p->n_holes, p->n_triangles, nums[3], nums[4], nums[5], nums[6], nums[7], nums[8],
                nums[9], nums[10]);
    }
    o->first = 0;
}

static int db_polygon(void *ctx, int64_t model_id, double eps, const fct_sig_polygon *p)
{
    out_ctx *o = ctx;
    if (model_id != o->cur_id) {
        fct_db_models *m = cli_model_get(o->db, model_id);
        if (!m) return -1;
        free(o->cur_path);
        o->cur_path = strdup(m->n ? m->items[0].path : "?");
        fct_db_models_free(m);
        o->cur_id = model_id;
    }
    o->model = o->cur_path;
    o->id = model_id;
    print_polygon(o, eps, p);
    return 0;
}

/* The stored signatures of model `id` (0: --all) of the database. */
static int from_db(out_ctx *o, const char *db_path, long id)
{
    if (cli_open_db(&o->db, db_path, FCT_DB_READONLY)) return CLI_FAIL;
    fct_db_models *known = NULL;
    if (id) { /* an id not in the database is an error, not an empty list */
        known = cli_model_get(o->db, id);
        if (known && !known->n) cli_error("database '%s' has no model %ld", db_path, id);
    }
    if (id && (!known || !known->n)) {
        fct_db_models_free(known);
        fct_db_free(o->db);
        return CLI_FAIL;
    }
    fct_db_models_free(known);
    int rc = CLI_FAIL;
    print_header(o);
    if (fct_db_begin_read(o->db) || fct_db_polygons_foreach(o->db, id, db_polygon, o))
        cli_error_last();
    else rc = CLI_OK;
    fct_db_commit(o->db);
    fct_db_free(o->db);
    free(o->cur_path);
    return rc;
}

/* The signatures of the mesh file `path` at the thresholds eps[0..n_eps)
 * (none: the defaults). */
static int from_mesh(out_ctx *o, const char *path, const double *eps, int n_eps)
{
    fct_desc_params p;
    fct_desc_params_default(&p);
    if (n_eps) {
        p.n_eps = (uint32_t)n_eps;
        memcpy(p.eps, eps, (size_t)n_eps * sizeof *eps);
    }
    int rc = CLI_FAIL;
    fct_pipeline_model m;
    o->model = path;
    if (fct_pipeline_analyse_file(&m, path, &p, FCT_PIPELINE_NO_VECTORS, 0)) {
        cli_error_last();
    } else {
        print_header(o);
        for (uint32_t l = 0; l < m.n_levels; l++)
            for (uint32_t i = 0; i < m.levels[l].n_polygons; i++)
                print_polygon(o, p.eps[l], &m.levels[l].polygons[i]);
        rc = CLI_OK;
    }
    fct_pipeline_release(&m);
    return rc;
}

int cmd_signature(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"db", required_argument, NULL, 'd'},     {"all", no_argument, NULL, 'a'},
        {"id", required_argument, NULL, 'i'},     {"eps", required_argument, NULL, 'e'},
        {"format", required_argument, NULL, 'f'}, {NULL, 0, NULL, 0}};
    const char *db_path = NULL;
    int all = 0, json = 0, c, n_eps = 0;
    long id = 0;
    double eps[FCT_DESC_MAX_EPS];
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":d:ai:e:f:", longopts, NULL)) != -1) {
        switch (c) {
        case 'd': db_path = optarg; break;
        case 'a': all = 1; break;
        case 'i':
            if (cli_parse_long(optarg, 1, 0x7fffffffffffffffL, &id))
                return cli_usage_error("signature", "--id wants a model id");
            break;
        case 'e':
            if ((c = cli_parse_eps(eps, &n_eps, FCT_DESC_MAX_EPS, optarg, CLI_EPS_SIGNATURE)) !=
                CLI_OK)
                return c;
            break;
        case 'f':
            if (!strcmp(optarg, "json")) json = 1;
            else if (strcmp(optarg, "csv"))
                return cli_usage_error("signature", "--format is csv or json");
            break;
        default: return cli_option_error("signature", c, argv);
        }
    }
    if (db_path && (optind < argc || (!all && !id) || (all && id)))
        return cli_usage_error("signature", "with --db give --all or --id ID");
    /* The stored signatures are at the thresholds they were indexed at. */
    if (db_path && n_eps)
        return cli_usage_error("signature", "--eps is for MESH; with --db the signatures "
                                            "are at the database's thresholds");
    if (!db_path && optind != argc - 1)
        return cli_usage_error("signature", "give one MESH (or --db)");
    if (!db_path && (all || id)) return cli_usage_error("signature", "--all and --id need --db");
    out_ctx o = {.fp = stdout, .json = json, .first = 1};
    int rc = db_path ? from_db(&o, db_path, id) : from_mesh(&o, argv[optind], eps, n_eps);
    /* Closed on a failure too, once opened: stdout stays one JSON value
     * (the polygons read before the error), the exit status and stderr say
     * it is not all. */
    if (json && o.opened) printf("]\n");
    return rc;
}
