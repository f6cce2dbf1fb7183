add_render_pass(GBufferRT GBufferRT.cpp)
