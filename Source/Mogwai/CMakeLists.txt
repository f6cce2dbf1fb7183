# The headless runner and the Python module `falcor`. Both compile the same bindings
# (FalcorBindings.cpp): the runner embeds them (PYBIND11_EMBEDDED_MODULE in MogwaiMain.cpp),
# the module exports them (FalcorModule.cpp). Both land in bin/ beside the framework library,
# so $ORIGIN finds it and the plugin registry finds bin/plugins/. NO_EXTRAS: no LTO or stripping;
# the bindings are not hot and LTO multiplies the build time.
set(MOGWAI_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/Clock.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/FrameCapture.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/Mogwai.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/PythonJson.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/FalcorBindings.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/FalcorSceneBindings.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/MogwaiOptions.cpp)

# pybind11 code must be hidden-visibility (its own requirement for mixing modules), so the
# shared sources are compiled once per target rather than into a library with other flags.
add_executable(mogwai ${MOGWAI_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/MogwaiMain.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/Interrupt.cpp)
target_link_libraries(mogwai PRIVATE VisCacheFramework pybind11::embed)
set_target_properties(mogwai PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${VISCACHE_BIN_DIR} BUILD_RPATH "$ORIGIN" CXX_VISIBILITY_PRESET hidden)

pybind11_add_module(falcor MODULE NO_EXTRAS ${MOGWAI_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/FalcorModule.cpp)
target_link_libraries(falcor PRIVATE VisCacheFramework)
set_target_properties(falcor PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${VISCACHE_BIN_DIR} BUILD_RPATH "$ORIGIN")

# Running a script needs the passes it names; build them with the runner.
add_dependencies(mogwai VisCachePlugins)
add_dependencies(falcor VisCachePlugins)
