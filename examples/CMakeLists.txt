# Examples use public headers only.
add_executable(example_next_view next_view.cc)
target_link_libraries(example_next_view PRIVATE vantage::mission)

# Procedural building scenes (closed meshes of chosen size and shape) and the program that writes
# them as PLY; vantage::core brings the repository root as include path ("examples/...").
add_library(vantage_scenegen STATIC scene_generator.cc)
add_library(vantage::scenegen ALIAS vantage_scenegen)
target_link_libraries(vantage_scenegen PUBLIC vantage::core)
add_executable(vantage_generate_scene generate_scene.cc)
target_link_libraries(vantage_generate_scene PRIVATE vantage::scenegen vantage::io CLI11::CLI11)
