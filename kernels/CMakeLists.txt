# Header-only pure physics. Depends on Eigen only: an INTERFACE target, so a stray include fails to build.
add_library(thicket_kernels INTERFACE)
target_include_directories(thicket_kernels INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(thicket_kernels INTERFACE Eigen3::Eigen)
