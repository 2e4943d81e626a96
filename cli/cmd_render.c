/* facetdb render: draw a polygonized model (or the input) to PNG or SVG, the
 * paper's table layout of four thresholds, or an HTML page of both with the
 * sweep plot. */
#include "cli.h"
#include "facet_engine.h"
#include "facet_render.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

const char cmd_render_usage[] =
    "usage: facetdb render [options] MESH -o OUT.png|OUT.svg\n"
    "       facetdb render [options] MESH --sweep -o GRID.png\n"
    "       facetdb render [options] MESH --html PAGE.html\n"
    "\n"
    "Polygonize MESH and draw it with a software rasterizer: every polygon in its\n"
    "own colour, flat-shaded, its boundary as dark lines.  PNG or SVG by the\n"
    "output's extension.  The same input and options give the same bytes.\n"
    "--eps, --original, --side-by-side and --edges shape the single picture (-o\n"
    "without --sweep), --eps-list the --sweep row and the page; an option that\n"
    "no output of the run takes is a usage error.\n"
    "\n"
    "    -o, --output OUT     the picture (.png or .svg)\n"
    "    -e, --eps E          merge threshold on the cosine (default 0.985)\n"
    "        --view V         iso (default), front (from +z), side (from +x),\n"
    "                         top (from +y)\n"
    "        --size WxH       picture size in pixels (default 800x600; a --sweep\n"
    "                         tile defaults to 400x320)\n"
    "        --original       draw the input mesh alone: grey, or in the file's own\n"
    "                         face colours (a 'polygonize --colors' output)\n"
    "        --side-by-side   the input and its polygonization side by side (the\n"
    "                         picture is twice as wide)\n"
    "        --edges          outline every input face (with --original, PNG only;\n"
    "                         on a polygon mesh this draws its polygons)\n"
    "        --sweep          one row: the model at eps 1.000, 0.985, 0.945 and\n"
    "                         0.905 with #P and C under each picture (Tables II-V)\n"
    "        --eps-list LIST  thresholds for --sweep and --html (comma-separated)\n"
    "        --html PAGE      a self-contained page: a card per threshold with its\n"
    "                         measures and the compression / area / volume plot\n"
    "        --supersample N  anti-aliasing, N x N samples per pixel (1..4, default 2)\n"
    "        --line-width W   boundary line width in pixels (default 1.5; 0 = none)\n"
    "\n"
    "Exit status: 0 ok, 1 when the mesh cannot be read, polygonized or the\n"
    "picture written, 2 on a usage error.\n";

enum {
    OPT_VIEW = 256,
    OPT_SIZE,
    OPT_ORIG,
    OPT_SBS,
    OPT_EDGES,
    OPT_SWEEP,
    OPT_LIST,
    OPT_HTML,
    OPT_SS,
    OPT_LW
};

#define MAX_EPS 64

typedef struct render_args {
    const char *mesh, *out, *html;
    double eps;
    double eps_list[MAX_EPS];
    int n_eps;
    uint32_t w, h;
    int size_given, eps_given, list_given, original, side_by_side, sweep;
    fct_render_opts ro;
} render_args;

static int parse_size(const char *s, uint32_t *w, uint32_t *h)
{
    char *end;
    errno = 0;
    unsigned long a = strtoul(s, &end, 10);
    if (end == s || (*end != 'x' && *end != 'X') || errno) return -1;
    const char *p = end + 1;
    unsigned long b = strtoul(p, &end, 10);
    if (end == p || *end || errno) return -1;
    if (a < 16 || b < 16 || a > 8192 || b > 8192) return -1;
    *w = (uint32_t)a;
    *h = (uint32_t)b;
    return 0;
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && !strcasecmp(s + n - k, suffix);
}

/* A polygonization of m at eps with everything else at the paper's defaults. */
typedef struct poly_run {
    fct_polygonization *p;
    fct_poly_view v;
    fct_poly_report rep;
} poly_run;

static int poly_run_make(poly_run *r, const fct_mesh *m, const fct_halfedge *he, double eps)
{
    fct_poly_opts po;
    fct_poly_opts_default(&po);
    po.eps = eps;
    memset(r, 0, sizeof *r);
    if (fct_poly_new(&r->p, m, he, &po) != 0 || fct_poly_report_get(&r->rep, r->p) != 0)
        return cli_error_last();
    fct_poly_view_get(&r->v, r->p);
    return CLI_OK;
}

