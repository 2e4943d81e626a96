cmake_minimum_required(VERSION 3.18)
project(facetdb VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FCT_WERROR "Treat warnings as errors" OFF)
option(FCT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FCT_BUILD_TESTS "Build the test suite" ON)
option(FCT_BUILD_BENCH "Build the benchmarks" ON)
option(FCT_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(FCT_DEBUG_CHECKS "Assert internal invariants (FCT_ASSERT; always on in Debug builds)" OFF)

# ---- dependencies (Debian packages) ---------------------------------------
find_package(Threads REQUIRED)
find_library(MATH_LIBRARY m)

find_package(SQLite3 QUIET)
if(NOT SQLite3_FOUND)
  message(FATAL_ERROR "SQLite 3 not found: install the Debian package 'libsqlite3-dev'")
endif()

# Debian's flann::flann target links the static C++ archive and fails from C;
# the shared libflann.so carries its own C++ runtime dependencies and links
# cleanly from a C program.
find_path(FLANN_INCLUDE_DIR flann/flann.h)
find_library(FLANN_LIBRARY NAMES flann NAMES_PER_DIR)
if(NOT FLANN_INCLUDE_DIR OR NOT FLANN_LIBRARY OR FLANN_LIBRARY MATCHES "\\.a$")
  message(FATAL_ERROR "FLANN (shared libflann.so and flann/flann.h) not found: install the Debian package 'libflann-dev'")
endif()
# db/db_index.c loads the library at run time (dlopen) by its SONAME, read
# from the library found here, so processes that never search do not pay
# for binding libstdc++ at every start.
set(FLANN_DUMP "")
if(CMAKE_OBJDUMP)
  execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${FLANN_LIBRARY} OUTPUT_VARIABLE FLANN_DUMP ERROR_QUIET)
endif()
string(REGEX MATCH "SONAME[ \t]+([^ \t\n]+)" FLANN_SONAME_MATCH "${FLANN_DUMP}")
if(FLANN_SONAME_MATCH AND CMAKE_MATCH_1)
  set(FLANN_SONAME ${CMAKE_MATCH_1})
else() # no objdump: the versioned file the development link points to
  get_filename_component(FLANN_REAL ${FLANN_LIBRARY} REALPATH)
  get_filename_component(FLANN_SONAME ${FLANN_REAL} NAME)
endif()
message(STATUS "FLANN: ${FLANN_LIBRARY} (loaded at run time as ${FLANN_SONAME})")

find_package(PNG QUIET)
if(NOT PNG_FOUND)
  message(FATAL_ERROR "libpng not found: install the Debian package 'libpng-dev'")
endif()

# ---- options every facetdb target takes ----------------------------------
# One INTERFACE target carries them, linked privately by each target below,
# so options are set per target and reach no foreign code.
add_library(facet_options INTERFACE)
# POSIX interfaces (clock_gettime, getopt_long, pthreads, fileno) on top of C11.
target_compile_definitions(facet_options INTERFACE _GNU_SOURCE
  $<$<OR:$<CONFIG:Debug>,$<BOOL:${FCT_DEBUG_CHECKS}>>:FCT_DEBUG_CHECKS=1>)
target_compile_options(facet_options INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${FCT_WERROR}>:-Werror>)
if(FCT_SANITIZE)
  target_compile_options(facet_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(facet_options INTERFACE -fsanitize=address,undefined)
endif()

# ---- the version, written once (project() above) -------------------------
configure_file(${PROJECT_SOURCE_DIR}/include/facet_version.h.in
               ${PROJECT_BINARY_DIR}/include/facet_version.h @ONLY)

# ---- modules ---------------------------------------------------------------
# Each module folder is one library; its sources are globbed so a new source
# file needs no edit here.  The public headers, one per module, live in
# include/ and are the only ones a library exposes; a module's internal
# headers stay in its folder (PRIVATE).  fct_add_module(NAME DIR) builds
# libNAME from DIR/*.c.
function(fct_add_module name dir)
  file(GLOB src CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.c)
  add_library(${name} STATIC ${src})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/include
                                            ${PROJECT_BINARY_DIR}/include
                                     PRIVATE ${PROJECT_SOURCE_DIR}/${dir})
  target_link_libraries(${name} PRIVATE facet_options)
endfunction()

fct_add_module(facet_util util)
target_link_libraries(facet_util PUBLIC Threads::Threads ${MATH_LIBRARY})

fct_add_module(facet_engine engine)
target_link_libraries(facet_engine PUBLIC facet_util)

fct_add_module(facet_descriptor descriptor)
target_link_libraries(facet_descriptor PUBLIC facet_engine)

fct_add_module(facet_db db)
target_include_directories(facet_db PRIVATE ${FLANN_INCLUDE_DIR})
target_compile_definitions(facet_db PRIVATE FCT_FLANN_SONAME="${FLANN_SONAME}")
target_link_libraries(facet_db PUBLIC facet_descriptor SQLite::SQLite3 ${CMAKE_DL_LIBS})

fct_add_module(facet_render render)
target_link_libraries(facet_render PUBLIC facet_engine PNG::PNG)

fct_add_module(facet_pipeline pipeline)
target_link_libraries(facet_pipeline PUBLIC facet_db)

# The internal headers of every module, for the tests and benchmarks that
# check or time a module's internals; never linked by a library.
add_library(facet_internal_headers INTERFACE)
target_include_directories(facet_internal_headers INTERFACE
  ${PROJECT_SOURCE_DIR}/util ${PROJECT_SOURCE_DIR}/engine ${PROJECT_SOURCE_DIR}/descriptor
  ${PROJECT_SOURCE_DIR}/db ${PROJECT_SOURCE_DIR}/render ${PROJECT_SOURCE_DIR}/pipeline)

file(GLOB CLI_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/*.c)
add_executable(facetdb ${CLI_SRC})
target_include_directories(facetdb PRIVATE ${PROJECT_SOURCE_DIR}/cli)
target_link_libraries(facetdb PRIVATE facet_options facet_pipeline facet_render)

if(FCT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FCT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
