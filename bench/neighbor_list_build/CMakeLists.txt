# neighbor_list_build: time of NeighborList::build on a dense polydisperse packing, rows shuffled,
# in another cell key's order (like the parallel DEM's rows) and in the list's own cell order.
add_executable(neighbor_list_build main.cpp)
target_link_libraries(neighbor_list_build PRIVATE tribofix_core tribofix_warnings)
set_target_properties(neighbor_list_build PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
