add_library(interlock_gridgen
  src/grid_spec.cpp src/presets.cpp src/layout.cpp src/spheres.cpp src/bonds.cpp
  src/checks.cpp src/generate.cpp src/render.cpp src/cli.cpp)
target_include_directories(interlock_gridgen PUBLIC include)
target_link_libraries(interlock_gridgen PUBLIC interlock_core PRIVATE CLI11::CLI11)

add_executable(gridgen app/main.cpp)
target_link_libraries(gridgen PRIVATE interlock_gridgen)
