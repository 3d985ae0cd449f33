add_library(interlock_postproc
  src/run_file.cpp src/roses.cpp src/shear_band.cpp src/resistance.cpp src/grid_analyses.cpp
  src/fields.cpp src/output.cpp src/analyses.cpp src/porosity.cpp
  src/diagnose/measured.cpp src/diagnose/forward.cpp src/diagnose/stats.cpp src/diagnose/fit.cpp
  src/diagnose/library.cpp src/diagnose/diagnose.cpp src/diagnose/report.cpp)
target_include_directories(interlock_postproc PUBLIC include)
target_link_libraries(interlock_postproc PUBLIC interlock_core interlock_solver Eigen3::Eigen PRIVATE NLopt::nlopt)

add_executable(postproc app/main.cpp)
target_link_libraries(postproc PRIVATE interlock_postproc CLI11::CLI11)
