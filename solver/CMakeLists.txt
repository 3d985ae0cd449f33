add_library(interlock_solver
  src/state_array.cpp src/particles.cpp src/neighbors.cpp src/walls.cpp src/interactions.cpp src/wall_forces.cpp src/bond_forces.cpp src/pair_forces.cpp src/integrate.cpp
  src/engine.cpp src/thread_share.cpp src/contact/parallel_bond.cpp src/contact/registry.cpp src/bodies/grid.cpp src/bodies/clump.cpp src/scene.cpp src/setup.cpp src/checkpoint.cpp src/prepared_state.cpp src/runner.cpp
  src/placement.cpp src/protocols/registry.cpp src/protocols/rib_tension.cpp src/protocols/pullout.cpp src/protocols/prep.cpp src/protocols/grid_place.cpp
  src/protocols/layered.cpp src/protocols/direct_shear.cpp src/protocols/aperture_extension.cpp
  src/protocols/triaxial.cpp src/effects/registry.cpp src/effects/bond.cpp src/effects/contacts.cpp)

target_include_directories(interlock_solver PUBLIC include)
target_link_libraries(interlock_solver PUBLIC interlock_core OpenMP::OpenMP_CXX PRIVATE tomlplusplus::tomlplusplus)
# The solver is built for the building machine (the build is on the machine that runs it): AVX2
# and FMA (x86-64-v3) where it has them, else x86-64-v2; the pair loop (pair_forces.cpp) and the
# bond law (contact/parallel_bond.cpp) with AVX-512 (x86-64-v4, 8 doubles a vector) where the
# machine has that. -fno-math-errno and -fno-trapping-math let the compiler vectorise sqrt and
# the branch-free selects; no fused multiply-adds (-ffp-contract=off), so their results are the
# same IEEE ones whatever the vector width (checked: bench_solver's state hash, a ballast
# checkpoint byte for byte). Only these two get AVX-512: Eigen's 8-wide reductions elsewhere
# (clumps, grids) would sum in another order than its 4-wide ones.
include(CheckCXXSourceRuns)
check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }"
                      INTERLOCK_HOST_AVX2)
check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx512f\") && __builtin_cpu_supports(\"avx512vl\") && __builtin_cpu_supports(\"avx512bw\") && __builtin_cpu_supports(\"avx512dq\") && __builtin_cpu_supports(\"avx512cd\") ? 0 : 1; }"
                      INTERLOCK_HOST_AVX512)
if(INTERLOCK_HOST_AVX2)
  set(INTERLOCK_ARCH -march=x86-64-v3)
else()
  set(INTERLOCK_ARCH -march=x86-64-v2)
endif()
target_compile_options(interlock_solver PRIVATE -O3 ${INTERLOCK_ARCH} -fno-math-errno -fno-trapping-math -ffp-contract=off)
if(INTERLOCK_HOST_AVX512)
  set_source_files_properties(src/pair_forces.cpp src/contact/parallel_bond.cpp PROPERTIES COMPILE_OPTIONS
                              "-march=x86-64-v4;-mprefer-vector-width=512")
endif()

add_executable(solver app/main.cpp)
target_link_libraries(solver PRIVATE interlock_solver CLI11::CLI11)
