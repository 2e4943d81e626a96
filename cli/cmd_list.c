/* facetdb list: placeholder until the command lands (its owner replaces this file). */
#include "cli.h"

const char cmd_list_usage[] = "usage: facetdb list (not built yet)\n";

int cmd_list(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error("'list' is not built yet");
}
