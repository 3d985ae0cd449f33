add_executable(unit_tests main.cpp test_units_params.cpp test_grid_geometry.cpp
  test_grid_bonds.cpp test_specimen_io.cpp test_gridgen_cli.cpp test_clump_mesh.cpp
  test_clump_spheres.cpp test_clumpgen_cli.cpp test_postproc.cpp test_porosity.cpp)
target_link_libraries(unit_tests PRIVATE interlock_gridgen interlock_clumpgen interlock_postproc Catch2::Catch2)
target_compile_definitions(unit_tests PRIVATE GRIDGEN_EXE="$<TARGET_FILE:gridgen>"
  CLUMPGEN_EXE="$<TARGET_FILE:clumpgen>" POSTPROC_EXE="$<TARGET_FILE:postproc>")
add_dependencies(unit_tests gridgen clumpgen postproc)
catch_discover_tests(unit_tests)
