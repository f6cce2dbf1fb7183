#pragma once
#include "Core/Error.h"
#include <nlohmann/json.hpp>
#include <set>
#include <string>

namespace viscache {

/// A pass's properties: an ordered JSON object, 1:1 with a Python dict (Falcor's Properties).
/// Passes read known keys with get(); the keys they did not read are reported by
/// warnUnknownKeys(), naming each one, so typos never pass silently.
class Properties {
public:
    using json = nlohmann::ordered_json;
    Properties() : mJson(json::object()) {}
    Properties(json j); // throws unless j is an object

    bool has(const std::string& key) const { return mJson.contains(key); }
    template <typename T> T get(const std::string& key, const T& defaultValue) const {
        mRead.insert(key);
        if (!mJson.contains(key)) return defaultValue;
        try {
            return mJson.at(key).get<T>();
        } catch (const std::exception& e) {
            throwError("property '", key, "': expected ", typeNameOf(defaultValue), ", got ", mJson.at(key).dump());
        }
    }
    template <typename T> void set(const std::string& key, const T& value) { mJson[key] = value; }
    const json& toJson() const { return mJson; }
    /// Logs one warning per key that no get() asked for: "<owner>: unknown property 'key'".
    void warnUnknownKeys(const std::string& owner) const;
    std::set<std::string> unknownKeys() const;

private:
    template <typename T> static const char* typeNameOf(const T&) {
        if constexpr (std::is_same_v<T, bool>) return "a boolean";
        else if constexpr (std::is_integral_v<T>) return "an integer";
        else if constexpr (std::is_floating_point_v<T>) return "a number";
        else if constexpr (std::is_same_v<T, std::string>) return "a string";
        else return "a value of another type";
    }
    json mJson;
    mutable std::set<std::string> mRead;
};

} // namespace viscache