/* One picture (PNG or SVG) of the model at a.eps, the input, or both. */
static int render_single(const render_args *a, const fct_mesh *m, const fct_halfedge *he)
{
    int svg = ends_with(a->out, ".svg");
    poly_run run = {0};
    int ret = CLI_FAIL;
    if (!a->original && poly_run_make(&run, m, he, a->eps) != CLI_OK) return CLI_FAIL;
    if (svg) {
        FILE *fp = strcmp(a->out, "-") ? fopen(a->out, "wb") : stdout;
        if (!fp) {
            cli_error("cannot write '%s': %s", a->out, strerror(errno));
            goto done;
        }
        int rc = fct_render_svg(fp, m, a->original ? NULL : &run.v, a->w, a->h, &a->ro);
        if (fp != stdout && fclose(fp) != 0 && rc == 0)
            rc = fct_error_set(FCT_ERR_IO, "write failed: %s", strerror(errno));
        if (rc) {
            char pre[1100];
            snprintf(pre, sizeof pre, "cannot write '%s'", a->out);
            fct_error_prefix(rc, pre);
            cli_error_last();
            goto done;
        }
        ret = CLI_OK;
        goto done;
    }
    fct_image *img = NULL;
    fct_render_opts ro = a->ro;
    uint32_t w = a->w;
    if (a->side_by_side) {
        ro.show = FCT_RENDER_SHOW_BOTH;
        w *= 2;
    }
    if (fct_image_new(&img, w, a->h, ro.background) != 0) {
        cli_error_last();
        goto done;
    }
    int rc = a->original ? fct_render_mesh(img, m, &ro) : fct_render_poly(img, m, &run.v, &ro);
    if (!rc) rc = fct_image_write_png(a->out, img);
    fct_image_free(img);
    if (rc) {
        cli_error_last();
        goto done;
    }
    ret = CLI_OK;
done:
    fct_poly_free(run.p);
    return ret;
}

static void caption_for(char *buf, size_t cap, double eps, const fct_poly_report *r)
{
    char e[40];
    cli_eps_text(e, sizeof e, eps);
    snprintf(buf, cap, "eps=%s\n#P=%u C=%.2f", e, r->n_polygons, r->compression);
}

/* The paper's table layout: one row of the model at each threshold. */
static int render_sweep(const render_args *a, const fct_mesh *m, const fct_halfedge *he)
{
    fct_image *tiles[MAX_EPS] = {NULL};
    char captions[MAX_EPS][64];
    const char *caps[MAX_EPS];
    int ret = CLI_FAIL;
    fct_image *grid = NULL;
    for (int i = 0; i < a->n_eps; i++) {
        poly_run run;
        if (poly_run_make(&run, m, he, a->eps_list[i]) != CLI_OK) goto done;
        int rc = fct_image_new(&tiles[i], a->w, a->h, a->ro.background);
        if (!rc) rc = fct_render_poly(tiles[i], m, &run.v, &a->ro);
        caption_for(captions[i], sizeof captions[i], a->eps_list[i], &run.rep);
        caps[i] = captions[i];
        fct_poly_free(run.p);
        if (rc) {
            cli_error_last();
            goto done;
        }
        cli_progress("render", (size_t)i + 1, (size_t)a->n_eps);
    }
    int scale = a->w >= 300 ? 2 : 1;
    if (fct_image_grid(&grid, (const fct_image *const *)tiles, caps, (uint32_t)a->n_eps, 0,
                       8 * scale, scale, cli_file_name(a->mesh), a->ro.background) != 0 ||
        fct_image_write_png(a->out, grid) != 0) {
        cli_error_last();
        goto done;
    }
    ret = CLI_OK;
done:
    fct_image_free(grid);
    for (int i = 0; i < a->n_eps; i++) fct_image_free(tiles[i]);
    return ret;
}

