# Header-only pure physics, on Eigen alone (tests/check_kernels_alone.sh compiles each header so).
add_library(thicket_kernels INTERFACE)
target_include_directories(thicket_kernels INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(thicket_kernels INTERFACE Eigen3::Eigen)
