add_library(interlock_solver
  src/particles.cpp src/neighbors.cpp src/walls.cpp src/interactions.cpp src/integrate.cpp
  src/engine.cpp src/contact/parallel_bond.cpp src/contact/registry.cpp src/bodies/grid.cpp src/bodies/clump.cpp src/scene.cpp src/setup.cpp src/checkpoint.cpp src/prepared_state.cpp src/runner.cpp
  src/placement.cpp src/protocols/registry.cpp src/protocols/rib_tension.cpp src/protocols/pullout.cpp src/protocols/prep.cpp src/protocols/grid_place.cpp
  src/protocols/layered.cpp src/protocols/direct_shear.cpp src/protocols/aperture_extension.cpp
  src/protocols/triaxial.cpp src/effects/registry.cpp src/effects/bond.cpp src/effects/contacts.cpp)

target_include_directories(interlock_solver PUBLIC include)
target_link_libraries(interlock_solver PUBLIC interlock_core OpenMP::OpenMP_CXX PRIVATE tomlplusplus::tomlplusplus)
target_compile_options(interlock_solver PRIVATE -O3 -march=x86-64-v2)

add_executable(solver app/main.cpp)
target_link_libraries(solver PRIVATE interlock_solver CLI11::CLI11)
