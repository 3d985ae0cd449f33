add_executable(unit_tests main.cpp test_units_params.cpp test_grid_geometry.cpp
  test_grid_bonds.cpp test_specimen_io.cpp test_gridgen_cli.cpp)
target_link_libraries(unit_tests PRIVATE interlock_gridgen Catch2::Catch2)
target_compile_definitions(unit_tests PRIVATE GRIDGEN_EXE="$<TARGET_FILE:gridgen>")
add_dependencies(unit_tests gridgen)
catch_discover_tests(unit_tests)
