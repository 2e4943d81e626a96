/* facetdb sweep: placeholder until the command lands (its owner replaces this file). */
#include "cli.h"

const char cmd_sweep_usage[] = "usage: facetdb sweep (not built yet)\n";

int cmd_sweep(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error("'sweep' is not built yet");
}
