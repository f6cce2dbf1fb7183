add_render_pass(GBufferRT GBufferRT.cpp ${VISCACHE_RENDER_PASS_COMMON_DIR}/PrimaryRayPass.cpp)
