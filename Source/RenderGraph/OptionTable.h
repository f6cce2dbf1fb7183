#pragma once
#include "Core/ComputeProgram.h"
#include "Core/Error.h"
#include "RenderGraph/Properties.h"
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace viscache {

/// One value of an enumerated option and the name scripts give it.
template <typename E> struct OptionChoice {
    E value;
    const char* name;
};

/// A number as docs/USAGE.md writes it: a power of ten from 1e6 up as 1eN, other integers
/// plainly, anything else in %g form (0.1).
inline std::string formatOptionNumber(double value) {
    char text[64];
    const double exponent = value >= 1e6 ? std::round(std::log10(value)) : 0.0;
    if (value >= 1e6 && value == std::pow(10.0, exponent))
        std::snprintf(text, sizeof text, "1e%d", int(exponent));
    else if (value == std::trunc(value) && std::abs(value) < 9.007199254740992e15)
        std::snprintf(text, sizeof text, "%.0f", value);
    else
        std::snprintf(text, sizeof text, "%g", value);
    return text;
}

/// Where a pass's options are declared once (Falcor's per-pass Options struct with per-field
/// docs; RTXDI's parameter structs). Each entry binds a member of the pass's options struct
/// `Options` to its property name, its range or choices, its doc and, where a shader reads it,
/// the uniform it sets. Parsing, getProperties(), the uniform binding, the names another pass
/// may forward (RTXDIPass) and the rows of the property table in docs/USAGE.md (a test compares
/// them) all come from the table, so adding an option is one entry plus the code that uses it.
/// Defaults are those of a value-initialized `Options`.
template <typename Options> class OptionTable {
public:
    /// Options a user should touch first, and those that exist to measure a design decision
    /// (ablations and baselines: docs/USAGE.md lists them apart).
    enum class Group { Main, Ablation };

    struct Entry {
        std::string name;
        std::string typeText; ///< the "type, unit, range" column of docs/USAGE.md
        std::string uniform;  ///< the shader uniform it sets; empty if the shaders never read it
        std::string uniformType; ///< its GLSL type: uint (integers, bools, enums) or float
        std::string doc;
        Group group = Group::Main;
        std::function<void(Options&, const Properties&)> read; ///< throws naming the property
        std::function<void(const Options&, Properties&)> write;
        std::function<void(const Options&, ComputeVars&)> bind;
    };

    explicit OptionTable(std::string owner) : mOwner(std::move(owner)) {}

    OptionTable& flag(const char* name, bool Options::*member, const char* doc, const char* uniform = "") {
        Entry& e = add(name, "bool", doc, uniform);
        e.read = [member, key = e.name](Options& o, const Properties& p) { o.*member = p.get<bool>(key, o.*member); };
        e.write = [member, key = e.name](const Options& o, Properties& p) { p.set(key, o.*member); };
        bindAs<uint32_t>(e, member);
        return *this;
    }

    /// A number in [lo, hi] (NaN refused); `unit` names what it counts or measures.
    template <typename T>
    OptionTable& range(const char* name, T Options::*member, T lo, T hi, const char* unit, const char* doc, const char* uniform = "") {
        static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>, "range() takes numbers; flag() takes bools");
        std::string type = std::string(std::is_integral_v<T> ? "integer" : "number") + (*unit ? std::string(", ") + unit : "") +
                           ", " + formatOptionNumber(double(lo)) + "–" + formatOptionNumber(double(hi));
        Entry& e = add(name, type, doc, uniform);
        e.read = [member, lo, hi, key = e.name, owner = mOwner](Options& o, const Properties& p) {
            const T value = p.get<T>(key, o.*member);
            if (!(value >= lo && value <= hi)) // also refuses NaN
                throwError(owner, ": property '", key, "' must be in [", +lo, ", ", +hi, "], got ", +value);
            o.*member = value;
        };
        e.write = [member, key = e.name](const Options& o, Properties& p) { p.set(key, o.*member); };
        bindAs<std::conditional_t<std::is_integral_v<T>, uint32_t, float>>(e, member);
        return *this;
    }

    /// One of `choices`, by name.
    template <typename E>
    OptionTable& choice(const char* name, E Options::*member, std::vector<OptionChoice<E>> choices, const char* doc,
                        const char* uniform = "") {
        std::string type, names;
        for (const auto& c : choices) {
            type += std::string(type.empty() ? "" : " \\| ") + "`\"" + c.name + "\"`";
            names += std::string(names.empty() ? "" : ", ") + "\"" + c.name + "\"";
        }
        Entry& e = add(name, type, doc, uniform);
        e.read = [member, choices, names, key = e.name, owner = mOwner](Options& o, const Properties& p) {
            const std::string value = p.get<std::string>(key, nameOf(choices, o.*member));
            for (const auto& c : choices)
                if (value == c.name) {
                    o.*member = c.value;
                    return;
                }
            throwError(owner, ": property '", key, "' must be one of ", names, ", got \"", value, "\"");
        };
        e.write = [member, choices, key = e.name](const Options& o, Properties& p) { p.set(key, std::string(nameOf(choices, o.*member))); };
        bindAs<uint32_t>(e, member);
        return *this;
    }

    /// A number read without a range check of its own, for options whose ranges the options
    /// struct checks as a whole after parsing (with its own messages, and checks between
    /// options); `unitAndRange` completes the "type, unit, range" column after "integer" or
    /// "number". The member may be one of a base of `Options` (a struct the options extend).
    template <typename T, typename Base>
    OptionTable& value(const char* name, T Base::*member, const std::string& unitAndRange, const char* doc, const char* uniform = "") {
        static_assert(std::is_base_of_v<Base, Options>, "the member must be one of Options or of a base of it");
        static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>, "value() takes numbers; flag() takes bools");
        T Options::*m = member;
        const std::string kind = std::is_integral_v<T> ? "integer" : "number";
        Entry& e = add(name, unitAndRange.empty() ? kind : kind + ", " + unitAndRange, doc, uniform);
        e.read = [m, key = e.name](Options& o, const Properties& p) { o.*m = p.get<T>(key, o.*m); };
        e.write = [m, key = e.name](const Options& o, Properties& p) { p.set(key, o.*m); };
        bindAs<std::conditional_t<std::is_integral_v<T>, uint32_t, float>>(e, m);
        return *this;
    }

    /// One bit of a flags word as a bool property (switches the shaders read from one word);
    /// the default is the bit in a value-initialized `Options`. The word may be a base's member.
    template <typename Base> OptionTable& flagBit(const char* name, uint32_t Base::*flags, uint32_t bit, const char* doc) {
        static_assert(std::is_base_of_v<Base, Options>, "the member must be one of Options or of a base of it");
        uint32_t Options::*m = flags;
        Entry& e = add(name, "bool", doc, "");
        e.read = [m, bit, key = e.name](Options& o, const Properties& p) {
            o.*m = p.get<bool>(key, (o.*m & bit) != 0) ? o.*m | bit : o.*m & ~bit;
        };
        e.write = [m, bit, key = e.name](const Options& o, Properties& p) { p.set(key, (o.*m & bit) != 0); };
        e.bind = [](const Options&, ComputeVars&) {};
        return *this;
    }

    /// choice(), refusing an unknown name with the choices in prose, `must be "A", "B" or "C",
    /// got "X"`, where scripts and tests already match that message.
    template <typename E>
    OptionTable& choiceInProse(const char* name, E Options::*member, std::vector<OptionChoice<E>> choices, const char* doc,
                               const char* uniform = "") {
        std::string prose;
        for (size_t i = 0; i < choices.size(); ++i)
            prose += std::string(i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + "\"" + choices[i].name + "\"";
        choice(name, member, choices, doc, uniform);
        Entry& e = mEntries.back();
        e.read = [read = std::move(e.read), choices, prose, key = e.name, owner = mOwner](Options& o, const Properties& p) {
            const std::string value = p.get<std::string>(key, "");
            bool known = !p.has(key);
            for (const auto& c : choices) known = known || value == c.name;
            if (!known) throwError(owner, ": property '", key, "' must be ", prose, ", got \"", value, "\"");
            read(o, p);
        };
        return *this;
    }

    /// Marks the entry added last as an ablation or baseline (see Group).
    OptionTable& ablation() {
        mEntries.back().group = Group::Ablation;
        return *this;
    }

    /// The options `props` asks for, defaults elsewhere; throws naming the first bad property.
    /// Keys no entry reads are left for Properties::warnUnknownKeys.
    Options parse(const Properties& props) const {
        Options o{};
        for (const Entry& e : mEntries) e.read(o, props);
        return o;
    }
    Properties write(const Options& o) const {
        Properties p;
        for (const Entry& e : mEntries) e.write(o, p);
        return p;
    }
    /// Sets every uniform the program declares (a stage reads only some).
    void bind(const Options& o, ComputeVars& vars) const {
        for (const Entry& e : mEntries) e.bind(o, vars);
    }
    const std::vector<Entry>& entries() const { return mEntries; }
    std::vector<std::string> names() const {
        std::vector<std::string> n;
        for (const Entry& e : mEntries) n.push_back(e.name);
        return n;
    }
    /// The GLSL declarations of the options' uniforms ("uint gSeed; float gSpatialRadius; ..."),
    /// for a pass to put in its uniform block through a define, so the block needs no edit when
    /// an option is added.
    std::string uniformDeclarations() const {
        std::string text;
        for (const Entry& e : mEntries)
            if (!e.uniform.empty()) text += e.uniformType + " " + e.uniform + "; ";
        return text;
    }
    /// The first three cells of the entry's row in docs/USAGE.md's property table:
    /// "| `name` | type, unit, range | default |".
    std::string usageRowPrefix(const Entry& e) const {
        const Properties::json value = write(Options{}).toJson().at(e.name);
        std::string text = value.is_number() ? formatOptionNumber(value.get<double>()) : value.dump();
        return "| `" + e.name + "` | " + e.typeText + " | `" + text + "` |";
    }

private:
    Entry& add(const char* name, std::string typeText, const char* doc, const char* uniform) {
        for (const Entry& e : mEntries)
            if (e.name == name) throwError(mOwner, ": option '", name, "' is declared twice");
        mEntries.push_back(Entry{name, std::move(typeText), uniform, "", doc, Group::Main, {}, {}, {}});
        return mEntries.back();
    }
    template <typename E> static const char* nameOf(const std::vector<OptionChoice<E>>& choices, E value) {
        for (const auto& c : choices)
            if (c.value == value) return c.name;
        return "?";
    }
    /// Binds the member as the shader's type U (bool and enums as uint, double as float).
    template <typename U, typename T> static void bindAs(Entry& e, T Options::*member) {
        e.uniformType = std::is_same_v<U, float> ? "float" : "uint";
        if (e.uniform.empty()) {
            e.bind = [](const Options&, ComputeVars&) {};
            return;
        }
        e.bind = [member, uniform = e.uniform](const Options& o, ComputeVars& vars) {
            if (vars.hasVariable(uniform)) vars.set(uniform, U(o.*member));
        };
    }

    std::string mOwner;
    std::vector<Entry> mEntries;
};

} // namespace viscache
