# vantage::geometry — where the drone may go: hull (CGAL, in hull.cc only), candidates,
# clearance and paths (OMPL).
file(GLOB VANTAGE_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(vantage_geometry STATIC ${VANTAGE_GEOMETRY_SOURCES})
add_library(vantage::geometry ALIAS vantage_geometry)
target_link_libraries(vantage_geometry
  PUBLIC vantage::core
  PRIVATE CGAL::CGAL vantage::ompl)
# CGAL's -frounding-math only where CGAL is compiled.
