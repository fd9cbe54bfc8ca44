# The vantage executable: CLI11 flags, exit codes, everything the operator sees.
file(GLOB VANTAGE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(vantage ${VANTAGE_CLI_SOURCES})
target_link_libraries(vantage PRIVATE vantage::io vantage::mission vantage::geometry vantage::core
                                      CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(vantage PRIVATE VANTAGE_VERSION="${PROJECT_VERSION}")
