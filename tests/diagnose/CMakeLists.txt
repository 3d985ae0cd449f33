# synth_measured: the generator of the diagnose proof (a test helper, not part of the workflow).
add_executable(synth_measured synth_measured.cpp)
target_link_libraries(synth_measured PRIVATE interlock_postproc CLI11::CLI11)

add_executable(diagnose_tests ../unit/main.cpp test_diagnose_proof.cpp test_diagnose_units.cpp)
target_link_libraries(diagnose_tests PRIVATE interlock_postproc interlock_gridgen Catch2::Catch2)
target_compile_definitions(diagnose_tests PRIVATE SOLVER_EXE="$<TARGET_FILE:solver>" POSTPROC_EXE="$<TARGET_FILE:postproc>"
  SYNTH_EXE="$<TARGET_FILE:synth_measured>" RIB_SCENE="${PROJECT_SOURCE_DIR}/examples/08-diagnose-rib/scene.toml"
  DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_dependencies(diagnose_tests solver postproc synth_measured)
catch_discover_tests(diagnose_tests)
