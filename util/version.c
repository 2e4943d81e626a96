/* The library's version, written once in CMakeLists.txt (project()). */
#include "facet_util.h"

const char *fct_version(void) { return FCT_VERSION_STRING; }
