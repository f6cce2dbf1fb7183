# Image tests: one CTest entry Image.<Name> per tests/<Name>.py (render headless with the
# validation layer on, compare each output with Tests/Data/images/<Name>/ by imagecompare),
# plus the tests of imagecompare itself and of ErrorMeasure in a rendered graph.
if(NOT TARGET imagecompare)
  message(STATUS "Tests/Image: no imagecompare target (Source/Tools missing); image tests skipped")
  return()
endif()

set(IMAGE_TEST_ENV "${VISCACHE_TEST_ENV};MOGWAI=$<TARGET_FILE:mogwai>;IMAGECOMPARE=$<TARGET_FILE:imagecompare>"
    "PYTHONPATH=${VISCACHE_BIN_DIR}" "VISCACHE_SOURCE_DIR=${CMAKE_SOURCE_DIR}" "PYTHONDONTWRITEBYTECODE=1")

file(GLOB IMAGE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.py)
foreach(test ${IMAGE_TESTS})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME Image.${name}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_image_test.py ${test}
            --output-dir ${CMAKE_CURRENT_BINARY_DIR}/captures)
  set_tests_properties(Image.${name} PROPERTIES TIMEOUT 900 ENVIRONMENT "${IMAGE_TEST_ENV}")
endforeach()

file(GLOB IMAGE_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test ${IMAGE_UNIT_TESTS})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME Image.${name} COMMAND ${Python3_EXECUTABLE} -m unittest -v ${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Image.${name} PROPERTIES TIMEOUT 900 ENVIRONMENT
    "${IMAGE_TEST_ENV};IMAGE_TEST_SCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch")
endforeach()
