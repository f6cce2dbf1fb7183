# libFuzzer targets, built as their own small CMake project with clang so that nothing but
# the code under test has to compile with sanitizers (Vulkan, glslang and the driver stay the
# system's libraries):
#   cmake -G Ninja -S Tests/Fuzz -B build/fuzz -DCMAKE_CXX_COMPILER=clang++
# scripts/fuzz.sh does this and runs the targets for a bounded time.
cmake_minimum_required(VERSION 3.25)
project(VisCacheFuzz LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  # Optimised but with frames and line numbers, so sanitizer reports point at source lines.
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer needs clang; configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(VISCACHE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)

# Every undefined-behaviour report aborts, so libFuzzer records it as a crash. The checkout's
# location is mapped out of every path the compiler embeds (__FILE__, the sanitizers' source
# locations, debug info): those strings shift the binary's data, and so the pointer values a
# seeded run compares, with the folder the checkout lies in.
get_filename_component(VISCACHE_ROOT_REAL "${CMAKE_CURRENT_SOURCE_DIR}/../.." REALPATH)
# (-ffile-prefix-map covers __FILE__ and debug info; UndefinedBehaviorSanitizer's source locations
# keep their last three components, e.g. Source/Scene/SceneImporter.cpp.)
set(VISCACHE_PATH_MAP -ffile-prefix-map=${VISCACHE_ROOT_REAL}/= -fsanitize-undefined-strip-path-components=-3)
set(VISCACHE_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
  ${VISCACHE_PATH_MAP})

# SceneImporter with Log and its own copy of tinygltf: linking Debian's libtinygltf.so would
# leave the JSON parser and buffer decoding, where most hostile bytes land, uninstrumented.
add_executable(FuzzSceneImporter
  FuzzSceneImporter.cpp
  TinyGltfImplementation.cpp
  ${VISCACHE_ROOT}/Source/Scene/SceneImporter.cpp
  ${VISCACHE_ROOT}/Source/Scene/Gltf1Upgrade.cpp
  ${VISCACHE_ROOT}/Source/Scene/ImageDecoder.cpp
  ${VISCACHE_ROOT}/Source/Scene/Tangents.cpp
  ${VISCACHE_ROOT}/ThirdParty/MikkTSpace/mikktspace.c
  ${VISCACHE_ROOT}/Source/Core/Log.cpp)
target_include_directories(FuzzSceneImporter PRIVATE ${VISCACHE_ROOT}/Source ${VISCACHE_ROOT}/ThirdParty/MikkTSpace)
target_compile_definitions(FuzzSceneImporter PRIVATE
  GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_ENABLE_EXPERIMENTAL
  # On every translation unit: tinygltf's inline constructor refers to the stb image functions
  # unless these are defined wherever tiny_gltf.h is included.
  TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE
  # Relative to the repository root, the working directory the targets run in (scripts/fuzz.sh
  # enters it): an absolute path would put the checkout's location into the strings the importer
  # builds and compares, and a seeded run would then depend on where the checkout lies.
  VISCACHE_FUZZ_BASE_DIR="Tests/Fuzz/corpus/scene_importer")
target_compile_options(FuzzSceneImporter PRIVATE ${VISCACHE_FUZZ_FLAGS})
target_link_options(FuzzSceneImporter PRIVATE ${VISCACHE_FUZZ_FLAGS})
target_link_libraries(FuzzSceneImporter PRIVATE glm::glm nlohmann_json::nlohmann_json)

# The render-graph core (Core and RenderGraph, as in the framework library) built once with the
# same instrumentation, for the targets that need a device: FuzzRenderGraph creates one lavapipe
# device per process. Vulkan, glslang and OpenEXR stay the system's (uninstrumented) libraries.
find_package(Threads REQUIRED)
find_package(Vulkan REQUIRED)
find_package(glslang CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
file(GLOB FUZZ_FRAMEWORK_SOURCES CONFIGURE_DEPENDS
  ${VISCACHE_ROOT}/Source/Core/*.cpp ${VISCACHE_ROOT}/Source/RenderGraph/*.cpp)
add_library(FuzzFramework STATIC ${FUZZ_FRAMEWORK_SOURCES})
target_include_directories(FuzzFramework PUBLIC ${VISCACHE_ROOT}/Source ${VISCACHE_ROOT}/Shaders)
target_compile_definitions(FuzzFramework PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_ENABLE_EXPERIMENTAL
  VISCACHE_SOURCE_SHADER_DIR="Shaders") # relative to the repository root, as VISCACHE_FUZZ_BASE_DIR
# fuzzer-no-link: coverage instrumentation without a second main().
target_compile_options(FuzzFramework PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
  -fno-omit-frame-pointer ${VISCACHE_PATH_MAP})
# Debian's glslang has no RTTI: the vptr check on its types would not link (CMakeLists.txt).
set_source_files_properties(${VISCACHE_ROOT}/Source/Core/ShaderCompiler.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
target_link_libraries(FuzzFramework PUBLIC Vulkan::Vulkan glm::glm nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS}
  Threads::Threads glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits OpenEXR::OpenEXR)

function(add_fuzz_target NAME)
  add_executable(${NAME} ${ARGN})
  target_compile_options(${NAME} PRIVATE ${VISCACHE_FUZZ_FLAGS})
  target_link_options(${NAME} PRIVATE ${VISCACHE_FUZZ_FLAGS})
endfunction()

# Graph edits against the graph-test passes, which are linked in (their library's entry point
# registers them) because an instrumented executable cannot dlopen the framework's plugins.
add_fuzz_target(FuzzRenderGraph FuzzRenderGraph.cpp
  ${VISCACHE_ROOT}/Tests/Graph/plugins/GraphTestPasses.cpp
  ${VISCACHE_ROOT}/Tests/Graph/plugins/ChannelPass.cpp
  ${VISCACHE_ROOT}/Tests/Graph/plugins/CopyPass.cpp)
target_link_libraries(FuzzRenderGraph PRIVATE FuzzFramework)

# The image decoder alone (stb_image's PNG and JPEG decoders behind the header check): embedded
# images reach it through the importer too, but a target of its own fuzzes it at full speed.
add_fuzz_target(FuzzImageDecoder FuzzImageDecoder.cpp ${VISCACHE_ROOT}/Source/Scene/ImageDecoder.cpp)
target_include_directories(FuzzImageDecoder PRIVATE ${VISCACHE_ROOT}/Source)
target_compile_definitions(FuzzImageDecoder PRIVATE GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_ENABLE_EXPERIMENTAL)
target_link_libraries(FuzzImageDecoder PRIVATE glm::glm)

# The runner's argument parser and script-file check (no device, no interpreter).
add_fuzz_target(FuzzMogwaiCommandLine FuzzMogwaiCommandLine.cpp ${VISCACHE_ROOT}/Source/Mogwai/MogwaiOptions.cpp)
target_include_directories(FuzzMogwaiCommandLine PRIVATE ${VISCACHE_ROOT}/Source)
