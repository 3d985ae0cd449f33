add_executable(verification_tests ../unit/main.cpp test_contact_closed_form.cpp test_wall_closed_form.cpp
  test_bond_closed_form.cpp test_clump_closed_form.cpp test_solver_runs.cpp test_protocols.cpp
  test_direct_shear.cpp test_triaxial.cpp test_effects.cpp test_prepared_state.cpp test_thread_ranges.cpp)
target_link_libraries(verification_tests PRIVATE interlock_solver interlock_gridgen Catch2::Catch2)
catch_discover_tests(verification_tests)
target_compile_definitions(verification_tests PRIVATE SOLVER_EXE="$<TARGET_FILE:solver>" POSTPROC_EXE="$<TARGET_FILE:postproc>")
add_dependencies(verification_tests solver postproc)
