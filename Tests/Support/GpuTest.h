#pragma once
// A GPU test fixture: one lavapipe device with the Khronos validation layer, shared by the
// whole test executable (device creation costs ~100 ms), and a check after every test that
// the layer reported nothing during it.
#include "Core/Device.h"
#include "Core/RenderContext.h"
#include <gtest/gtest.h>
#include <memory>
#include <string>

namespace viscache::test {

/// The shared validated device (created on first use).
std::shared_ptr<Device> sharedDevice();

/// Absolute path of a file in the source tree, e.g. sourcePath("Scenes/CornellBox.gltf").
std::string sourcePath(const std::string& relative);
/// Absolute path in the build tree.
std::string binaryPath(const std::string& relative);

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override;
    void TearDown() override;
    std::shared_ptr<Device> device;
    std::unique_ptr<RenderContext> ctx;
};

} // namespace viscache::test
