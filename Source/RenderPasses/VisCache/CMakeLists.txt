add_render_pass(VisCache VisCache.cpp)
