# Examples use public headers only.
add_executable(example_next_view next_view.cc)
target_link_libraries(example_next_view PRIVATE vantage::mission)
