configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/engine/version.h @ONLY)
# The default jamming table (a copy of ../shared/data/jamming_contact_numbers.csv), compiled in.
file(READ ${CMAKE_SOURCE_DIR}/data/jamming_contact_numbers.csv THICKET_JAMMING_TABLE)
configure_file(jamming_table.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/jamming_table.cpp @ONLY)

add_library(thicket_engine STATIC
  neighbors.cpp pairs.cpp hydro.cpp forces.cpp stress.cpp dynamics.cpp pcg.cpp block_jacobi.cpp
  solver_cholmod.cpp solver_dense.cpp
  packing_io.cpp packing_generator.cpp spatial_order.cpp
  config.cpp validate_scene.cpp steady_state.cpp h5_writer.cpp timing.cpp
  run.cpp run_loop.cpp threads.cpp openmp_inline.cpp app.cpp analyzer.cpp records.cpp checkpoint.cpp allocator.cpp
  pebble_game.cpp contact_list_io.cpp h5_reader.cpp rigidity_command.cpp
  config_sweep.cpp sweep.cpp sweep_collect.cpp collapse_fit.cpp fit_command.cpp
  analyze_command.cpp lfdem_output.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/jamming_table.cpp)
target_include_directories(thicket_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${HDF5_INCLUDE_DIRS})
target_link_libraries(thicket_engine PUBLIC thicket_kernels TBB::tbb ${CMAKE_DL_LIBS} PRIVATE CHOLMOD::CHOLMOD ${HDF5_C_LIBRARIES}
  tomlplusplus::tomlplusplus CLI11::CLI11 Threads::Threads)

add_executable(thicket main.cpp)
target_link_libraries(thicket PRIVATE thicket_engine)
