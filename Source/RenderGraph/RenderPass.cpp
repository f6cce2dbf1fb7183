#include "RenderGraph/RenderPass.h"
#include "Core/Error.h"

namespace viscache {

void RenderPass::setProperties(const Properties&) {
    throwError("pass type '", mType, "' cannot change its properties in place; use RenderGraph.updatePass('", mName, "', {...})");
}

} // namespace viscache
