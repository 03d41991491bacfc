find_package(GTest REQUIRED)

add_executable(thicket_tests
  test_lubrication.cpp test_box.cpp test_oracle.cpp test_dynamics.cpp test_lookahead.cpp test_packing.cpp test_spatial_order.cpp test_config.cpp
  test_steady_state.cpp test_run.cpp test_friction.cpp test_repulsion.cpp test_rolling.cpp test_analyzer.cpp test_schedule.cpp
  test_pebble_game.cpp test_collapse_fit.cpp test_solver.cpp
  test_dilu_cg.cpp)
target_include_directories(thicket_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(thicket_tests PRIVATE thicket_engine GTest::gtest GTest::gtest_main ${HDF5_C_LIBRARIES})
target_compile_definitions(thicket_tests PRIVATE
  THICKET_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  THICKET_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

include(GoogleTest)
# CHOLMOD's OpenMP threads are capped as the thicket program caps them (engine/app/threads.h; one value:
# gtest_discover_tests splits a list).
# Labels (docs/testing.md): unit (the kernels and classes alone), integration (whole runs and the program's
# commands), python (the tools), layout (the house rules), validate (long physics checks, not in CI).
gtest_discover_tests(thicket_tests TEST_FILTER "-Run.*"
  PROPERTIES ENVIRONMENT OMP_THREAD_LIMIT=1 LABELS unit
  DISCOVERY_TIMEOUT 60)
gtest_discover_tests(thicket_tests TEST_FILTER "Run.*"
  PROPERTIES ENVIRONMENT OMP_THREAD_LIMIT=1 LABELS integration
  DISCOVERY_TIMEOUT 60)

# A pytest file of tests/ as one ctest test, the program under test in $THICKET (tests/conftest.py).
function(thicket_pytest name file)
  add_test(NAME ${name} COMMAND /usr/bin/python3 -m pytest -c ${CMAKE_CURRENT_SOURCE_DIR}/pytest.ini -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "THICKET=$<TARGET_FILE:thicket>")
endfunction()

add_test(NAME bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_bad_input.sh $<TARGET_FILE:thicket>)
thicket_pytest(output_contract test_output_contract.py)

# Long physics checks: ctest -L validate (not in CI).
thicket_pytest(validate_flow_curve_2d validate_flow_curve.py)
set_tests_properties(validate_flow_curve_2d PROPERTIES LABELS validate TIMEOUT 3600)
# The Slurm plan on a real single-node Slurm (root, slurm-wlm and munge; skipped without them).
add_test(NAME validate_slurm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/validate_slurm.sh $<TARGET_FILE:thicket>)
set_tests_properties(validate_slurm PROPERTIES LABELS validate TIMEOUT 600 SKIP_RETURN_CODE 77)
# sigma/sigma0 = 100 at LF_DEM's physics to strain 4 (about 3 minutes): completes, eta_r beside LF_DEM's.
thicket_pytest(validate_stopped_flow test_stopped_flow.py)
set_property(TEST validate_stopped_flow APPEND PROPERTY ENVIRONMENT THICKET_VALIDATE=1)
set_tests_properties(validate_stopped_flow PROPERTIES LABELS validate TIMEOUT 1800)

thicket_pytest(stopped_flow test_stopped_flow.py)
thicket_pytest(contact_labels test_contact_labels.py)
thicket_pytest(restart test_restart.py)
thicket_pytest(determinism test_determinism.py)
thicket_pytest(sweep test_sweep.py)
thicket_pytest(figures test_figures.py)
thicket_pytest(fit_rigidity_cli test_fit_rigidity_cli.py)
thicket_pytest(analyze test_analyze.py)
thicket_pytest(faults test_faults.py)
set_tests_properties(faults PROPERTIES TIMEOUT 600)

# ThreadSanitizer build (-DTHICKET_SANITIZE=thread): the kernels' tests under TSan, and a canary that TSan
# must catch (a race written on purpose), so a clean run means something.
if(THICKET_SANITIZE MATCHES "thread")
  add_executable(tsan_canary tsan_canary.cpp)
  target_link_libraries(tsan_canary PRIVATE thicket_engine)
  add_test(NAME tsan_canary COMMAND tsan_canary)
  set_tests_properties(tsan_canary PROPERTIES WILL_FAIL TRUE ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1")
endif()
thicket_pytest(regression_s2 test_regression_s2.py)

# The layout: engine/ folders include only what engine/LAYERS allows; kernels/ compiles with Eigen alone.
add_test(NAME layers COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${CMAKE_SOURCE_DIR})
get_target_property(THICKET_EIGEN_INCLUDE Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
add_test(NAME kernels_alone COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_kernels_alone.sh ${CMAKE_CXX_COMPILER}
  ${THICKET_EIGEN_INCLUDE} ${CMAKE_SOURCE_DIR})
add_test(NAME links COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py ${CMAKE_SOURCE_DIR})
thicket_pytest(repair test_repair.py)
thicket_pytest(h5md_readers test_h5md_readers.py)
thicket_pytest(short_runs test_short_runs.py)
thicket_pytest(study_report test_study_report.py)
thicket_pytest(rigidity_onset test_rigidity_onset.py)
thicket_pytest(lfdem_labels test_lfdem_labels.py)
thicket_pytest(rate_control test_rate_control.py)
thicket_pytest(models_lfdem test_models_lfdem.py)

set_tests_properties(bad_input output_contract stopped_flow contact_labels restart determinism sweep analyze
  faults regression_s2 repair short_runs fit_rigidity_cli rate_control models_lfdem PROPERTIES LABELS integration)
add_test(NAME python_tools COMMAND /usr/bin/python3 -m pytest -c ${CMAKE_CURRENT_SOURCE_DIR}/pytest.ini -p no:cacheprovider
  ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(python_tools figures study_report rigidity_onset lfdem_labels h5md_readers PROPERTIES LABELS python)
set_tests_properties(layers kernels_alone links PROPERTIES LABELS layout)
