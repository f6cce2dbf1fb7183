#pragma once
#include "Core/Texture.h"
#include <string>
#include <vector>

namespace viscache {

/// What a pass declares about its channels (Falcor's RenderPassReflection). Every channel is a
/// 2-D texture; width/height of 0 mean "the frame's size".
class RenderPassReflection {
public:
    enum class Kind { Input, Output, InputOutput, Internal };
    struct Field {
        std::string name;
        std::string description;
        Kind kind = Kind::Input;
        ResourceFormat format = ResourceFormat::RGBA32Float;
        uint32_t width = 0, height = 0;
        bool optional = false;

        Field& setFormat(ResourceFormat f) { format = f; return *this; }
        Field& setSize(uint32_t w, uint32_t h) { width = w; height = h; return *this; }
        Field& setOptional(bool o = true) { optional = o; return *this; }
        bool isInput() const { return kind == Kind::Input || kind == Kind::InputOutput; }
        bool isOutput() const { return kind == Kind::Output || kind == Kind::InputOutput; }
    };

    Field& addInput(const std::string& name, const std::string& description);
    Field& addOutput(const std::string& name, const std::string& description);
    Field& addInputOutput(const std::string& name, const std::string& description);
    Field& addInternal(const std::string& name, const std::string& description);

    const std::vector<Field>& fields() const { return mFields; }
    const Field* findField(const std::string& name) const;

private:
    Field& add(const std::string& name, const std::string& description, Kind kind);
    std::vector<Field> mFields;
};

} // namespace viscache
