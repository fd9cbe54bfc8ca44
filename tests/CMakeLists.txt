find_package(GTest 1.12 REQUIRED)
include(GoogleTest)

# The OGC KML 2.2 schema for the KML exporter's validation test (not vendored: tests/data/formats/SOURCES.md).
set(VANTAGE_KML_SCHEMA_DIR "${PROJECT_SOURCE_DIR}/../shared/formats/schemas/kml22" CACHE PATH
    "Folder holding ogckml22.xsd (the KML validation test is skipped without it)")

# One test program per folder of the tree; each *_test.cc in tests/<folder>/ joins it.
function(vantage_test_program name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    VANTAGE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    VANTAGE_SHARE_DIR="${VANTAGE_SHARE_DIR}"
    VANTAGE_FORMATS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/formats"
    VANTAGE_KML_SCHEMA_DIR="${VANTAGE_KML_SCHEMA_DIR}"
    VANTAGE_BINARY="$<TARGET_FILE:vantage>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

vantage_test_program(core_tests core vantage::core)
vantage_test_program(geometry_tests geometry vantage::geometry)
vantage_test_program(mission_tests mission vantage::mission)
vantage_test_program(io_tests io vantage::io nlohmann_json::nlohmann_json yaml-cpp assimp::assimp)
vantage_test_program(cli_tests cli vantage::io nlohmann_json::nlohmann_json)
vantage_test_program(examples_tests examples vantage::scenegen vantage::io nlohmann_json::nlohmann_json)
if(TARGET examples_tests)
  target_compile_definitions(examples_tests PRIVATE
    VANTAGE_GENERATOR_BINARY="$<TARGET_FILE:vantage_generate_scene>")
  add_dependencies(examples_tests vantage_generate_scene vantage)
endif()
if(TARGET cli_tests)
  add_dependencies(cli_tests vantage)
endif()

# report.html in headless Chromium (tests/browser/headless.sh; skipped where none is installed), and
# the report command. COST: each test runs vantage and Chromium for some seconds: started early.
add_executable(browser_tests ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_browser_test.cc)
target_link_libraries(browser_tests PRIVATE vantage::io nlohmann_json::nlohmann_json PNG::PNG GTest::gtest
                                            GTest::gtest_main)
target_compile_definitions(browser_tests PRIVATE
  VANTAGE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  VANTAGE_BROWSER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/browser"
  VANTAGE_BINARY="$<TARGET_FILE:vantage>")
add_dependencies(browser_tests vantage)
gtest_discover_tests(browser_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 COST 200 LABELS report)

# The example must keep building and running.
add_test(NAME example_next_view COMMAND example_next_view)

# Every ```sh block of the README runs as printed, in order, in a fresh folder (vantage and the
# examples' programs on PATH).
add_test(NAME readme_examples
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme/run_examples.sh ${PROJECT_SOURCE_DIR}/README.md
                 $<TARGET_FILE_DIR:vantage>)
# COST: the longest test (some 2 min), started first so that it overlaps the others.
set_tests_properties(readme_examples PROPERTIES TIMEOUT 1200 COST 1000)
