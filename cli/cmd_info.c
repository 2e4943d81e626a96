/* facetdb info: placeholder until the command lands (its owner replaces this file). */
#include "cli.h"

const char cmd_info_usage[] = "usage: facetdb info (not built yet)\n";

int cmd_info(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error("'info' is not built yet");
}
