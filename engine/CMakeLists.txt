# One static library per subsystem folder (engine/LAYERS: which folder links which), thicket_engine as
# all of them together for the tests and benchmarks, and the thicket program from app/main.cpp.
# The version header, with the git revision of the tree at every build (cmake/write_version.cmake).
add_custom_target(thicket_version ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/app/version.h.in
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/generated/engine/app/version.h -DPROJECT_VERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/engine/app/version.h
  COMMENT "version header")
# The default jamming table (a copy of data/jamming_contact_numbers.csv), compiled in.
file(READ ${CMAKE_SOURCE_DIR}/data/jamming_contact_numbers.csv THICKET_JAMMING_TABLE)
configure_file(analysis/jamming_table.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/jamming_table.cpp @ONLY)

set(core_SOURCES core/timing.cpp)
set(linalg_SOURCES linalg/allocator.cpp linalg/block_jacobi.cpp linalg/dilu_cg.cpp linalg/openmp_inline.cpp linalg/pcg.cpp
  linalg/solver_cholmod.cpp linalg/solver_dense.cpp)
set(physics_SOURCES physics/pair_list_keeper.cpp physics/velocity_solver.cpp physics/dynamics.cpp physics/forces.cpp physics/hydro.cpp physics/neighbors.cpp
  physics/pairs.cpp physics/stress.cpp)
set(packing_SOURCES packing/packing_generator.cpp packing/spatial_order.cpp)
set(analysis_SOURCES analysis/analyzer.cpp analysis/collapse_fit.cpp analysis/flow_watch.cpp analysis/pebble_game.cpp
  analysis/steady_state.cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/jamming_table.cpp)
set(files_SOURCES files/atomic_file.cpp files/run_lock.cpp files/contact_list_io.cpp
  files/packing_io.cpp)
set(io_SOURCES io/lfdem_output.cpp io/h5_repair.cpp io/checkpoint.cpp io/h5_reader.cpp io/h5_writer.cpp)
set(config_SOURCES config/defaults.cpp config/config.cpp config/config_sweep.cpp config/validate_scene.cpp)
set(run_SOURCES run/analyze_run.cpp run/loop_state.cpp run/records.cpp run/run.cpp run/run_loop.cpp run/run_outputs.cpp run/run_summary.cpp run/step_control.cpp)
set(sweep_SOURCES sweep/sweep.cpp sweep/sweep_collect.cpp)
set(app_SOURCES app/analyze_command.cpp app/app.cpp app/fit_command.cpp app/rigidity_command.cpp app/threads.cpp)

# The one doorway per library: each is linked by the one folder that includes it.
set(core_LIBRARIES PUBLIC thicket_kernels TBB::tbb)
set(linalg_LIBRARIES PRIVATE CHOLMOD::CHOLMOD ${CMAKE_DL_LIBS})
set(io_LIBRARIES PRIVATE ${HDF5_C_LIBRARIES})
set(config_LIBRARIES PRIVATE tomlplusplus::tomlplusplus)
set(app_LIBRARIES PRIVATE CLI11::CLI11 Threads::Threads)

file(STRINGS LAYERS layer_lines REGEX "^[a-z]+:")
set(THICKET_ENGINE_LAYERS "")
foreach(line IN LISTS layer_lines)
  string(REGEX REPLACE ":.*" "" layer "${line}")
  string(REGEX REPLACE "^[a-z]+:[ ]*" "" uses "${line}")
  separate_arguments(uses)
  add_library(thicket_${layer} STATIC ${${layer}_SOURCES})
  target_include_directories(thicket_${layer} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  foreach(dep IN LISTS uses)
    target_link_libraries(thicket_${layer} PUBLIC thicket_${dep})
  endforeach()
  if(${layer}_LIBRARIES)
    target_link_libraries(thicket_${layer} ${${layer}_LIBRARIES})
  endif()
  list(APPEND THICKET_ENGINE_LAYERS thicket_${layer})
endforeach()
target_include_directories(thicket_io PRIVATE ${HDF5_INCLUDE_DIRS})
target_include_directories(thicket_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(thicket_app thicket_version)

add_library(thicket_engine INTERFACE)
target_link_libraries(thicket_engine INTERFACE ${THICKET_ENGINE_LAYERS})

add_executable(thicket app/main.cpp)
target_link_libraries(thicket PRIVATE thicket_app)
