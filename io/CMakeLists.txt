# vantage::io — all bytes in and out: YAML options, maps, meshes, frames, the simulated camera
# (Embree), waypoint exports, reports.
file(GLOB VANTAGE_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(vantage_io STATIC ${VANTAGE_IO_SOURCES})
add_library(vantage::io ALIAS vantage_io)
target_link_libraries(vantage_io
  PUBLIC vantage::mission vantage::geometry vantage::core
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json embree vantage::geographiclib PNG::PNG ZLIB::ZLIB
          assimp::assimp PkgConfig::LIBZIP
          Threads::Threads)
target_compile_definitions(vantage_io PRIVATE VANTAGE_SHARE_DIR="${VANTAGE_SHARE_DIR}")