/* Table I's columns, one row per threshold. */
static void write_table(FILE *fp, const fct_poly_report *r, int n)
{
    static const char *const cols[9] = {"eps", "A", "%dA", "V", "%dV", "#v", "#P", "P_s", "C"};
    char(*buf)[32] = malloc(sizeof *buf * 9 * (size_t)n);
    const char **cells = malloc(sizeof *cells * 9 * (size_t)n);
    if (!buf || !cells) {
        free(buf);
        free(cells);
        return;
    }
    for (int i = 0; i < n; i++) {
        char(*b)[32] = buf + 9 * (size_t)i;
        int closed = isfinite(r[i].volume_out);
        cli_eps_text(b[0], 32, r[i].eps);
        snprintf(b[1], 32, "%.6g", r[i].area_out);
        snprintf(b[2], 32, "%.2f", fabs(r[i].dA_pct) < 0.005 ? 0.0 : r[i].dA_pct);
        if (closed) {
            snprintf(b[3], 32, "%.6g", r[i].volume_out);
            snprintf(b[4], 32, "%.2f", fabs(r[i].dV_pct) < 0.005 ? 0.0 : r[i].dV_pct);
        } else {
            snprintf(b[3], 32, "-");
            snprintf(b[4], 32, "-");
        }
        snprintf(b[5], 32, "%u", r[i].v_out);
        snprintf(b[6], 32, "%u", r[i].n_polygons);
        snprintf(b[7], 32, "%u", r[i].polygon_space);
        snprintf(b[8], 32, "%.3f", r[i].compression);
        for (int k = 0; k < 9; k++) cells[9 * (size_t)i + k] = b[k];
    }
    fct_html_table(fp, 9, cols, (uint32_t)n, cells);
    free(buf);
    free(cells);
}

/* The page's pictures and their captions: the input in grey first, then
 * one per threshold (png[0 .. n], freed by the caller), with each
 * polygonization's report into reps[i] and its measures into C, dA, dV. */
typedef struct page_cards {
    uint8_t *png[MAX_EPS + 1];
    char notes[MAX_EPS + 1][96], labels[MAX_EPS + 1][48];
    fct_html_card cards[MAX_EPS + 1];
    double eps[MAX_EPS], C[MAX_EPS], dA[MAX_EPS], dV[MAX_EPS];
    fct_poly_report reps[MAX_EPS];
} page_cards;

static int make_cards(page_cards *pc, const render_args *a, const fct_mesh *m,
                      const fct_halfedge *he)
{
    int n = a->n_eps;
    fct_render_opts ro = a->ro;
    size_t len0 = 0;
    if (fct_render_png_memory(&pc->png[0], &len0, m, NULL, a->w, a->h, &ro) != 0)
        return cli_error_last();
    pc->cards[0] = (fct_html_card){pc->png[0], len0, 0, NAN, "input", a->mesh, NULL};
    snprintf(pc->notes[0], sizeof pc->notes[0], "%u vertices, %u triangles", m->n_vertices,
             m->n_triangles);
    pc->cards[0].note = pc->notes[0];
    for (int i = 0; i < n; i++) {
        poly_run run;
        if (poly_run_make(&run, m, he, a->eps_list[i]) != CLI_OK) return CLI_FAIL;
        size_t len = 0;
        int rc = fct_render_png_memory(&pc->png[i + 1], &len, m, &run.v, a->w, a->h, &ro);
        pc->eps[i] = a->eps_list[i];
        pc->reps[i] = run.rep;
        pc->C[i] = run.rep.compression;
        pc->dA[i] = run.rep.dA_pct;
        pc->dV[i] = run.rep.dV_pct;
        char e[40];
        cli_eps_text(e, sizeof e, pc->eps[i]);
        snprintf(pc->labels[i + 1], sizeof pc->labels[i + 1], "eps %s", e);
        /* No "-0.00%" for changes that round to zero. */
        double pa = fabs(pc->dA[i]) < 0.005 ? 0.0 : pc->dA[i];
        double pv = fabs(pc->dV[i]) < 0.005 ? 0.0 : pc->dV[i];
        if (isfinite(pc->dV[i]))
            snprintf(pc->notes[i + 1], sizeof pc->notes[i + 1], "#P=%u C=%.3f dA=%.2f%% dV=%.2f%%",
                     run.rep.n_polygons, pc->C[i], pa, pv);
        else
            snprintf(pc->notes[i + 1], sizeof pc->notes[i + 1], "#P=%u C=%.3f dA=%.2f%%",
                     run.rep.n_polygons, pc->C[i], pa);
        pc->cards[i + 1] =
            (fct_html_card){pc->png[i + 1], len, 0, NAN, pc->labels[i + 1], NULL, pc->notes[i + 1]};
        fct_poly_free(run.p);
        if (rc) return cli_error_last();
        cli_progress("render", (size_t)i + 1, (size_t)n);
    }
    return CLI_OK;
}

