// Final visibility "None": no ray at all, V = 1. Biased wherever the light is occluded; the
// frame's floor in the cost measurements (what a frame costs with no final ray).

float finalVisibility(Surface s, LightPoint lp, inout Reservoir r, vec3 contribution, vec2 u, inout uint rays) { return 1.0; }

void finalVisibilityKnown(inout Reservoir r) {}
