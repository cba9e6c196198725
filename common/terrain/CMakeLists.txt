# The ground both plants simulate (terrain.yaml): heights, friction patches, the sampled grid.
add_library(pivot_terrain src/terrain.cpp src/terrain_loader.cpp)
target_include_directories(pivot_terrain PUBLIC include)
target_link_libraries(pivot_terrain PUBLIC pivot_yaml)