/* Write the page to a->html: the cards, the measures, the plot `svg`. */
static int write_page(const render_args *a, const page_cards *pc, const char *svg)
{
    int n = a->n_eps;
    FILE *fp = strcmp(a->html, "-") ? fopen(a->html, "wb") : stdout;
    if (!fp) return cli_error("cannot write '%s': %s", a->html, strerror(errno));
    char title[512], sub[512];
    snprintf(title, sizeof title, "facetdb render: %s", cli_file_name(a->mesh));
    snprintf(sub, sizeof sub, "Polygonization (Saha & Biswas) at %d thresholds, %s view", n,
             fct_render_view_name(a->ro.view));
    fct_html_begin(fp, title, sub);
    fct_html_heading(fp, "Pictures");
    fct_html_cards(fp, pc->cards, (uint32_t)n + 1, NULL);
    fct_html_heading(fp, "Measures (Table I of the paper)");
    write_table(fp, pc->reps, n);
    fct_html_heading(fp, "Compression, area and volume change against the threshold");
    fct_html_raw(fp, "<div class=\"figure\">\n");
    /* Inline the plot without its XML declaration. */
    const char *body = strstr(svg, "<svg");
    fct_html_raw(fp, body ? body : svg);
    fct_html_raw(fp, "</div>\n");
    int rc = fct_html_end(fp);
    if (fp != stdout && fclose(fp) != 0 && rc == 0) rc = FCT_ERR_IO;
    if (rc) return cli_error("cannot write '%s': write failed", a->html);
    return CLI_OK;
}

/* The page: a card per threshold, the measures, then the sweep plot inline. */
static int render_html(const render_args *a, const fct_mesh *m, const fct_halfedge *he)
{
    int ret = CLI_FAIL, n = a->n_eps;
    page_cards *pc = calloc(1, sizeof *pc);
    char *svg = NULL;
    size_t svg_len = 0;
    if (!pc) return cli_error("out of memory");
    if (make_cards(pc, a, m, he) != CLI_OK) goto done;
    FILE *mem = open_memstream(&svg, &svg_len);
    if (!mem) {
        cli_error("out of memory");
        goto done;
    }
    int prc = fct_plot_sweep_svg(mem, NULL, (uint32_t)n, pc->eps, pc->C, pc->dA, pc->dV);
    fclose(mem);
    if (prc) {
        cli_error_last();
        goto done;
    }
    ret = write_page(a, pc, svg);
done:
    free(svg);
    for (int i = 0; i <= n; i++) free(pc->png[i]);
    free(pc);
    return ret;
}

static int parse_args(render_args *a, int argc, char **argv)
{
    static const struct option lo[] = {{"output", required_argument, NULL, 'o'},
                                       {"eps", required_argument, NULL, 'e'},
                                       {"view", required_argument, NULL, OPT_VIEW},
                                       {"size", required_argument, NULL, OPT_SIZE},
                                       {"original", no_argument, NULL, OPT_ORIG},
                                       {"side-by-side", no_argument, NULL, OPT_SBS},
                                       {"edges", no_argument, NULL, OPT_EDGES},
                                       {"sweep", no_argument, NULL, OPT_SWEEP},
                                       {"eps-list", required_argument, NULL, OPT_LIST},
                                       {"html", required_argument, NULL, OPT_HTML},
                                       {"supersample", required_argument, NULL, OPT_SS},
                                       {"line-width", required_argument, NULL, OPT_LW},
                                       {NULL, 0, NULL, 0}};
    memset(a, 0, sizeof *a);
    a->eps = 0.985;
    static const double paper_eps[4] = {1.0, 0.985, 0.945, 0.905};
    memcpy(a->eps_list, paper_eps, sizeof paper_eps);
    a->n_eps = 4;
    a->w = 800;
    a->h = 600;
    fct_render_opts_default(&a->ro);
    int c;
    long n;
    double d;
    int one;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":o:e:", lo, NULL)) != -1) {
        switch (c) {
        case 'o': a->out = optarg; break;
        case 'e':
            if ((c = cli_parse_eps(&a->eps, &one, 1, optarg, CLI_EPS_RENDER)) != CLI_OK) return c;
            a->eps_given = 1;
            break;
        case OPT_VIEW:
            if (fct_render_view_parse(&a->ro.view, optarg) != 0)
                return cli_usage_error("render", "%s", fct_last_error());
            break;
        case OPT_SIZE:
            if (parse_size(optarg, &a->w, &a->h))
                return cli_usage_error("render", "size '%s' is not WxH with sides 16..8192",
                                       optarg);
            a->size_given = 1;
            break;
        case OPT_ORIG: a->original = 1; break;
        case OPT_SBS: a->side_by_side = 1; break;
        case OPT_EDGES: a->ro.face_edges = 1; break;
        case OPT_SWEEP: a->sweep = 1; break;
        case OPT_LIST:
            if ((c = cli_parse_eps(a->eps_list, &a->n_eps, MAX_EPS, optarg, CLI_EPS_RENDER_LIST)) !=
                CLI_OK)
                return c;
            a->list_given = 1;
            break;
        case OPT_HTML: a->html = optarg; break;
        case OPT_SS:
            if (cli_parse_long(optarg, 1, 4, &n))
                return cli_usage_error("render", "supersampling '%s' is not in 1..4", optarg);
            a->ro.supersample = (int)n;
            break;
        case OPT_LW:
            if (cli_parse_doubles(optarg, &d, 1) != 1 || d < 0 || d > 50)
                return cli_usage_error("render", "line width '%s' is not in 0..50", optarg);
            a->ro.line_width = d;
            break;
        default: return cli_option_error("render", c, argv);
        }
    }
    if (optind != argc - 1)
        return cli_usage_error("render", optind >= argc ? "missing MESH" : "too many arguments");
    a->mesh = argv[optind];
    return CLI_OK;
}

