add_render_pass(ReSTIRDI ReSTIRDI.cpp VisibilityRules.cpp)
