# Every tests/test_*.c is one CTest executable named after the source it
# tests (test_util_*, test_engine_*, test_desc_*, test_render_* link their
# module only, test_db_* and test_pipeline the pipeline and all below it);
# tests/*_test_util.h hold what a module's tests share.  Every
# tests/cli_*.sh is an end-to-end test of the facetdb command.  Exit code 77 means "skipped" (for example when ../shared/data is
# absent).
set(FCT_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Shared test meshes (optional)")
set(FCT_TEST_ENV "FCT_SHARED_DATA=${FCT_SHARED_DATA};FCT_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp;FCT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

file(GLOB UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE facet_options facet_internal_headers)
  # Link only the module under test, so a module being edited elsewhere does
  # not stop another module's tests from building.
  if(name MATCHES "^test_util_")
    target_link_libraries(${name} PRIVATE facet_util)
  elseif(name MATCHES "^test_engine_")
    target_link_libraries(${name} PRIVATE facet_engine)
  elseif(name MATCHES "^test_desc_")
    target_link_libraries(${name} PRIVATE facet_descriptor)
  elseif(name MATCHES "^test_render_")
    target_link_libraries(${name} PRIVATE facet_render)
  else()
    target_link_libraries(${name} PRIVATE facet_pipeline facet_render)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "${FCT_TEST_ENV}")
endforeach()

file(GLOB CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.sh)
foreach(src ${CLI_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${src} $<TARGET_FILE:facetdb>)
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "${FCT_TEST_ENV}")
endforeach()

# The web page (web/) in headless Chromium against tests/web/mock_server.py,
# which answers the HTTP API with this facetdb. Skipped (77) without chromium
# or python3-websocket.
add_test(NAME web_page COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/web/browser_test.py --mock
         --facetdb $<TARGET_FILE:facetdb>)
set_tests_properties(web_page PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# The sources are laid out as .clang-format says (clang-format 14): fails
# when a file differs; skipped without clang-format 14 unless
# FCT_REQUIRE_FORMAT is set (scripts/test.sh sets it).
add_test(NAME format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_format.sh)
set_tests_properties(format PROPERTIES SKIP_RETURN_CODE 77)

if(FCT_FUZZ)
  add_subdirectory(fuzz)
endif()
