/* facetdb remove: delete models (by id or path) from a shape database. */
#include "cli.h"
#include "pipeline.h"

#include <getopt.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

const char cmd_remove_usage[] =
    "usage: facetdb remove --db DB ID|PATH...\n"
    "\n"
    "Delete the models with these ids or paths, with their polygons and vectors,\n"
    "in one transaction.  An argument that names an existing file, or is not a\n"
    "number, is taken as a path.\n";

int cmd_remove(int argc, char **argv)
{
    static const struct option longopts[] = {{"db", required_argument, NULL, 'd'},
                                             {NULL, 0, NULL, 0}};
    const char *db_path = NULL;
    int c;
    optind = 1;
    while ((c = getopt_long(argc, argv, "d:", longopts, NULL)) != -1) {
        if (c == 'd') db_path = optarg;
        else return cli_usage_error("remove", NULL);
    }
    if (!db_path) return cli_usage_error("remove", "--db is required");
    if (optind >= argc) return cli_usage_error("remove", "give ids or paths to remove");
    fct_db *db = NULL;
    if (pipeline_open_db(&db, db_path, 0)) return CLI_FAIL;
    if (fct_db_begin(db)) {
        fct_db_close(db);
        return cli_error_last();
    }
    int rc = CLI_OK, n = 0;
    for (int i = optind; i < argc; i++) {
        long id = 0;
        struct stat sb;
        const char *arg = argv[i];
        if (stat(arg, &sb) == 0 || cli_parse_long(arg, 1, 0x7fffffffffffffffL, &id)) {
            char *abs = cli_stored_path(arg);
            fct_db_models *m = NULL;
            fct_db_filter f = {0, abs ? abs : arg, 0, 0};
            int st = fct_db_models_get(&m, db, &f);
            free(abs);
            id = !st && m->n ? (long)m->items[0].id : 0;
            fct_db_models_free(m);
            if (st) {
                rc = cli_error_last();
                break;
            }
            if (!id) {
                rc = cli_error("database '%s' holds no model with path '%s'", db_path, arg);
                continue;
            }
        }
        if (fct_db_remove(db, id)) {
            rc = cli_error_last();
            continue;
        }
        printf("removed model %ld\n", id);
        n++;
    }
    if (fct_db_commit(db)) rc = cli_error_last();
    else printf("%d model%s removed\n", n, n == 1 ? "" : "s");
    fct_db_close(db);
    return rc;
}
