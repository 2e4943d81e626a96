# libFuzzer targets, one per reader (configure with -DFCT_FUZZ=ON and
# CMAKE_C_COMPILER=clang).  Run, e.g.:
#   build/tests/fuzz/fuzz_ply -max_total_time=600 tests/fuzz/corpus/ply
# The engine's reader sources are rebuilt here with coverage instrumentation.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FCT_FUZZ needs clang: configure with -DCMAKE_C_COMPILER=clang")
endif()
set(FUZZ_ENGINE_SRC
  ${CMAKE_SOURCE_DIR}/engine/mesh.c ${CMAKE_SOURCE_DIR}/engine/earclip.c
  ${CMAKE_SOURCE_DIR}/engine/parse_num.c ${CMAKE_SOURCE_DIR}/engine/error.c
  ${CMAKE_SOURCE_DIR}/engine/mesh_write.c)
file(GLOB FUZZ_IO_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/engine/mesh_io*.c)
add_library(facet_engine_fuzz STATIC ${FUZZ_ENGINE_SRC} ${FUZZ_IO_SRC})
target_include_directories(facet_engine_fuzz PUBLIC ${CMAKE_SOURCE_DIR}/engine)
target_compile_options(facet_engine_fuzz PRIVATE -fsanitize=fuzzer-no-link,address,undefined -g)
target_link_libraries(facet_engine_fuzz PUBLIC ${MATH_LIBRARY})
foreach(fmt off ply obj stl)
  string(TOUPPER ${fmt} FMT)
  add_executable(fuzz_${fmt} fuzz_reader.c)
  target_compile_definitions(fuzz_${fmt} PRIVATE FUZZ_FORMAT=FCT_FMT_${FMT})
  target_compile_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer,address,undefined -g)
  target_link_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${fmt} PRIVATE facet_engine_fuzz)
endforeach()
