#include "RenderGraph/Properties.h"
#include "Core/Log.h"

namespace viscache {

Properties::Properties(json j) : mJson(std::move(j)) {
    // A pass's properties map 1:1 to a Python dict; anything else (a list, a number) is a
    // scripting mistake that would otherwise surface later as a confusing lookup failure.
    if (mJson.is_null()) mJson = json::object();
    if (!mJson.is_object()) throwError("properties must be a JSON object (a dict), got ", mJson.dump());
}

std::set<std::string> Properties::unknownKeys() const {
    std::set<std::string> unknown;
    for (const auto& item : mJson.items())
        if (mRead.count(item.key()) == 0) unknown.insert(item.key());
    return unknown;
}

void Properties::warnUnknownKeys(const std::string& owner) const {
    // One warning per key, so a typo ("samplePatern") is named exactly rather than hidden in a list.
    for (const auto& item : mJson.items())
        if (mRead.count(item.key()) == 0) logWarning(owner, ": unknown property '", item.key(), "'");
}

void Properties::noteUnmodelled(const std::string& owner, const std::string& key, const json& falcorDefault,
                                const std::string& instead) const {
    mRead.insert(key);
    if (!mJson.contains(key)) return;
    const json& value = mJson.at(key);
    // 6500 and 6500.0 are one value to a script, and Falcor's scripts print its float
    // defaults through a double (whiteScale 11.199999809265137 for 11.2f).
    const bool isDefault = value.is_number() && falcorDefault.is_number()
                               ? float(value.get<double>()) == float(falcorDefault.get<double>())
                               : value == falcorDefault;
    if (!isDefault) logWarning(owner, ": property '", key, "' = ", value.dump(), " is not modelled (Falcor's option); ", instead);
}

} // namespace viscache
