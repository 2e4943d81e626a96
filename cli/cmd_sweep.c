/* facetdb sweep: one Table I row (Saha & Biswas) per threshold for a mesh. */
#include "cli.h"
#include "facet_engine.h"
#include "facet_render.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

const char cmd_sweep_usage[] =
    "usage: facetdb sweep [--eps LIST] [--format table|csv|json] [--rule base|mean]\n"
    "                     [--place average|lsq] [--smooth N] [--plot OUT.svg] MESH\n"
    "\n"
    "Polygonize MESH once per threshold and print one Table I row each: object,\n"
    "eps, area A, %dA, volume V, %dV, #v, #P, P_s and compression C (eq. 2 with\n"
    "4-byte floats and 2-byte integers).  %dA and %dV are signed (the paper\n"
    "prints their magnitudes); V is empty/null when the mesh is not closed.  eps\n"
    "has three decimals, more where it needs them to read back (0.9999).\n"
    "\n"
    "    --eps LIST     comma-separated thresholds (default 1,0.985,0.945,0.905)\n"
    "    --format F     table (default), csv (the columns of the paper's\n"
    "                   table1.csv) or json (an array of objects)\n"
    "    --plot OUT.svg compression, |%dA| and |%dV| against eps as an SVG\n"
    "                   (the paper's Figs. 2-4; no volume panel for open meshes);\n"
    "                   '-': the SVG on stdout instead of the rows (not with\n"
    "                   --format)\n"
    "    --rule, --place, --smooth\n"
    "                   as for 'facetdb polygonize'\n"
    "\n"
    "Exit status: 0 ok, 1 when the mesh cannot be read or polygonized, 2 on a\n"
    "usage error.\n";

#define MAX_EPS 64

/* Percentages to two decimals without a "-0.00". */
static double pct(double v) { return fabs(v) < 0.005 ? 0.0 : v; }

/* One row (fmt 0 table, 1 csv, 2 json, -1 none); eps_w is the width of the
 * table's eps column. */
static void row_out(int fmt, const char *obj, const fct_poly_report *in, int first, int eps_w)
{
    if (fmt < 0) return;
    fct_poly_report rr = *in, *r = &rr;
    if (fmt != 2) {
        rr.dA_pct = pct(rr.dA_pct);
        rr.dV_pct = pct(rr.dV_pct);
    }
    int has_v = !isnan(r->volume_out);
    char e[40];
    cli_eps_text(e, sizeof e, r->eps);
    if (fmt == 0) {
        char q[1024];
        printf("%-16s %*s %14.7g %8.2f ", cli_quoted(q, sizeof q, obj), eps_w, e, r->area_out,
               r->dA_pct);
        if (has_v) printf("%16.7g %8.2f", r->volume_out, r->dV_pct);
        else printf("%16s %8s", "-", "-");
        printf(" %8u %8u %8u %6.3f\n", r->v_out, r->n_polygons, r->polygon_space, r->compression);
    } else if (fmt == 1) {
        /* File names may hold commas, quotes and line breaks. */
        cli_csv_field(stdout, obj);
        printf(",%s,%.7g,%.2f,", e, r->area_out, r->dA_pct);
        if (has_v) printf("%.7g,%.2f", r->volume_out, r->dV_pct);
        else printf(",");
        printf(",%u,%u,%u,%.3f\n", r->v_out, r->n_polygons, r->polygon_space, r->compression);
    } else {
        printf("%s{\"object\": ", first ? "" : ",\n ");
        cli_json_string(stdout, obj);
        printf(", \"eps\": ");
        cli_json_number(stdout, r->eps);
        printf(", \"area\": ");
        cli_json_number(stdout, r->area_out);
        printf(", \"dA_pct\": ");
        cli_json_number(stdout, r->dA_pct);
        printf(", \"volume\": ");
        cli_json_number(stdout, r->volume_out);
        printf(", \"dV_pct\": ");
        cli_json_number(stdout, r->dV_pct);
        printf(", \"vertices\": %u, \"polygons\": %u, \"polygon_space\": %u, \"compression\": ",
               r->v_out, r->n_polygons, r->polygon_space);
        cli_json_number(stdout, r->compression);
        printf("}");
    }
}

typedef struct sweep_args {
    double eps[MAX_EPS];
    int n_eps, fmt; /* fmt: 0 table, 1 csv, 2 json, -1 none (the plot on stdout) */
    const char *plot, *path;
    fct_poly_opts o;
} sweep_args;

