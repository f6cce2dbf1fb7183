# Exposure + tone-mapping operator + sRGB encoding for display, its own plugin library ToneMapper.so.
add_render_pass(ToneMapper ToneMapper.cpp)
