#include "Support/GpuTest.h"
#include <sstream>

namespace viscache::test {

std::shared_ptr<Device> sharedDevice() {
    static std::shared_ptr<Device> device = [] {
        DeviceDesc desc;
        desc.enableValidation = true;
        return Device::create(desc);
    }();
    return device;
}

std::string sourcePath(const std::string& relative) { return std::string(VISCACHE_SOURCE_DIR) + "/" + relative; }
std::string binaryPath(const std::string& relative) { return std::string(VISCACHE_BINARY_DIR) + "/" + relative; }

void GpuTest::SetUp() {
    device = sharedDevice();
    ASSERT_TRUE(device->validationEnabled()) << "VK_LAYER_KHRONOS_validation must be available for GPU tests";
    device->clearValidationMessages();
    ctx = std::make_unique<RenderContext>(device);
}

void GpuTest::TearDown() {
    ctx.reset();
    device->waitIdle();
    std::ostringstream os;
    for (const auto& m : device->validationMessages()) os << "\n  " << m;
    EXPECT_EQ(device->validationMessageCount(), 0u) << "validation messages during this test:" << os.str();
}

} // namespace viscache::test
