add_render_pass(ReSTIRDI ReSTIRDI.cpp ReSTIRDIOptions.cpp)
