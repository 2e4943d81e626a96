/* facetdb index: placeholder until the command lands (its owner replaces this file). */
#include "cli.h"

const char cmd_index_usage[] = "usage: facetdb index (not built yet)\n";

int cmd_index(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error("'index' is not built yet");
}
