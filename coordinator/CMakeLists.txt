# The agreement's sources that carry its seeded mutations (src/agreement_detail.hpp): tests/CMakeLists.txt
# compiles them once more, with every mutation and one chosen at run time, for the mutant executable.
set(agreement_rule_sources src/agreement.cpp src/agreement_handlers.cpp src/agreement_commits.cpp)
add_library(pursuit_coordinator
  src/skills.cpp
  src/scoring.cpp
  src/capacitated_assignment.cpp
  src/enumerate_solver.cpp
  src/exact_solver.cpp
  src/agr_solver.cpp
  src/solvers.cpp
  src/tying_table.cpp
  ${agreement_rule_sources}
  src/agreement_state_digest.cpp
  src/agreement_inputs.cpp
  src/epoch_cache.cpp
)
add_library(pursuit::coordinator ALIAS pursuit_coordinator)
list(TRANSFORM agreement_rule_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set_target_properties(pursuit_coordinator PROPERTIES AGREEMENT_RULE_SOURCES "${agreement_rule_sources}")
target_include_directories(pursuit_coordinator PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pursuit_coordinator PUBLIC pursuit::protocol pursuit::world)
pursuit_export_module(pursuit_coordinator)
