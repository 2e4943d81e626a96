/* facetdb remove: placeholder until the command lands (its owner replaces this file). */
#include "cli.h"

const char cmd_remove_usage[] = "usage: facetdb remove (not built yet)\n";

int cmd_remove(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error("'remove' is not built yet");
}
