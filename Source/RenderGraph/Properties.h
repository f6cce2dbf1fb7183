#pragma once
#include "Core/Error.h"
#include <nlohmann/json.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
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
        const json& value = mJson.at(key);
        if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) return getNumber<T>(key, value);
        try {
            return value.get<T>();
        } catch (const std::exception& e) {
            throwError("property '", key, "': expected ", typeNameOf(defaultValue), ", got ", value.dump());
        }
    }
    template <typename T> void set(const std::string& key, const T& value) { mJson[key] = value; }
    const json& toJson() const { return mJson; }
    /// Logs one warning per key that no get() asked for: "<owner>: unknown property 'key'".
    void warnUnknownKeys(const std::string& owner) const;
    /// A Falcor option the pass accepts but does not model: marks `key` read and, when the
    /// script set it to something other than Falcor's default `falcorDefault`, logs one warning
    /// naming it and saying what is done instead. A script that sets Falcor's default asks for
    /// nothing this renderer does differently, so it stays silent.
    void noteUnmodelled(const std::string& owner, const std::string& key, const json& falcorDefault,
                        const std::string& instead) const;
    std::set<std::string> unknownKeys() const;

private:
    /// nlohmann converts numbers with a plain cast: 1e30 into an integer is undefined behaviour,
    /// -1 into an unsigned wraps to 4294967295 and 1e300 into a float becomes infinity. Numbers
    /// are therefore checked against T's range here (infinity and NaN are left to the pass); an
    /// integer property also takes a float with an integral value (4.0), as Python users write.
    template <typename T> static T getNumber(const std::string& key, const json& value) {
        using limits = std::numeric_limits<T>;
        const char* expected = std::is_integral_v<T> ? "an integer" : "a number";
        if (!value.is_number()) throwError("property '", key, "': expected ", expected, ", got ", value.dump());
        if constexpr (std::is_integral_v<T>) {
            bool inRange;
            if (value.is_number_unsigned()) {
                inRange = value.get<uint64_t>() <= uint64_t(limits::max());
            } else if (value.is_number_integer()) {
                const int64_t i = value.get<int64_t>();
                inRange = i >= 0 ? uint64_t(i) <= uint64_t(limits::max()) : std::is_signed_v<T> && i >= int64_t(limits::min());
            } else {
                // [lower, upper) are exact doubles: +-2^digits for signed T, [0, 2^digits) for unsigned.
                const double d = value.get<double>(), upper = std::ldexp(1.0, limits::digits);
                inRange = std::isfinite(d) && d == std::trunc(d) && d >= (std::is_signed_v<T> ? -upper : 0.0) && d < upper;
            }
            if (!inRange)
                throwError("property '", key, "': expected an integer in ", +limits::min(), "..", +limits::max(), ", got ",
                           value.dump());
        } else if (const double d = value.get<double>(); std::isfinite(d) && std::abs(d) > double(limits::max())) {
            throwError("property '", key, "': expected a number in ", -limits::max(), "..", limits::max(), ", got ",
                       value.dump());
        }
        return value.get<T>();
    }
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
