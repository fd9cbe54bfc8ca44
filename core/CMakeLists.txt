# vantage::core — the paper's math, no I/O. Ceres is used only inside this target's .cc files.
file(GLOB VANTAGE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(vantage_core STATIC ${VANTAGE_CORE_SOURCES})
add_library(vantage::core ALIAS vantage_core)
target_link_libraries(vantage_core
  PUBLIC vantage::flags Eigen3::Eigen vantage::octomap
  PRIVATE Ceres::ceres Threads::Threads)