static int parse_args(sweep_args *a, int argc, char **argv)
{
    static const struct option lo[] = {{"eps", required_argument, NULL, 'e'},
                                       {"format", required_argument, NULL, 'f'},
                                       {"rule", required_argument, NULL, 'r'},
                                       {"place", required_argument, NULL, 'p'},
                                       {"smooth", required_argument, NULL, 's'},
                                       {"plot", required_argument, NULL, 'P'},
                                       {NULL, 0, NULL, 0}};
    static const double paper_eps[4] = {1.0, 0.985, 0.945, 0.905};
    memset(a, 0, sizeof *a);
    memcpy(a->eps, paper_eps, sizeof paper_eps);
    a->n_eps = 4;
    fct_poly_opts_default(&a->o);
    int fmt_given = 0, c;
    long n;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":e:", lo, NULL)) != -1) {
        switch (c) {
        case 'e':
            if ((c = cli_parse_eps(a->eps, &a->n_eps, MAX_EPS, optarg, CLI_EPS_SWEEP)) != CLI_OK)
                return c;
            break;
        case 'f':
            if (!strcmp(optarg, "table")) a->fmt = 0;
            else if (!strcmp(optarg, "csv")) a->fmt = 1;
            else if (!strcmp(optarg, "json")) a->fmt = 2;
            else return cli_usage_error("sweep", "format '%s' is not table, csv or json", optarg);
            fmt_given = 1;
            break;
        case 'r':
            if (!strcmp(optarg, "base")) a->o.rule = FCT_GROW_BASE;
            else if (!strcmp(optarg, "mean")) a->o.rule = FCT_GROW_MEAN;
            else return cli_usage_error("sweep", "rule '%s' is not base or mean", optarg);
            break;
        case 'p':
            if (!strcmp(optarg, "average")) a->o.place = FCT_PLACE_AVERAGE;
            else if (!strcmp(optarg, "lsq")) a->o.place = FCT_PLACE_LSQ;
            else return cli_usage_error("sweep", "placement '%s' is not average or lsq", optarg);
            break;
        case 's':
            if (cli_parse_long(optarg, 0, 1000, &n))
                return cli_usage_error("sweep", "smoothing '%s' is not in 0..1000", optarg);
            a->o.smooth_normals = (int)n;
            break;
        case 'P': a->plot = optarg; break;
        default: return cli_option_error("sweep", c, argv);
        }
    }
    if (optind != argc - 1)
        return cli_usage_error("sweep", optind >= argc ? "missing MESH" : "too many arguments");
    /* The SVG on stdout replaces the rows, as eval's --html - replaces its
     * tables: two documents in one stream would be neither. */
    int plot_stdout = a->plot && !strcmp(a->plot, "-");
    if (plot_stdout && fmt_given)
        return cli_usage_error("sweep", "--plot - and --format would both write to stdout");
    if (plot_stdout) a->fmt = -1;
    a->path = argv[optind];
    return CLI_OK;
}

/* The header line of the rows; eps_w is the width of the eps column. */
static void rows_begin(int fmt, int eps_w)
{
    if (fmt == 0)
        printf("%-16s %*s %14s %8s %16s %8s %8s %8s %8s %6s\n", "object", eps_w, "eps", "A", "%dA",
               "V", "%dV", "#v", "#P", "P_s", "C");
    else if (fmt == 1)
        printf("object,eps,area,dA_pct,volume,dV_pct,vertices,polygons,polygon_space,"
               "compression\n");
    else if (fmt == 2) printf("[");
}

/* The paper's figures for the sweep, to a->plot ("-": stdout). */
static int write_plot(const sweep_args *a, const char *obj, const double *C, const double *dA,
                      const double *dV)
{
    int plot_stdout = !strcmp(a->plot, "-");
    FILE *fp = plot_stdout ? stdout : fopen(a->plot, "w");
    if (!fp) return cli_error("cannot write '%s': %s", a->plot, strerror(errno));
    int prc = fct_plot_sweep_svg(fp, obj, (uint32_t)a->n_eps, a->eps, C, dA, dV);
    if ((plot_stdout ? fflush(fp) : fclose(fp)) != 0 && prc == 0)
        prc = fct_error_set(FCT_ERR_IO, "%s", strerror(errno));
    if (prc) {
        if (plot_stdout) return cli_error("cannot write the plot to stdout: %s", fct_last_error());
        return cli_error("cannot write '%s': %s", a->plot, fct_last_error());
    }
    return CLI_OK;
}

int cmd_sweep(int argc, char **argv)
{
    sweep_args a;
    int ret = parse_args(&a, argc, argv);
    if (ret != CLI_OK) return ret;
    char obj[256];
    cli_base_name(obj, sizeof obj, a.path);
    double C[MAX_EPS], dA[MAX_EPS], dV[MAX_EPS];
    ret = CLI_FAIL;
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    if (fct_mesh_read(&m, a.path, FCT_FMT_AUTO) != 0 || fct_halfedge_new(&he, m) != 0) {
        ret = cli_error_last();
        goto done;
    }
    /* The eps column is as wide as its longest threshold, so rows stay aligned. */
    int eps_w = 6;
    for (int i = 0; i < a.n_eps; i++) {
        char e[40];
        cli_eps_text(e, sizeof e, a.eps[i]);
        if ((int)strlen(e) > eps_w) eps_w = (int)strlen(e);
    }
    rows_begin(a.fmt, eps_w);
    for (int i = 0; i < a.n_eps; i++) {
        fct_polygonization *p = NULL;
        fct_poly_report r;
        a.o.eps = a.eps[i];
        if (fct_poly_new(&p, m, he, &a.o) != 0 || fct_poly_report_get(&r, p) != 0) {
            fct_poly_free(p);
            if (a.fmt == 2) printf("]\n");
            ret = cli_error_last();
            goto done;
        }
        row_out(a.fmt, obj, &r, i == 0, eps_w);
        C[i] = r.compression;
        dA[i] = r.dA_pct;
        dV[i] = r.dV_pct;
        fct_poly_free(p);
        cli_progress("sweep", (size_t)i + 1, (size_t)a.n_eps);
    }
    if (a.fmt == 2) printf("]\n");
    ret = a.plot ? write_plot(&a, obj, C, dA, dV) : CLI_OK;
done:
    fct_halfedge_free(he);
    fct_mesh_free(m);
    return ret;
}
