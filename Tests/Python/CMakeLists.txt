# Python-level tests of the runner and the falcor module: one CTest entry per test_*.py file,
# run by Debian's Python (it has numpy) with the validation layer on, bin/ on PYTHONPATH and
# the runner's path in MOGWAI.
file(GLOB PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test ${PYTHON_TESTS})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME Python.${name}
    COMMAND ${Python3_EXECUTABLE} -m unittest -v ${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Python.${name} PROPERTIES TIMEOUT 900 ENVIRONMENT
    "${VISCACHE_TEST_ENV};PYTHONPATH=${VISCACHE_BIN_DIR};MOGWAI=$<TARGET_FILE:mogwai>;VISCACHE_SOURCE_DIR=${CMAKE_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()

# The soak run (scripts/soak.py), short: 300 frames of the VisCache graph on the animated Orbit
# scene at 64x64 with every per-frame check of the full 10,000-frame run (docs/ROBUSTNESS.md).
add_test(NAME Python.soak_short
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/soak.py --frames 300 --report-every 100)
set_tests_properties(Python.soak_short PROPERTIES TIMEOUT 600 ENVIRONMENT
  "${VISCACHE_TEST_ENV};PYTHONPATH=${VISCACHE_BIN_DIR};PYTHONDONTWRITEBYTECODE=1")
