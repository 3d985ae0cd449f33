find_package(CGAL REQUIRED)
find_package(assimp REQUIRED)
add_library(interlock_clumpgen
  src/mesh_io.cpp src/mesh_repair.cpp src/mass.cpp src/mesh_query.cpp src/fidelity.cpp
  src/spheres.cpp src/synth.cpp src/export.cpp src/build.cpp src/cli.cpp)
target_include_directories(interlock_clumpgen PUBLIC include)
target_link_libraries(interlock_clumpgen PUBLIC interlock_core PRIVATE CGAL::CGAL assimp::assimp
  CLI11::CLI11 OpenMP::OpenMP_CXX)

add_executable(clumpgen app/main.cpp)
target_link_libraries(clumpgen PRIVATE interlock_clumpgen)
