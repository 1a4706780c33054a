add_library(pursuit_coordinator
  src/skills.cpp
  src/scoring.cpp
  src/capacitated_assignment.cpp
  src/enumerate_solver.cpp
  src/exact_solver.cpp
  src/agr_solver.cpp
  src/solvers.cpp
  src/tying_table.cpp
  src/agreement.cpp
  src/agreement_inputs.cpp
)
add_library(pursuit::coordinator ALIAS pursuit_coordinator)
target_include_directories(pursuit_coordinator PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pursuit_coordinator PUBLIC pursuit::protocol pursuit::world)
pursuit_export_module(pursuit_coordinator)
