add_render_pass(RTXDIPass RTXDIPass.cpp ../ReSTIRDI/ReSTIRDIOptions.cpp) # ReSTIRDI's options, which it forwards
