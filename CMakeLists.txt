cmake_minimum_required(VERSION 3.25)
project(VisCache VERSION 0.1 LANGUAGES CXX C)

# VisCache: a Falcor-shaped host (Core, Scene, RenderGraph, Mogwai) plus render-pass plugins,
# running Vulkan ray queries on any device that has them (Mesa lavapipe included).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(VISCACHE_BUILD_TESTS "Build the GoogleTest suites" ON)
# The asan preset (scripts/test-sanitizers.sh): AddressSanitizer (leaks included) and
# UndefinedBehaviorSanitizer on every target. UB aborts instead of printing and carrying on, so
# a report fails the test that caused it. Shared libraries link the runtime dynamically (gcc),
# which is what lets dlopen'ed plugins and the Python module share the executable's one copy.
option(VISCACHE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(VISCACHE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Debian builds glslang without RTTI, so the vptr check's typeinfo lookups for its classes
  # cannot link; the one file that derives from and casts glslang types goes without it.
  set_source_files_properties(Source/Core/ShaderCompiler.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()

# Everything that runs lands in bin/: the runner, the framework library, the Python module,
# and plugins/ next to them (Falcor's layout: plugins are found relative to the binary).
set(VISCACHE_BIN_DIR ${CMAKE_BINARY_DIR}/bin)
set(VISCACHE_PLUGIN_DIR ${VISCACHE_BIN_DIR}/plugins)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${VISCACHE_BIN_DIR})
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${VISCACHE_BIN_DIR})
set(CMAKE_BUILD_RPATH "$ORIGIN;$ORIGIN/..")

set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Debian's Python (with numpy/matplotlib)")
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
find_package(Threads REQUIRED) # must precede glslang (its OSDependent target needs Threads::Threads)
find_package(Vulkan REQUIRED)
find_package(glslang CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers)

# The framework: one shared library that the runner, the Python module and every plugin link,
# so there is exactly one copy of the plugin registry and of the Vulkan function tables.
add_library(VisCacheFramework SHARED)
target_include_directories(VisCacheFramework PUBLIC ${CMAKE_SOURCE_DIR}/Source ${CMAKE_SOURCE_DIR}/Shaders)
target_compile_definitions(VisCacheFramework PUBLIC
  GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_ENABLE_EXPERIMENTAL
  VISCACHE_SOURCE_SHADER_DIR="${CMAKE_SOURCE_DIR}/Shaders")
target_link_libraries(VisCacheFramework PUBLIC
  Vulkan::Vulkan glm::glm nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS} Threads::Threads
  PRIVATE glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits
  TinyGLTF::TinyGLTF OpenEXR::OpenEXR)

add_subdirectory(Source/Core)
add_subdirectory(Source/Scene)
add_subdirectory(Source/RenderGraph)
add_subdirectory(Source/VisCache)
add_subdirectory(Source/RenderPasses)
add_subdirectory(Source/Mogwai)
if(EXISTS ${CMAKE_SOURCE_DIR}/Source/Tools/CMakeLists.txt)
  add_subdirectory(Source/Tools) # imagecompare and other command-line tools
endif()

if(VISCACHE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(Tests)
  if(VISCACHE_SANITIZE AND TARGET GPUTests)
    # The GPU tests call into pass classes whose typeinfo lives in the plugin libraries, which
    # the tests load at run time and do not link: the vptr check could not link against it.
    target_compile_options(GPUTests PRIVATE -fno-sanitize=vptr)
  endif()
endif()
