/* facetdb eval: leave-one-out retrieval scores (Princeton Shape Benchmark
 * measures, fct_eval_new) over the labelled models of a database. */
#include "cli.h"
#include "pipeline.h"

#include <getopt.h>
#include <stdlib.h>
#include <string.h>

const char cmd_eval_usage[] =
    "usage: facetdb eval --db DB [--kind poly|d2|combo|all] [--json]\n"
    "                    [--matrix FILE.bin --cla FILE.cla]\n"
    "\n"
    "Leave-one-out over every labelled model that has a vector of the kind: each\n"
    "model queries all the others by the kind's distance (L1).  Prints Nearest\n"
    "Neighbour, First and Second Tier, E-measure (top 32), normalised DCG and mAP\n"
    "with the Princeton Shape Benchmark's definitions, averaged over queries\n"
    "(micro), over classes (macro) and per class.  Classes of one model are not\n"
    "queries.\n"
    "  --kind K          descriptor kind, or 'all' (default) for every stored kind\n"
    "  --json            machine-readable output\n"
    "  --matrix FILE     write the N x N distance matrix (float32, psbTable's binary\n"
    "                    format; rows in model id order); needs a single --kind\n"
    "  --cla FILE        write the PSB class file (model ids are database ids)\n";

/* The labelled rows of v, their classes renumbered 0..n_classes-1. */
typedef struct eval_set {
    uint32_t n, n_classes;
    size_t *row;          /* rows of v */
    uint32_t *label;      /* compact class ids */
    uint32_t *ids;        /* database ids (for the .cla) */
    const char **names;   /* n_classes names, borrowed from v */
} eval_set;

static void set_free(eval_set *s)
{
    free(s->row);
    free(s->label);
    free(s->ids);
    free(s->names);
}

static int set_build(eval_set *s, const fct_db_vectors *v)
{
    memset(s, 0, sizeof *s);
    uint32_t *map = malloc(sizeof(uint32_t) * (v->n_labels ? v->n_labels : 1));
    s->row = malloc(sizeof(size_t) * (v->n ? v->n : 1));
    s->label = malloc(sizeof(uint32_t) * (v->n ? v->n : 1));
    s->ids = malloc(sizeof(uint32_t) * (v->n ? v->n : 1));
    s->names = malloc(sizeof(char *) * (v->n_labels ? v->n_labels : 1));
    if (!map || !s->row || !s->label || !s->ids || !s->names) {
        free(map);
        return fct_error_set(FCT_ERR_NOMEM, "eval: out of memory");
    }
    for (uint32_t c = 0; c < v->n_labels; c++) map[c] = FCT_NONE;
    for (size_t i = 0; i < v->n; i++) {
        uint32_t c = v->labels[i];
        if (c == FCT_NONE || c >= v->n_labels) continue;
        if (map[c] == FCT_NONE) {
            map[c] = s->n_classes;
            s->names[s->n_classes++] = v->label_names[c];
        }
        s->row[s->n] = i;
        s->label[s->n] = map[c];
        s->ids[s->n] = (uint32_t)v->ids[i];
        s->n++;
    }
    free(map);
    return FCT_OK;
}

static void json_scores(const char *key, const fct_eval_scores *s)
{
    const char *names[6] = {"nn", "ft", "st", "e", "dcg", "map"};
    const double vals[6] = {s->nn, s->ft, s->st, s->em, s->dcg, s->map};
    printf("\"%s\":{", key);
    for (int i = 0; i < 6; i++) {
        printf("%s\"%s\":", i ? "," : "", names[i]);
        cli_json_number(stdout, vals[i]);
    }
    printf("}");
}

static void text_scores(const char *name, int size, const fct_eval_scores *s)
{
    if (size >= 0) printf("%-14s %5d", name, size);
    else printf("%-14s %5s", name, "");
    printf("  %.3f  %.3f  %.3f  %.3f  %.3f  %.3f\n", s->nn, s->ft, s->st, s->em, s->dcg, s->map);
}

/* Evaluate one kind; prints its table.  Returns CLI_OK, CLI_FAIL, or -1 when
 * the kind has no labelled vectors (skipped with --kind all). */
