/* facetdb convert: any reader to any writer. */
#include "cli.h"
#include "facet_engine.h"

#include <getopt.h>
#include <string.h>

const char cmd_convert_usage[] =
    "usage: facetdb convert [options] IN OUT\n"
    "\n"
    "Read a mesh (OFF, PLY, OBJ or STL; format from the extension, or the content\n"
    "when the extension is missing or wrong) and write it in another format.\n"
    "Polygon faces are kept as polygons (STL gets their triangles).  '-' reads\n"
    "standard input or writes standard output.\n"
    "\n"
    "options:\n"
    "  --from off|ply|obj|stl  format of IN (default: detect)\n"
    "  --format off|ply|obj|stl  format of OUT (default: OUT's extension, else off)\n"
    "  --binary                binary PLY or STL\n"
    "  --big-endian            binary PLY in big-endian byte order (implies --binary)\n"
    "  --no-colors             do not write per-face colours\n"
    "  -h, --help              this text\n";

static int parse_format(const char *s, fct_format *out)
{
    static const fct_format all[] = {FCT_FMT_OFF, FCT_FMT_PLY, FCT_FMT_OBJ, FCT_FMT_STL};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        if (!strcmp(s, fct_format_name(all[i]))) {
            *out = all[i];
            return 0;
        }
    return -1;
}

int cmd_convert(int argc, char **argv)
{
    static const struct option opts[] = {{"format", required_argument, NULL, 'f'},
                                         {"from", required_argument, NULL, 'F'},
                                         {"binary", no_argument, NULL, 'b'},
                                         {"big-endian", no_argument, NULL, 'B'},
                                         {"no-colors", no_argument, NULL, 'C'},
                                         {"help", no_argument, NULL, 'h'},
                                         {NULL, 0, NULL, 0}};
    fct_mesh_write_opts wo = {FCT_FMT_AUTO, 0, 0, 1};
    fct_format in_fmt = FCT_FMT_AUTO;
    int c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        switch (c) {
        case 'f':
            if (parse_format(optarg, &wo.format))
                return cli_usage_error("convert", "unknown format '%s'", optarg);
            break;
        case 'F':
            if (parse_format(optarg, &in_fmt))
                return cli_usage_error("convert", "unknown format '%s'", optarg);
            break;
        case 'b': wo.binary = 1; break;
        case 'B': wo.binary = wo.big_endian = 1; break;
        case 'C': wo.colors = 0; break;
        case 'h': fputs(cmd_convert_usage, stdout); return CLI_OK;
        default: return cli_option_error("convert", c, argv);
        }
    }
    if (argc - optind != 2)
        return cli_usage_error("convert", "expected IN and OUT, got %d argument(s)", argc - optind);
    const char *in = argv[optind], *out = argv[optind + 1];
    if (wo.format == FCT_FMT_AUTO) wo.format = fct_format_from_path(out);
    if (wo.format == FCT_FMT_AUTO) wo.format = FCT_FMT_OFF;
    if (wo.big_endian && wo.format != FCT_FMT_PLY)
        return cli_usage_error("convert", "--big-endian applies to PLY only");
    if (wo.binary && wo.format != FCT_FMT_PLY && wo.format != FCT_FMT_STL)
        return cli_usage_error("convert", "--binary applies to PLY and STL only");
    fct_mesh *m = NULL;
    if (fct_mesh_read(&m, in, in_fmt)) return cli_error_last();
    int rc = fct_mesh_write(out, m, &wo);
    fct_mesh_free(m);
    return rc ? cli_error_last() : CLI_OK;
}
