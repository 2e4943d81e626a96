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

# POSIX interfaces (clock_gettime, getopt_long, pthreads, fileno) on top of C11.
add_compile_definitions(_GNU_SOURCE)
add_compile_options(-Wall -Wextra -Wpedantic)
if(FCT_WERROR)
  add_compile_options(-Werror)
endif()
if(FCT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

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
# for binding libstdc++ (5.7 ms at every start).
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

# ---- modules ---------------------------------------------------------------
# Each module folder is one library; its sources are globbed so a new source
# file needs no edit here.
file(GLOB ENGINE_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/engine/*.c)
add_library(facet_engine STATIC ${ENGINE_SRC})
target_include_directories(facet_engine PUBLIC ${CMAKE_SOURCE_DIR}/engine)
target_link_libraries(facet_engine PUBLIC ${MATH_LIBRARY})

file(GLOB DESCRIPTOR_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/descriptor/*.c)
add_library(facet_descriptor STATIC ${DESCRIPTOR_SRC})
target_include_directories(facet_descriptor PUBLIC ${CMAKE_SOURCE_DIR}/descriptor)
target_link_libraries(facet_descriptor PUBLIC facet_engine)

file(GLOB DB_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/db/*.c)
add_library(facet_db STATIC ${DB_SRC})
target_include_directories(facet_db PUBLIC ${CMAKE_SOURCE_DIR}/db)
target_include_directories(facet_db PRIVATE ${FLANN_INCLUDE_DIR})
target_compile_definitions(facet_db PRIVATE FCT_FLANN_SONAME="${FLANN_SONAME}")
target_link_libraries(facet_db PUBLIC facet_descriptor SQLite::SQLite3 ${CMAKE_DL_LIBS} Threads::Threads)

file(GLOB RENDER_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/render/*.c)
add_library(facet_render STATIC ${RENDER_SRC})
target_include_directories(facet_render PUBLIC ${CMAKE_SOURCE_DIR}/render)
target_link_libraries(facet_render PUBLIC facet_engine PNG::PNG)

file(GLOB CLI_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/*.c)
add_executable(facetdb ${CLI_SRC})
target_include_directories(facetdb PRIVATE ${CMAKE_SOURCE_DIR}/cli)
target_link_libraries(facetdb PRIVATE facet_db facet_render facet_descriptor facet_engine Threads::Threads)

if(FCT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FCT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