/* The options must fit together and shape some output of the run; the
 * tile size of a sweep or page defaults smaller. */
static int check_args(render_args *a)
{
    if (!a->out && !a->html) return cli_usage_error("render", "missing -o OUT or --html PAGE");
    if (a->out && !ends_with(a->out, ".png") && !ends_with(a->out, ".svg"))
        return cli_usage_error("render", "output '%s' is neither .png nor .svg", a->out);
    if (a->original + a->side_by_side + a->sweep > 1)
        return cli_usage_error("render",
                               "--original, --side-by-side and --sweep exclude each other");
    if (a->out && ends_with(a->out, ".svg") && (a->side_by_side || a->sweep))
        return cli_usage_error("render", "--side-by-side and --sweep write PNG only");
    /* An option that shapes no picture of this run is a mistake to say, not
     * to drop. */
    if (a->ro.face_edges && !a->original)
        return cli_usage_error("render", "--edges outlines the input faces: it needs --original");
    if (a->ro.face_edges && a->out && ends_with(a->out, ".svg"))
        return cli_usage_error("render", "--edges draws into PNG only");
    if (a->list_given && !a->sweep && !a->html)
        return cli_usage_error("render", "--eps-list is for --sweep and --html");
    if (!(a->out && !a->sweep) && (a->eps_given || a->original || a->side_by_side))
        return cli_usage_error("render", "--eps, --original and --side-by-side are for the "
                                         "single picture (-o without --sweep)");
    if ((a->sweep || a->html) && !a->size_given) {
        a->w = 400;
        a->h = 320;
    }
    if (a->out && a->sweep) {
        /* The grid's width is known before any tile is drawn: refuse it here
         * rather than draw every tile (gigabytes for big ones) first. */
        long long pad = 8 * (a->w >= 300 ? 2 : 1), n = a->n_eps;
        long long W = n * (long long)a->w + (n + 1) * pad;
        if (W > FCT_IMAGE_MAX_SIDE)
            return cli_usage_error("render",
                                   "--sweep of %d thresholds %u pixels wide makes a grid %lld "
                                   "pixels wide (at most %u): give a smaller --size",
                                   a->n_eps, (unsigned)a->w, W, FCT_IMAGE_MAX_SIDE);
    }

    return CLI_OK;
}

int cmd_render(int argc, char **argv)
{
    render_args a;
    int ret = parse_args(&a, argc, argv);
    if (ret == CLI_OK) ret = check_args(&a);
    if (ret != CLI_OK) return ret;
    ret = CLI_FAIL;
    fct_mesh *m = NULL;
    fct_halfedge *he = NULL;
    if (fct_mesh_read(&m, a.mesh, FCT_FMT_AUTO) != 0 || fct_halfedge_new(&he, m) != 0) {
        ret = cli_error_last();
        goto done;
    }
    if (m->n_triangles == 0) {
        ret = cli_error("cannot render '%s': no faces", a.mesh);
        goto done;
    }
    ret = CLI_OK;
    if (a.out) ret = a.sweep ? render_sweep(&a, m, he) : render_single(&a, m, he);
    if (ret == CLI_OK && a.html) ret = render_html(&a, m, he);
done:
    fct_halfedge_free(he);
    fct_mesh_free(m);
    return ret;
}
