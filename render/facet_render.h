/* facet_render.h - the one public header of facetdb's picture module
 * (software rasterizer, PNG/SVG/HTML).  Its owner fills this in. */
#ifndef FACET_RENDER_H
#define FACET_RENDER_H
#include "facet_engine.h"
#endif
