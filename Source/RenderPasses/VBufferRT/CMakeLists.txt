add_render_pass(VBufferRT VBufferRT.cpp)
