# A graph naming a pass type that no plugin provides.
from falcor import *


def render_graph_Broken():
    g = RenderGraph("Broken")
    g.create_pass("Shading", "NoSuchPassType", {})
    return g


Broken = render_graph_Broken()
try: m.addGraph(Broken)
except NameError: None
