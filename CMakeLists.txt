cmake_minimum_required(VERSION 3.25)
project(vantage VERSION 0.1.0 LANGUAGES CXX)

# Vantage: next-best-view exploration planner. Layering (STYLE.md):
#   cli -> io -> mission -> geometry -> core
# Each folder is one library target whose link line restates that rule.

option(VANTAGE_WERROR "Treat compiler warnings as errors" OFF)
option(VANTAGE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VANTAGE_BUILD_TESTS "Build the test suite" ON)
option(VANTAGE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(VANTAGE_FUZZ "Build the libFuzzer targets of the parsers (clang; tests/fuzz, docs/fuzzing.md)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(octomap 1.9 REQUIRED)
find_package(CGAL 5.5 REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(ompl 1.5 REQUIRED)
find_package(embree 3.13 REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(assimp 5.2 REQUIRED)   # assimp::assimp (io/assimp_reader.cc only)
# Debian's libzip config names the zipcmp/zipmerge tools of libzip-tools and fails without them:
# use its pkg-config file instead (target PkgConfig::LIBZIP).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip>=1.7)
find_package(Threads REQUIRED)

# OMPL 1.5.2 exports only variables: wrap them once.
add_library(vantage_ompl INTERFACE IMPORTED)
target_include_directories(vantage_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(vantage_ompl INTERFACE ${OMPL_LIBRARIES})
add_library(vantage::ompl ALIAS vantage_ompl)

# OctoMap exports plain library names without a namespace.
add_library(vantage_octomap INTERFACE IMPORTED)
target_include_directories(vantage_octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(vantage_octomap INTERFACE ${OCTOMAP_LIBRARIES})
add_library(vantage::octomap ALIAS vantage_octomap)

# GeographicLib ships only a Find module.
add_library(vantage_geographiclib INTERFACE IMPORTED)
target_include_directories(vantage_geographiclib SYSTEM INTERFACE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(vantage_geographiclib INTERFACE ${GeographicLib_LIBRARIES})
add_library(vantage::geographiclib ALIAS vantage_geographiclib)

# Common warning and sanitizer flags, applied per target (never globally, so that CGAL's
# -frounding-math stays private to the hull).
add_library(vantage_flags INTERFACE)
target_compile_features(vantage_flags INTERFACE cxx_std_17)
target_compile_options(vantage_flags INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${VANTAGE_WERROR}>:-Werror>)
if(VANTAGE_SANITIZE)
  target_compile_options(vantage_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                 -fno-sanitize-recover=undefined)
  target_link_options(vantage_flags INTERFACE -fsanitize=address,undefined)
  # Eigen turns its plain-malloc path off under ASan (Memory.h tests __SANITIZE_ADDRESS__) and
  # falls back to its own offset allocator. Debian's libompl was built without ASan and frees
  # Eigen storage with plain free(), so mixed inline copies give a bad-free. glibc and ASan both
  # return 16-byte aligned blocks on x86-64, which is all Eigen needs here.
  target_compile_definitions(vantage_flags INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
target_include_directories(vantage_flags INTERFACE ${PROJECT_SOURCE_DIR})
add_library(vantage::flags ALIAS vantage_flags)

set(VANTAGE_SHARE_DIR "${PROJECT_SOURCE_DIR}/share")

add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(mission)
add_subdirectory(io)
add_subdirectory(cli)
add_subdirectory(examples)

if(VANTAGE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VANTAGE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(VANTAGE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
