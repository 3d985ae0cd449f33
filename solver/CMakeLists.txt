add_library(interlock_solver
  src/particles.cpp src/neighbors.cpp src/walls.cpp src/interactions.cpp src/integrate.cpp
  src/engine.cpp src/contact/parallel_bond.cpp src/bodies/grid.cpp)
target_include_directories(interlock_solver PUBLIC include)
target_link_libraries(interlock_solver PUBLIC interlock_core OpenMP::OpenMP_CXX)
target_compile_options(interlock_solver PRIVATE -O3 -march=x86-64-v2)
