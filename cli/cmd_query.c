/* facetdb query: placeholder until the command lands (its owner replaces this file). */
#include "cli.h"

const char cmd_query_usage[] = "usage: facetdb query (not built yet)\n";

int cmd_query(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error("'query' is not built yet");
}
