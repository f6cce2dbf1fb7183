#pragma once
// Falcor's scene-side script API: float2/3/4, SceneBuilderFlags, m.scene and m.scene.camera.
// Apart from FalcorBindings.cpp, which binds the graph and the runner, so that each stays small.
#include <pybind11/pybind11.h>
#include <memory>
#include <string>

namespace viscache {

class Mogwai;

/// Adds float2, float3, float4, SceneBuilderFlags and the Scene and Camera types to `module`.
void bindFalcorScene(pybind11::module_& module);

/// m.scene: the loaded scene (its `camera`), or None without one, as in Falcor.
pybind11::object sceneView(const std::shared_ptr<Mogwai>& mogwai);

/// m.loadScene(path, buildFlags): checks that `buildFlags` is made of SceneBuilderFlags, logs
/// the flags that change nothing here, and loads the scene.
void loadSceneWithFlags(Mogwai& mogwai, const std::string& path, const pybind11::object& buildFlags);

} // namespace viscache
