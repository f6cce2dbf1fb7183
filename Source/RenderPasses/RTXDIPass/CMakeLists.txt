add_render_pass(RTXDIPass RTXDIPass.cpp ../ReSTIRDI/VisibilityRules.cpp) # ReSTIRDI's visibility rules name the choices of the options it forwards