static int eval_kind(fct_db *db, fct_desc_kind kind, int json, int first, const char *matrix,
                     const char *cla, int required)
{
    fct_db_vectors *v = NULL;
    eval_set s;
    float *dist = NULL;
    fct_eval_result *r = NULL;
    int rc = CLI_FAIL;
    memset(&s, 0, sizeof s);
    if (fct_db_vectors_load(&v, db, kind)) return cli_error_last();
    if (set_build(&s, v)) {
        cli_error_last();
        goto done;
    }
    if (s.n < 2) {
        rc = -1;
        if (required)
            rc = cli_error("eval: database has %u labelled models with a '%s' vector; need two",
                           (unsigned)s.n, fct_desc_kind_name(kind));
        goto done;
    }
    if (s.n > 30000) {
        rc = cli_error("eval: %u models make a distance matrix too large for leave-one-out",
                       (unsigned)s.n);
        goto done;
    }
    dist = malloc(sizeof(float) * (size_t)s.n * s.n);
    if (!dist) {
        rc = cli_error("eval: out of memory for a %u x %u matrix", (unsigned)s.n, (unsigned)s.n);
        goto done;
    }
    for (uint32_t i = 0; i < s.n; i++) {
        const float *a = v->data + s.row[i] * v->dim;
        dist[(size_t)i * s.n + i] = 0;
        for (uint32_t j = i + 1; j < s.n; j++) {
            float d = fct_desc_distance(kind, a, v->data + s.row[j] * v->dim, v->dim);
            dist[(size_t)i * s.n + j] = dist[(size_t)j * s.n + i] = d;
        }
    }
    if (fct_eval_new(&r, dist, s.label, s.n, s.n_classes)) {
        cli_error_last();
        goto done;
    }
    if (matrix && fct_eval_write_matrix(matrix, dist, s.n)) {
        cli_error_last();
        goto done;
    }
    if (cla && fct_eval_write_cla(cla, s.label, s.n, s.n_classes, s.names, s.ids)) {
        cli_error_last();
        goto done;
    }
    const char *kn = fct_desc_kind_name(kind);
    if (json) {
        printf("%s{\"kind\":\"%s\",\"version\":%u,\"dim\":%u,\"models\":%u,\"classes\":%u,",
               first ? "" : ",", kn, (unsigned)v->version, (unsigned)v->dim, (unsigned)s.n,
               (unsigned)s.n_classes);
        json_scores("micro", &r->micro);
        printf(",");
        json_scores("macro", &r->macro);
        printf(",\"per_class\":[");
        for (uint32_t c = 0; c < s.n_classes; c++) {
            printf("%s{\"class\":", c ? "," : "");
            cli_json_string(stdout, s.names[c]);
            printf(",\"size\":%u,", (unsigned)r->class_size[c]);
            json_scores("scores", &r->per_class[c]);
            printf("}");
        }
        printf("]}");
    } else {
        if (!first) printf("\n");
        printf("kind %s (version %u, dim %u): %u labelled models, %u classes\n", kn,
               (unsigned)v->version, (unsigned)v->dim, (unsigned)s.n, (unsigned)s.n_classes);
        printf("%-14s %5s  %-5s  %-5s  %-5s  %-5s  %-5s  %-5s\n", "", "size", "NN", "FT", "ST",
               "E", "DCG", "mAP");
        text_scores("micro", (int)s.n, &r->micro);
        text_scores("macro", -1, &r->macro);
        for (uint32_t c = 0; c < s.n_classes; c++)
            text_scores(s.names[c], (int)r->class_size[c], &r->per_class[c]);
    }
    rc = CLI_OK;
done:
    fct_eval_free(r);
    free(dist);
    set_free(&s);
    fct_db_vectors_free(v);
    return rc;
}

int cmd_eval(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"db", required_argument, NULL, 'd'},     {"kind", required_argument, NULL, 'k'},
        {"json", no_argument, NULL, 'J'},         {"matrix", required_argument, NULL, 'm'},
        {"cla", required_argument, NULL, 'c'},    {NULL, 0, NULL, 0}};
    const char *db_path = NULL, *kind_name = "all", *matrix = NULL, *cla = NULL;
    int json = 0, c;
    optind = 1;
    while ((c = getopt_long(argc, argv, "d:k:J", longopts, NULL)) != -1) {
        switch (c) {
        case 'd': db_path = optarg; break;
        case 'k': kind_name = optarg; break;
        case 'J': json = 1; break;
        case 'm': matrix = optarg; break;
        case 'c': cla = optarg; break;
        default: return cli_usage_error("eval", "unknown option");
        }
    }
    if (optind < argc) return cli_usage_error("eval", "unexpected argument '%s'", argv[optind]);
    if (!db_path) return cli_usage_error("eval", "--db is required");
    fct_desc_kind kinds[PIPELINE_MAX_KINDS];
    uint32_t nk;
    int all = !strcmp(kind_name, "all");
    if (all) {
        nk = pipeline_kinds(kinds, PIPELINE_MAX_KINDS);
    } else {
        if (fct_desc_kind_parse(kind_name, &kinds[0])) return cli_usage_error("eval", "%s", fct_last_error());
        nk = 1;
    }
    if ((matrix || cla) && all)
        return cli_usage_error("eval", "--matrix and --cla need a single --kind");
    fct_db *db = NULL;
    if (pipeline_open_db(&db, db_path, FCT_DB_READONLY)) return CLI_FAIL;
    if (fct_db_begin_read(db)) {
        fct_db_close(db);
        return cli_error_last();
    }
    int rc = CLI_OK, done_any = 0;
    if (json) printf("{\"db\":"), cli_json_string(stdout, db_path), printf(",\"kinds\":[");
    for (uint32_t k = 0; k < nk && rc == CLI_OK; k++) {
        int r = eval_kind(db, kinds[k], json, !done_any, matrix, cla, !all);
        if (r == CLI_OK) done_any = 1;
        else if (r != -1) rc = r;
    }
    if (json) printf("]}\n");
    if (rc == CLI_OK && !done_any)
        rc = cli_error("eval: no labelled models with descriptor vectors in '%s'", db_path);
    fct_db_close(db);
    return rc;
}
