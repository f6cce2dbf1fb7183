# Each render pass is its own plugin library, named after its type (Falcor's convention), built
# into bin/plugins/ where the PluginRegistry looks for "<Type>.so".
function(add_render_pass NAME)
  add_library(${NAME} MODULE ${ARGN})
  set_target_properties(${NAME} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${VISCACHE_PLUGIN_DIR}
    BUILD_RPATH "$ORIGIN/..")
  target_link_libraries(${NAME} PRIVATE VisCacheFramework)
  add_dependencies(VisCachePlugins ${NAME})
endfunction()

# Common/ holds what several passes share (PrimaryRayPass, the base of GBufferRT and VBufferRT;
# the shading inputs of DirectLighting and ReSTIRDI). It has no CMakeLists.txt, so it is no
# plugin: a pass that uses one of its .cpp files lists it among its own sources.
set(VISCACHE_RENDER_PASS_COMMON_DIR ${CMAKE_CURRENT_SOURCE_DIR}/Common)

add_custom_target(VisCachePlugins)
file(GLOB PASS_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${PASS_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
