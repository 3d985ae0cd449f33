add_library(interlock_core
  src/error.cpp src/units.cpp src/params.cpp src/specimen.cpp src/h5.cpp src/specimen_io.cpp
  src/atomic_file.cpp src/run_io.cpp src/clumps_io.cpp src/vtk_writer.cpp src/neighbours.cpp src/plot.cpp src/tool.cpp src/version.cpp)
target_include_directories(interlock_core PUBLIC include)
target_include_directories(interlock_core PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(interlock_core PRIVATE INTERLOCK_VERSION="${PROJECT_VERSION}")
target_link_libraries(interlock_core
  PUBLIC Eigen3::Eigen fmt::fmt CLI11::CLI11
  PRIVATE tomlplusplus::tomlplusplus ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES} ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS interlock_core MODULES ${VTK_LIBRARIES})
