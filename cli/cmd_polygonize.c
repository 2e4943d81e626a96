/* facetdb polygonize: placeholder until the command lands (its owner replaces this file). */
#include "cli.h"

const char cmd_polygonize_usage[] = "usage: facetdb polygonize (not built yet)\n";

int cmd_polygonize(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error("'polygonize' is not built yet");
}
