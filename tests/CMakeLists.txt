add_subdirectory(unit)
add_subdirectory(verification)
# catch_discover_tests splits test names at ';' (a CMake list separator): such a test would run
# as fragments that match nothing and "pass". Refuse the names instead.
add_test(NAME test_names_are_discoverable
  COMMAND sh -c "! grep -rn 'TEST_CASE(\"[^\"]*;' '${CMAKE_SOURCE_DIR}/tests'")
add_subdirectory(diagnose)
# The pipelines' shell summaries on synthetic curves with known answers.
add_test(NAME "pullout-ballast-seeds: per-packing figures and means of known curves, a missing packing refused"
  COMMAND sh ${CMAKE_SOURCE_DIR}/tests/scripts/ballast_seeds.sh ${CMAKE_SOURCE_DIR})
add_test(NAME "direct-shear-seeds: per-packing peaks, a and mobilisation, the mean curves', a missing run refused"
  COMMAND sh ${CMAKE_SOURCE_DIR}/tests/scripts/shear_seeds.sh ${CMAKE_SOURCE_DIR})
add_test(NAME "direct-shear-rate: per-packing and mean peak changes of known tables, a missing table refused"
  COMMAND sh ${CMAKE_SOURCE_DIR}/tests/scripts/shear_rate.sh ${CMAKE_SOURCE_DIR})
add_test(NAME "pullout-ballast-rate: per-grid-and-packing and mean changes of known tables, a missing table refused"
  COMMAND sh ${CMAKE_SOURCE_DIR}/tests/scripts/ballast_rate.sh ${CMAKE_SOURCE_DIR})
# docs/scene.md is generated from the keys' declarations: it must be what the solver prints.
add_test(NAME "docs/scene.md is the solver's own scene reference (solver --scene-markdown > docs/scene.md)"
  COMMAND sh -c "$<TARGET_FILE:solver> --scene-markdown | diff -u '${CMAKE_SOURCE_DIR}/docs/scene.md' -")
