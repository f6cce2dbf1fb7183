#pragma once
#include "Core/Error.h"
#include <any>
#include <map>
#include <string>

namespace viscache {

/// The per-graph shared dictionary (Falcor's InternalDictionary): passes publish values for
/// each other under string keys. It lives as long as the compiled graph (across frames, not
/// across recompiles).
class Dictionary {
public:
    template <typename T> void set(const std::string& key, T value) { mValues[key] = std::move(value); }
    bool has(const std::string& key) const { return mValues.count(key) != 0; }
    template <typename T> T get(const std::string& key) const {
        auto it = mValues.find(key);
        if (it == mValues.end()) throwError("dictionary has no key '", key, "'");
        const T* value = std::any_cast<T>(&it->second);
        if (!value) throwError("dictionary key '", key, "' holds a different type");
        return *value;
    }
    template <typename T> T getOr(const std::string& key, const T& fallback) const {
        auto it = mValues.find(key);
        if (it == mValues.end()) return fallback;
        const T* value = std::any_cast<T>(&it->second);
        return value ? *value : fallback;
    }
    void erase(const std::string& key) { mValues.erase(key); }
    void clear() { mValues.clear(); }

private:
    std::map<std::string, std::any> mValues;
};

} // namespace viscache
