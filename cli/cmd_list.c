/* facetdb list: the models of a shape database. */
#include "cli.h"
#include "facet_pipeline.h"

#include <getopt.h>
#include <string.h>

const char cmd_list_usage[] = "usage: facetdb list --db DB [--json]\n"
                              "\n"
                              "One line per stored model: id, label, vertices, faces, area, path.\n"
                              "\n"
                              "  --db DB     the database (required)\n"
                              "  --json      an array of objects with every stored fact\n";

int cmd_list(int argc, char **argv)
{
    static const struct option longopts[] = {
        {"db", required_argument, NULL, 'd'}, {"json", no_argument, NULL, 'J'}, {NULL, 0, NULL, 0}};
    const char *db_path = NULL;
    int json = 0, c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":d:J", longopts, NULL)) != -1) {
        if (c == 'd') db_path = optarg;
        else if (c == 'J') json = 1;
        else return cli_option_error("list", c, argv);
    }
    if (!db_path) return cli_usage_error("list", "--db is required");
    if (optind < argc) return cli_usage_error("list", "unexpected argument '%s'", argv[optind]);
    fct_db *db = NULL;
    fct_db_models *m = NULL;
    if (cli_open_db(&db, db_path, FCT_DB_READONLY)) return CLI_FAIL;
    if (fct_db_models_new(&m, db, NULL)) {
        fct_db_free(db);
        return cli_error_last();
    }
    if (json) putchar('[');
    else
        printf("%6s  %-12s  %8s  %8s  %12s  %s\n", "id", "label", "vertices", "faces", "area",
               "path");
    for (size_t i = 0; i < m->n; i++) {
        const fct_db_model *x = &m->items[i];
        if (json) {
            printf("%s{\"id\":%lld,\"path\":", i ? "," : "", (long long)x->id);
            cli_json_string(stdout, x->path);
            printf(",\"name\":");
            cli_json_string(stdout, x->name);
            printf(",\"label\":");
            cli_json_string(stdout, x->label);
            printf(",\"hash\":\"%016llx\",\"size\":%lld,\"vertices\":%u,\"faces\":%u,"
                   "\"triangles\":%u,\"area\":",
                   (unsigned long long)x->hash, (long long)x->size, x->n_vertices, x->n_faces,
                   x->n_triangles);
            cli_json_number(stdout, x->area);
            printf(",\"volume\":");
            cli_json_number(stdout, x->volume);
            printf(",\"bbox\":[");
            for (int j = 0; j < 6; j++) {
                if (j) putchar(',');
                cli_json_number(stdout, j < 3 ? x->bbox_lo[j] : x->bbox_hi[j - 3]);
            }
            printf("],\"added\":");
            cli_json_number(stdout, x->added);
            putchar('}');
        } else {
            char qp[8192], ql[512];
            printf("%6lld  %-12s  %8u  %8u  %12.6g  %s\n", (long long)x->id,
                   cli_quoted(ql, sizeof ql, x->label), x->n_vertices, x->n_faces, x->area,
                   cli_quoted(qp, sizeof qp, x->path));
        }
    }
    if (json) printf("]\n");
    fct_db_models_free(m);
    fct_db_free(db);
    return CLI_OK;
}
