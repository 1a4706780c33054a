# pursuit::core: the vocabulary every layer may use (Result/Status, the FNV-1a digest, sorted id sets).
# Header-only, and it uses nothing of the project.
add_library(pursuit_core INTERFACE)
add_library(pursuit::core ALIAS pursuit_core)
target_include_directories(pursuit_core INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
pursuit_export_module(pursuit_core)
