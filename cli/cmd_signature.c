/* facetdb signature: placeholder until the command lands (its owner replaces this file). */
#include "cli.h"

const char cmd_signature_usage[] = "usage: facetdb signature (not built yet)\n";

int cmd_signature(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return cli_error("'signature' is not built yet");
}
