#include "Support/ScratchDirectory.h"
#include "Core/Error.h"
#include <gtest/gtest.h>
#include <cerrno>
#include <cstring>
#include <stdlib.h>
#include <system_error>
#include <vector>

namespace viscache::test {

ScratchDirectory::ScratchDirectory(const std::string& label) {
    std::string safe = label;
    for (char& c : safe)
        if (c == '/' || c == ' ') c = '_';
    const std::string pattern = (std::filesystem::temp_directory_path() / ("viscache-" + safe + "-XXXXXX")).string();
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    if (!::mkdtemp(name.data()))
        throwError("ScratchDirectory: mkdtemp('", pattern, "') failed: ", std::strerror(errno));
    mPath = name.data();
}

ScratchDirectory::~ScratchDirectory() {
    // A test may have taken away its own write permission (unwritable-folder tests): give it
    // back so that everything can be removed.
    std::error_code ec;
    std::filesystem::permissions(mPath, std::filesystem::perms::owner_all, ec);
    for (auto it = std::filesystem::recursive_directory_iterator(mPath, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec))
        if (it->is_directory(ec)) std::filesystem::permissions(it->path(), std::filesystem::perms::owner_all, ec);
    std::filesystem::remove_all(mPath, ec);
}

std::string ScratchDirectory::currentTestLabel() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return info ? std::string(info->test_suite_name()) + "." + info->name() : "test";
}

} // namespace viscache::test
