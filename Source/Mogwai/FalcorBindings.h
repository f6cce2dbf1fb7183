#pragma once
// The Python API of VisCache (module `falcor`, named after Falcor so its render-graph scripts
// run unchanged). The same bindings serve the module embedded in the `mogwai` runner and the
// importable extension module built into bin/.
#include <pybind11/pybind11.h>
#include <memory>

namespace viscache {

class Device;
class Mogwai;

/// Adds every type and function to `module`.
void bindFalcor(pybind11::module_& module);

/// Makes `device` the one that RenderGraph(name) creates graphs on. The current device is kept
/// as the attribute `_device` of the falcor module, i.e. owned by the interpreter, not by a C++
/// global.
void setCurrentDevice(const std::shared_ptr<Device>& device);
/// The current device; without one, creates a default device (validation from VISCACHE_VALIDATION).
std::shared_ptr<Device> currentDevice();

} // namespace viscache
