#pragma once
// A folder of its own for the files one test writes. It is made by mkdtemp under the system's
// temporary directory (TMPDIR, else /tmp), never at a fixed path or in the build tree, so two
// checkouts testing at once, or ctest -j running several test processes, never share one; it
// is removed with everything in it when the owner goes out of scope.
#include <filesystem>
#include <string>

namespace viscache::test {

class ScratchDirectory {
public:
    /// Makes <temp>/viscache-<label>-XXXXXX; the label defaults to the running test's
    /// <suite>.<name> (parameterized names with '/' made file-name safe).
    explicit ScratchDirectory(const std::string& label = currentTestLabel());
    ~ScratchDirectory();
    ScratchDirectory(const ScratchDirectory&) = delete;
    ScratchDirectory& operator=(const ScratchDirectory&) = delete;

    const std::filesystem::path& path() const { return mPath; }
    /// path() / name as a string, for APIs that take file names.
    std::string file(const std::string& name) const { return (mPath / name).string(); }

    /// <suite>.<name> of the running GoogleTest test, or "test" outside one.
    static std::string currentTestLabel();

private:
    std::filesystem::path mPath;
};

} // namespace viscache::test
