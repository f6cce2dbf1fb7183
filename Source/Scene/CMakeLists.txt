# Every .cpp of this folder belongs to the framework library.
file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(VisCacheFramework PRIVATE ${SOURCES})

# MikkTSpace (ThirdParty/MikkTSpace, zlib license), the tangent generator glTF names: compiled
# as the C it is, without this project's warnings, which it was not written against.
target_sources(VisCacheFramework PRIVATE ${CMAKE_SOURCE_DIR}/ThirdParty/MikkTSpace/mikktspace.c)
set_source_files_properties(${CMAKE_SOURCE_DIR}/ThirdParty/MikkTSpace/mikktspace.c PROPERTIES COMPILE_OPTIONS -w)
target_include_directories(VisCacheFramework PRIVATE ${CMAKE_SOURCE_DIR}/ThirdParty/MikkTSpace)
