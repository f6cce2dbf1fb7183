add_render_pass(VBufferRT VBufferRT.cpp ${VISCACHE_RENDER_PASS_COMMON_DIR}/PrimaryRayPass.cpp)
