# vantage::mission — the decision loop over time, t_critical, return home, MissionPlan.
file(GLOB VANTAGE_MISSION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(vantage_mission STATIC ${VANTAGE_MISSION_SOURCES})
add_library(vantage::mission ALIAS vantage_mission)
target_link_libraries(vantage_mission
  PUBLIC vantage::geometry vantage::core
  PRIVATE Threads::Threads)
