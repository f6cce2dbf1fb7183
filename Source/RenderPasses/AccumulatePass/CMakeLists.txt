# Temporal accumulation (running mean over frames), its own plugin library AccumulatePass.so.
add_render_pass(AccumulatePass AccumulatePass.cpp)
