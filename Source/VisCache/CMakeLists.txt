# Every .cpp of this folder belongs to the framework library.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(VisCacheFramework PRIVATE ${SOURCES})
