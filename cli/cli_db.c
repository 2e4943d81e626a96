/* Opening a database and reading one model for a command, the error
 * printed (cli.h). */
#include "cli.h"
#include "facet_db.h"

#include <stdio.h>

int cli_open_db(fct_db **db, const char *path, unsigned flags)
{
    if (fct_db_open(db, path, flags)) {
        fprintf(stderr, "facetdb: %s\n", fct_last_error());
        return 1;
    }
    return 0;
}

fct_db_models *cli_model_get(fct_db *db, int64_t id)
{
    fct_db_models *m = NULL;
    fct_db_filter f = {id, NULL, 0, 0};
    if (fct_db_models_new(&m, db, &f)) {
        fprintf(stderr, "facetdb: %s\n", fct_last_error());
        return NULL;
    }
    return m;
}
