# Benchmarks: every bench/bench_*.c is an executable (not run by the tests).
file(GLOB BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${FLANN_INCLUDE_DIR})
  target_link_libraries(${name} PRIVATE facet_db facet_render facet_descriptor facet_engine Threads::Threads)
endforeach()
