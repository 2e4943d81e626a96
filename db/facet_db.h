/* facet_db.h - the one public header of facetdb's database module (SQLite
 * store + FLANN index).  Its owner fills this in. */
#ifndef FACET_DB_H
#define FACET_DB_H
#include "facet_descriptor.h"
#endif
