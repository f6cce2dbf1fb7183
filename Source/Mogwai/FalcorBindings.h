#pragma once
// The Python API of VisCache (module `falcor`, named after Falcor so its render-graph scripts
// run unchanged). The same bindings serve the module embedded in the `mogwai` runner and the
// importable extension module built into bin/.
#include <pybind11/pybind11.h>
#include <memory>
#include <string>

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

/// Runs the Python file `path` in __main__'s namespace with __file__ set to it (the runner's
/// -s and Falcor's m.script(path), which runs a script from within another). Throws
/// viscache::Exception for a path that is no readable file, py::error_already_set for what
/// the script raises (SystemExit included: a nested exit() ends the run).
void runScriptFile(const std::string& path);

} // namespace viscache
