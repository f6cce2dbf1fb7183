find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test helpers: the validation-checked GPU device, scene builders, the Embree oracle.
file(GLOB SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/Support/*.cpp)
# ReSTIRDI's visibility rules (its option table's choices, in ReSTIRDIOptions.h) are plain C++ of
# its plugin: the tests that read the option table compile them too.
add_library(VisCacheTestSupport STATIC ${SUPPORT_SOURCES} ${CMAKE_SOURCE_DIR}/Source/RenderPasses/ReSTIRDI/VisibilityRules.cpp)
target_include_directories(VisCacheTestSupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(embree 3 CONFIG REQUIRED) # the CPU ray-tracing oracle
target_link_libraries(VisCacheTestSupport PUBLIC VisCacheFramework GTest::gtest embree)
target_compile_definitions(VisCacheTestSupport PUBLIC
  VISCACHE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" VISCACHE_BINARY_DIR="${CMAKE_BINARY_DIR}")

# Every test runs with the Khronos validation layer on; the GPU fixtures fail on any message.
set(VISCACHE_TEST_ENV "VISCACHE_VALIDATION=1" "VISCACHE_SHADER_CACHE_DIR=${CMAKE_BINARY_DIR}/shader-cache")
if(VISCACHE_SANITIZE)
  # python3 is not instrumented, and the sanitizer runtimes must be the first libraries of a
  # process for the falcor module to load under them: the Python tests preload them.
  foreach(runtime libasan.so libubsan.so)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${runtime} OUTPUT_VARIABLE path
      OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND VISCACHE_SANITIZER_RUNTIMES ${path})
  endforeach()
  string(REPLACE ";" ":" VISCACHE_SANITIZER_PRELOAD "${VISCACHE_SANITIZER_RUNTIMES}")
  list(APPEND VISCACHE_TEST_ENV "LD_PRELOAD=${VISCACHE_SANITIZER_PRELOAD}")
endif()

# One executable per suite folder; every *Tests.cpp / *Test.cpp in it joins that suite.
function(add_test_suite SUITE)
  file(GLOB SUITE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${SUITE}/*.cpp)
  if(NOT SUITE_SOURCES)
    return()
  endif()
  add_executable(${SUITE}Tests ${SUITE_SOURCES})
  target_link_libraries(${SUITE}Tests PRIVATE VisCacheTestSupport GTest::gtest_main ${ARGN})
  add_dependencies(${SUITE}Tests VisCachePlugins)
  gtest_discover_tests(${SUITE}Tests TEST_PREFIX "${SUITE}." DISCOVERY_MODE PRE_TEST
    PROPERTIES ENVIRONMENT "${VISCACHE_TEST_ENV}" TIMEOUT 600)
endfunction()

add_test_suite(Unit)
add_test_suite(Graph)
add_test_suite(GPU)
# The contention cases again on ONE lavapipe thread: the control for the cases whose retries can
# only come from workgroups on other threads (they must then retry nothing;
# Tests/GPU/VisCacheContentionTests.cpp says why).
add_test(NAME GPU.VisCacheContentionOnOneLavapipeThread
  COMMAND GPUTests --gtest_filter=VisCache/VisCacheContentionTest.*)
set_tests_properties(GPU.VisCacheContentionOnOneLavapipeThread PROPERTIES TIMEOUT 600
  ENVIRONMENT "${VISCACHE_TEST_ENV};LP_NUM_THREADS=1")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/Python/CMakeLists.txt)
  add_subdirectory(Python)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/Image/CMakeLists.txt)
  add_subdirectory(Image)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/Graph/plugins/CMakeLists.txt)
  add_subdirectory(Graph/plugins)
endif()
add_subdirectory(Bench)
