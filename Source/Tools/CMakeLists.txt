# Command-line tools built on the framework library (Falcor keeps its ImageCompare in
# Source/Tools/ too): each subfolder with a CMakeLists.txt is one tool, built into bin/.
file(GLOB TOOL_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${TOOL_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
