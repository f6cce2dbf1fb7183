// Device selection and the validation-message counter every GPU test relies on.
#include "Core/Buffer.h"
#include "Support/GpuTest.h"

namespace viscache::test {
namespace {

TEST(DeviceTest, DeviceWithoutRequiredFeaturesIsRefusedNamingThemPerDevice) {
    DeviceDesc desc;
    desc.disabledFeatures = {"rayQuery", "shaderBufferInt64Atomics"};
    try {
        Device::create(desc);
        FAIL() << "a device without ray queries must be refused";
    } catch (const Exception& e) {
        std::string msg = e.what();
        EXPECT_NE(msg.find("no Vulkan device supports what VisCache needs"), std::string::npos) << msg;
        EXPECT_NE(msg.find(sharedDevice()->name() + ": missing rayQuery shaderBufferInt64Atomics"), std::string::npos) << msg;
    }
}

TEST(DeviceTest, MissingExtensionIsNamedToo) {
    DeviceDesc desc;
    desc.disabledFeatures = {"VK_KHR_ray_query"};
    try {
        Device::create(desc);
        FAIL() << "expected an error";
    } catch (const Exception& e) {
        EXPECT_NE(std::string(e.what()).find("missing VK_KHR_ray_query"), std::string::npos) << e.what();
    }
}

TEST(DeviceTest, ValidationMessengerCountsAnInvalidCall) {
    // A separate device, so the deliberate error does not touch the shared one's count.
    DeviceDesc desc;
    desc.enableValidation = true;
    auto device = Device::create(desc);
    ASSERT_EQ(device->validationMessageCount(), 0u);
    VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bci.size = 0; // VUID-VkBufferCreateInfo-size-00912: size must be greater than 0
    bci.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VkBuffer buffer = VK_NULL_HANDLE;
    VkResult r = vkCreateBuffer(device->vk(), &bci, nullptr, &buffer);
    if (r == VK_SUCCESS && buffer) vkDestroyBuffer(device->vk(), buffer, nullptr);
    EXPECT_GE(device->validationMessageCount(), 1u);
    ASSERT_FALSE(device->validationMessages().empty());
    EXPECT_NE(device->validationMessages()[0].find("00912"), std::string::npos) << device->validationMessages()[0];
}

TEST(DeviceTest, BufferLargerThanMemoryIsAClearError) {
    auto device = sharedDevice();
    uint64_t tooLarge = device->deviceLocalMemoryBytes() * 4 + (1ull << 40);
    try {
        Buffer::create(device, tooLarge);
        FAIL() << "expected an allocation error";
    } catch (const Exception& e) {
        EXPECT_NE(std::string(e.what()).find("cannot allocate a buffer of " + std::to_string(tooLarge) + " bytes"), std::string::npos)
            << e.what();
    }
    device->clearValidationMessages(); // the layer may legitimately comment on the refused allocation
}

} // namespace
} // namespace viscache::test
