# libFuzzer targets of the file and text parsers (docs/fuzzing.md). Added by the top level only
# with -DVANTAGE_FUZZ=ON and clang; build them with `cmake --build B --target fuzz_all`, which
# compiles nothing of the planner.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VANTAGE_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14 "
                      "(the compiler is ${CMAKE_CXX_COMPILER_ID})")
endif()

set(VANTAGE_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                            -fno-omit-frame-pointer -O1 -g)

# The parsers and what they call, compiled with coverage and sanitizers. vantage::io itself would
# bring vantage::mission and vantage::geometry (CGAL, OMPL) and vantage::core's Ceres code, whole
# static libraries the parsers do not use, so the fuzz build compiles only these files. A parser
# that starts calling another file fails to link here: add that file.
set(VANTAGE_FUZZ_LIBRARY_SOURCES
  io/assimp_reader.cc io/atomic_file.cc io/config_io.cc io/export_common.cc io/flight_area_io.cc
  io/frame_io.cc io/geodetic.cc io/gltf_reader.cc io/map_io.cc io/mesh_io.cc io/pcd_io.cc io/plan_io.cc
  io/zip_reader.cc io/zip_writer.cc cli/session_protocol.cc
  core/octomap_convert.cc core/rank_one_ci.cc core/voxel_grid.cc)
list(TRANSFORM VANTAGE_FUZZ_LIBRARY_SOURCES PREPEND "${PROJECT_SOURCE_DIR}/")
add_library(vantage_fuzz_parsers STATIC ${VANTAGE_FUZZ_LIBRARY_SOURCES})
target_link_libraries(vantage_fuzz_parsers
  PUBLIC vantage::flags Eigen3::Eigen vantage::octomap
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json vantage::geographiclib PNG::PNG ZLIB::ZLIB
          assimp::assimp PkgConfig::LIBZIP Threads::Threads)
target_compile_definitions(vantage_fuzz_parsers PRIVATE VANTAGE_SHARE_DIR="${VANTAGE_SHARE_DIR}")
target_compile_options(vantage_fuzz_parsers PUBLIC -fsanitize=fuzzer-no-link ${VANTAGE_FUZZ_SANITIZERS})
target_link_options(vantage_fuzz_parsers INTERFACE -fsanitize=address,undefined)

set(VANTAGE_FUZZ_TARGETS mission_yaml depth_frame mesh point_cloud map flight_area session)
add_custom_target(fuzz_all)
foreach(name IN LISTS VANTAGE_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_${name}.cc)
  target_link_libraries(fuzz_${name} PRIVATE vantage_fuzz_parsers)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_all fuzz_${name})
endforeach()

target_link_libraries(fuzz_session PRIVATE nlohmann_json::nlohmann_json)

# Writes seed inputs with the writers of this build (`fuzz_seeds DIR` -> DIR/<target>/), so that
# `make fuzz` starts from files in the current formats (the map format changes with its version).
add_executable(fuzz_seeds fuzz_seeds.cc)
target_link_libraries(fuzz_seeds PRIVATE vantage_fuzz_parsers)
target_link_options(fuzz_seeds PRIVATE -fsanitize=fuzzer-no-link)
add_dependencies(fuzz_all fuzz_seeds)
