/* facetdb convert: placeholder until the command lands (its owner replaces this file). */
#include "cli.h"

const char cmd_convert_usage[] = "usage: facetdb convert (not built yet)\n";

int cmd_convert(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error("'convert' is not built yet");
}
