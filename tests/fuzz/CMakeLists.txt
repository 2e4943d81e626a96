# libFuzzer targets: one per reader, and fuzz_poly for the whole
# read -> half-edge -> polygonize path (configure with -DFCT_FUZZ=ON and
# CMAKE_C_COMPILER=clang).  Run, e.g.:
#   build/tests/fuzz/fuzz_ply -max_total_time=600 tests/fuzz/corpus/ply
# The engine's and util's sources are rebuilt here with coverage
# instrumentation.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FCT_FUZZ needs clang: configure with -DCMAKE_C_COMPILER=clang")
endif()
# Every engine and util source (the poly target needs them all; the reader
# targets link only the objects they use from the static library).
file(GLOB FUZZ_ENGINE_SRC CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/*.c
     ${PROJECT_SOURCE_DIR}/util/*.c)
add_library(facet_engine_fuzz STATIC ${FUZZ_ENGINE_SRC})
target_include_directories(facet_engine_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/include
                           ${PROJECT_BINARY_DIR}/include PRIVATE ${PROJECT_SOURCE_DIR}/engine)
target_compile_options(facet_engine_fuzz PRIVATE -fsanitize=fuzzer-no-link,address,undefined -g)
target_link_libraries(facet_engine_fuzz PRIVATE facet_options PUBLIC Threads::Threads ${MATH_LIBRARY})
foreach(fmt off ply obj stl poly)
  string(TOUPPER ${fmt} FMT)
  if(fmt STREQUAL "poly")
    add_executable(fuzz_poly fuzz_poly.c)
  else()
    add_executable(fuzz_${fmt} fuzz_reader.c)
    target_compile_definitions(fuzz_${fmt} PRIVATE FUZZ_FORMAT=FCT_FMT_${FMT})
  endif()
  target_compile_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer,address,undefined -g)
  target_link_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${fmt} PRIVATE facet_options facet_internal_headers facet_engine_fuzz)
endforeach()
