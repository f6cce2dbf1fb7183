add_render_pass(RTXDIPass RTXDIPass.cpp)
