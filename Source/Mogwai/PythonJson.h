#pragma once
// Python values <-> nlohmann::ordered_json, the representation of pass Properties
// (Falcor maps Properties 1:1 to Python dicts).
#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>
#include <string>

namespace viscache {

/// Converts None, bool, int, float, str, list/tuple and dict (str keys) recursively, keeping
/// dict order. Anything else raises TypeError naming its JSON path below `path`, e.g.
/// "GBufferRT properties['jitter'][2]: cannot convert 'set'".
nlohmann::ordered_json pythonToJson(pybind11::handle value, const std::string& path);
/// The inverse: objects become dicts, arrays lists.
pybind11::object jsonToPython(const nlohmann::ordered_json& value);

} // namespace viscache
