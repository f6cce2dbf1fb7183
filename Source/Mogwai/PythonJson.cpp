#include "Mogwai/PythonJson.h"
#include "Core/Error.h"

namespace py = pybind11;

namespace viscache {

nlohmann::ordered_json pythonToJson(py::handle value, const std::string& path) {
    using json = nlohmann::ordered_json;
    if (value.is_none()) return nullptr;
    // An enum value (Falcor's ToneMapOp.Aces, AccumulatePrecision.Single, or a Python enum)
    // is its name, the string the pass reads; checked first, since pybind enums are also ints.
    if (py::hasattr(value.get_type(), "__members__") && py::hasattr(value, "name") &&
        py::isinstance<py::str>(value.attr("name")))
        return value.attr("name").cast<std::string>();
    // bool before int: Python's bool is a subclass of int, and True must stay a boolean.
    if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
    if (py::isinstance<py::int_>(value)) {
        // Keep large unsigned values (hash seeds, masks) exact instead of overflowing int64.
        try {
            return value.cast<int64_t>();
        } catch (const py::cast_error&) {
        }
        try {
            return value.cast<uint64_t>();
        } catch (const py::cast_error&) {
            throw py::value_error(concat(path, ": integer ", py::str(value).cast<std::string>(),
                                         " does not fit in 64 bits"));
        }
    }
    if (py::isinstance<py::float_>(value)) return value.cast<double>();
    if (py::isinstance<py::str>(value)) return value.cast<std::string>();
    if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
        json array = json::array();
        size_t index = 0;
        for (py::handle item : value) array.push_back(pythonToJson(item, concat(path, "[", index++, "]")));
        return array;
    }
    if (py::isinstance<py::dict>(value)) {
        json object = json::object();
        for (auto [key, item] : value.cast<py::dict>()) {
            if (!py::isinstance<py::str>(key))
                throw py::type_error(concat(path, ": dict keys must be str, got ",
                                            py::repr(key).cast<std::string>()));
            std::string name = key.cast<std::string>();
            object[name] = pythonToJson(item, concat(path, "['", name, "']"));
        }
        return object;
    }
    // numpy scalars and other number-likes: accept what converts exactly through __index__/__float__.
    if (py::hasattr(value, "__index__")) return pythonToJson(py::int_(py::reinterpret_borrow<py::object>(value)), path);
    if (py::hasattr(value, "__float__")) return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
    throw py::type_error(concat(path, ": cannot convert a value of type '",
                                py::str(value.get_type().attr("__name__")).cast<std::string>(),
                                "' (expected bool, int, float, str, list, dict or None)"));
}

py::object jsonToPython(const nlohmann::ordered_json& value) {
    using json = nlohmann::ordered_json;
    switch (value.type()) {
    case json::value_t::null: return py::none();
    case json::value_t::boolean: return py::bool_(value.get<bool>());
    case json::value_t::number_integer: return py::int_(value.get<int64_t>());
    case json::value_t::number_unsigned: return py::int_(value.get<uint64_t>());
    case json::value_t::number_float: return py::float_(value.get<double>());
    case json::value_t::string: return py::str(value.get<std::string>());
    case json::value_t::array: {
        py::list list;
        for (const auto& item : value) list.append(jsonToPython(item));
        return std::move(list);
    }
    case json::value_t::object: {
        py::dict dict;
        for (const auto& [key, item] : value.items()) dict[py::str(key)] = jsonToPython(item);
        return std::move(dict);
    }
    case json::value_t::binary:
    case json::value_t::discarded: break;
    }
    throwError("properties: JSON value of type '", value.type_name(), "' has no Python equivalent");
}

} // namespace viscache
