#include "RenderGraph/RenderPassReflection.h"
#include "Core/Error.h"

namespace viscache {

RenderPassReflection::Field& RenderPassReflection::addInput(const std::string& name, const std::string& description) {
    return add(name, description, Kind::Input);
}

RenderPassReflection::Field& RenderPassReflection::addOutput(const std::string& name, const std::string& description) {
    return add(name, description, Kind::Output);
}

RenderPassReflection::Field& RenderPassReflection::addInputOutput(const std::string& name,
                                                                  const std::string& description) {
    return add(name, description, Kind::InputOutput);
}

RenderPassReflection::Field& RenderPassReflection::addInternal(const std::string& name,
                                                               const std::string& description) {
    return add(name, description, Kind::Internal);
}

const RenderPassReflection::Field* RenderPassReflection::findField(const std::string& name) const {
    for (const Field& field : mFields)
        if (field.name == name) return &field;
    return nullptr;
}

RenderPassReflection::Field& RenderPassReflection::add(const std::string& name, const std::string& description,
                                                       Kind kind) {
    // Field names become the "Pass.field" half of edge strings and the keys of RenderData, so
    // they must be non-empty, free of the separator, and unique within the pass.
    if (name.empty()) throwError("render pass field names must not be empty");
    if (name.find('.') != std::string::npos) throwError("render pass field name '", name, "' must not contain '.'");
    if (findField(name)) throwError("render pass field '", name, "' is declared twice");
    Field field;
    field.name = name;
    field.description = description;
    field.kind = kind;
    mFields.push_back(std::move(field));
    return mFields.back();
}

} // namespace viscache
