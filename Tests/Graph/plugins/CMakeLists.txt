# Render passes that exist only for the graph tests. They are built as plugin libraries, exactly
# like real passes, so the tests exercise the registry's dlopen path rather than a shortcut.
set(GRAPH_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/Tests/plugins)

function(add_graph_test_plugin NAME)
  add_library(${NAME} MODULE ${ARGN})
  set_target_properties(${NAME} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${GRAPH_TEST_PLUGIN_DIR}
    BUILD_RPATH "${VISCACHE_BIN_DIR}")
  target_link_libraries(${NAME} PRIVATE VisCacheFramework)
  if(TARGET GraphTests)
    add_dependencies(GraphTests ${NAME})
  endif()
endfunction()

# One library, several types (ChannelPass, CopyPass): loaded with loadPluginLibrary().
add_graph_test_plugin(GraphTestPasses GraphTestPasses.cpp ChannelPass.cpp CopyPass.cpp)
# One type per library, found by type name on first use (Falcor's lazy loading).
add_graph_test_plugin(LazyPass LazyPass.cpp)
# Broken on purpose: registers a type other than its file name.
add_graph_test_plugin(MislabeledPass MislabeledPass.cpp)
# Broken on purpose: its entry point is misspelled.
add_graph_test_plugin(MisspelledEntryPoint MisspelledEntryPoint.cpp)
