# `imagecompare`: one metric between two EXR images against a tolerance (the image tests'
# comparison). Links the framework only for readExr/writeExr/writePng; it never creates a device.
add_executable(imagecompare ImageCompare.cpp ImageMetrics.cpp)
target_link_libraries(imagecompare PRIVATE VisCacheFramework)
set_target_properties(imagecompare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${VISCACHE_BIN_DIR} BUILD_RPATH "$ORIGIN")
