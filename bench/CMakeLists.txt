# Benchmarks: every bench/bench_*.c is an executable (not run by the tests);
# bench/perturb.c, the mesh perturbations of bench_descriptor, is a small
# library of its own.
add_library(bench_perturb STATIC ${CMAKE_CURRENT_SOURCE_DIR}/perturb.c)
target_include_directories(bench_perturb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_perturb PRIVATE facet_options PUBLIC facet_engine)

file(GLOB BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE facet_options facet_internal_headers facet_pipeline
                                        facet_render bench_perturb)
endforeach()
