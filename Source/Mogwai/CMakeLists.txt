# The headless runner and the Python module are added by their sources here.
file(GLOB MOGWAI_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${MOGWAI_CMAKE})
  include(${f})
endforeach()
