#include "Support/Convergence.h"
#include "RenderGraph/PluginRegistry.h"
#include "Support/GpuTest.h"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iomanip>
#include <iostream>
#include <link.h>
#include <sstream>
#include <sys/file.h>
#include <unistd.h>

namespace viscache::test {

Properties::json neePlusPlusTableProperties() {
    return {{"keyMode", "PosPos"}, {"levels", 1}, {"jitter", false}, {"distanceLod", false}, {"trustThreshold", 1}, {"maxHistory", 255},
            {"capacity", 1 << 20}};
}

void Moments::add(const std::vector<float>& rgba) {
    const size_t pixels = rgba.size() / 4;
    if (sum.empty()) sum.assign(pixels, 0.0), sumSq.assign(pixels, 0.0);
    double image = 0;
    for (size_t i = 0; i < pixels; ++i) {
        double y = 0.2126 * rgba[i * 4] + 0.7152 * rgba[i * 4 + 1] + 0.0722 * rgba[i * 4 + 2];
        if (!std::isfinite(y)) {
            ++nonFinite;
            continue;
        }
        sum[i] += y;
        sumSq[i] += y * y;
        image += y / double(pixels);
    }
    imageMeans.push_back(image);
}

double Moments::varianceOfMean(size_t i) const {
    double m = mean(i);
    return std::max(sumSq[i] - n() * m * m, 0.0) / (n() - 1) / n();
}

double Moments::imageMean() const {
    double s = 0;
    for (double v : imageMeans) s += v;
    return s / n();
}

double Moments::imageMeanVariance() const {
    double m = imageMean(), s = 0;
    for (double v : imageMeans) s += (v - m) * (v - m);
    return s / (n() - 1) / n();
}

Agreement compare(const Moments& estimate, const Moments& reference) {
    Agreement r;
    size_t agree = 0;
    for (size_t i = 0; i < estimate.sum.size(); ++i) {
        double ma = estimate.mean(i), mb = reference.mean(i);
        double se = std::sqrt(estimate.varianceOfMean(i) + reference.varianceOfMean(i));
        // Float round-off where both sides are exact (full shadow, constant emission).
        if (std::abs(ma - mb) <= kAgreementSigmas * se + 1e-6 * std::max(ma, mb) + 1e-7) ++agree;
    }
    r.fraction = double(agree) / double(estimate.sum.size());
    r.disagreeing = estimate.sum.size() - agree;
    const double ref = reference.imageMean();
    r.relativeBias = (estimate.imageMean() - ref) / ref;
    r.relativeSE = std::sqrt(estimate.imageMeanVariance() + reference.imageMeanVariance()) / ref;
    return r;
}

std::ostream& operator<<(std::ostream& os, const Agreement& a) {
    return os << std::fixed << std::setprecision(2) << 100.0 * a.fraction << "% of pixels within " << kAgreementSigmas
              << " SE (" << a.disagreeing << " outside); image mean bias " << std::showpos << 100.0 * a.relativeBias
              << std::noshowpos << "% +- " << 100.0 * a.relativeSE << "% (1 SE)";
}

Agreement expectUnbiased(const std::string& label, const Moments& estimate, const Moments& reference) {
    EXPECT_EQ(estimate.nonFinite, 0u) << label;
    EXPECT_EQ(reference.nonFinite, 0u) << "reference";
    Agreement a = compare(estimate, reference);
    std::cout << label << ": " << a << "\n";
    EXPECT_GE(a.fraction, kMinAgreeingFraction) << label << ": " << a;
    // The image mean averages every pixel, so this is the tightest check of a global bias.
    EXPECT_LE(std::abs(a.relativeBias), kAgreementSigmas * a.relativeSE) << label << ": " << a;
    return a;
}

void connectGBuffer(RenderGraph& g, const std::string& pass, bool motionVectors) {
    for (const char* c : {"posW", "normW", "faceNormalW", "albedo", "viewW", "mtlParams", "emissive"})
        g.addEdge(std::string("GBufferRT.") + c, pass + "." + c);
    if (motionVectors) g.addEdge("GBufferRT.mvec", pass + ".mvec");
}

void renderFrame(RenderContext& ctx, RenderGraph& g) {
    ctx.begin();
    try {
        g.execute(ctx);
    } catch (...) {
        ctx.submit(); // close the half-recorded frame (as Mogwai does), so a test can go on
        throw;
    }
    ctx.submit();
    g.endFrame(ctx);
    expectNoNonFiniteValues(g);
}

void expectNoNonFiniteValues(const RenderGraph& g) {
    for (const auto& [pass, stats] : g.getStatistics()) {
        auto it = stats.find("nonFiniteValues");
        if (it != stats.end()) EXPECT_EQ(it->second, 0.0) << g.getName() << "." << pass << " met NaN or Inf values and wrote them as zero";
    }
}

namespace {

Properties::json referenceProperties() { return {{"samplesPerPixel", kReferenceSpp}, {"seed", 1001}}; }

} // namespace

Moments directLightingReference(const std::shared_ptr<Device>& device, RenderContext& ctx,
                                const std::shared_ptr<Scene>& scene, uvec2 dims, uint32_t frames) {
    auto g = RenderGraph::create(device, "DirectLightingReference");
    g->createPass("GBufferRT", "GBufferRT");
    g->createPass("DirectLighting", "DirectLighting", Properties(referenceProperties()));
    connectGBuffer(*g, "DirectLighting", false);
    g->markOutput("DirectLighting.color");
    g->onResize(dims);
    g->setScene(ctx, scene);
    Moments m;
    for (uint32_t i = 0; i < frames; ++i) {
        renderFrame(ctx, *g);
        m.add(g->getOutput("DirectLighting.color")->readRGBA());
    }
    return m;
}

namespace {

namespace fs = std::filesystem;

/// FNV-1a (64 bit) over the inputs of a shared reference; every string and file enters with its
/// length, so no two different sequences of inputs run together into the same bytes.
struct InputHash {
    uint64_t value = 1469598103934665603ull;
    void bytes(const void* data, size_t n) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < n; ++i) value = (value ^ p[i]) * 1099511628211ull;
    }
    void text(const std::string& s) {
        const uint64_t n = s.size();
        bytes(&n, sizeof n);
        bytes(s.data(), s.size());
    }
    void file(const fs::path& path, const std::string& name) {
        std::ifstream in(path, std::ios::binary);
        if (!in) throw std::runtime_error("shared reference: cannot read " + path.string());
        std::ostringstream contents;
        contents << in.rdbuf();
        text(name);
        text(contents.str());
    }
    /// Every regular file under `dir` (recursively with `recursive`), in sorted order, by its
    /// path relative to `dir`.
    void folder(const fs::path& dir, bool recursive) {
        std::vector<fs::path> files;
        if (recursive) {
            for (const auto& e : fs::recursive_directory_iterator(dir))
                if (e.is_regular_file()) files.push_back(e.path());
        } else {
            for (const auto& e : fs::directory_iterator(dir))
                if (e.is_regular_file()) files.push_back(e.path());
        }
        std::sort(files.begin(), files.end());
        for (const fs::path& f : files) file(f, f.lexically_relative(dir).string());
    }
};

/// The loaded framework library, or empty where the framework is linked into the executable.
std::string frameworkLibraryPath() {
    std::string found;
    dl_iterate_phdr(
        [](dl_phdr_info* info, size_t, void* out) {
            if (info->dlpi_name && fs::path(info->dlpi_name).filename() == "libVisCacheFramework.so") {
                *static_cast<std::string*>(out) = info->dlpi_name;
                return 1;
            }
            return 0;
        },
        &found);
    return found;
}

uint64_t referenceKey(const Device& device, const std::string& scenePath, uvec2 dims, uint32_t frames) {
    InputHash h;
    h.text("DirectLighting reference moments, format 1");
    h.folder(fs::path(scenePath).parent_path(), false); // the scene and any buffer or image it names
    h.text(fs::path(scenePath).filename().string());
    h.folder(device.shaderDir(), true);
    h.file("/proc/self/exe", "executable");
    if (const std::string framework = frameworkLibraryPath(); !framework.empty()) h.file(framework, "framework");
    for (const char* plugin : {"GBufferRT", "DirectLighting"}) h.file(PluginRegistry::instance().loadPluginLibrary(plugin), plugin);
    const VkPhysicalDeviceProperties& p = device.properties();
    h.text(p.deviceName);
    h.bytes(&p.driverVersion, sizeof p.driverVersion);
    h.bytes(&p.apiVersion, sizeof p.apiVersion);
    h.text(referenceProperties().dump());
    h.bytes(&dims, sizeof dims);
    h.bytes(&frames, sizeof frames);
    return h.value;
}

constexpr char kMomentsMagic[8] = {'V', 'C', 'M', 'O', 'M', 'v', '1', '\n'};

/// The file holds the magic, the pixel, sample and non-finite counts (uint64) and the doubles of
/// sum, sumSq and imageMeans. False (and `m` unusable) unless it is whole and of `pixels` pixels
/// and `samples` samples.
bool readMoments(const fs::path& path, uint64_t pixels, uint64_t samples, Moments& m) {
    std::ifstream in(path, std::ios::binary);
    char magic[8];
    uint64_t counts[3];
    if (!in.read(magic, sizeof magic) || !std::equal(magic, magic + 8, kMomentsMagic) ||
        !in.read(reinterpret_cast<char*>(counts), sizeof counts) || counts[0] != pixels || counts[1] != samples)
        return false;
    m.sum.resize(pixels), m.sumSq.resize(pixels), m.imageMeans.resize(samples);
    m.nonFinite = size_t(counts[2]);
    for (std::vector<double>* v : {&m.sum, &m.sumSq, &m.imageMeans})
        if (!in.read(reinterpret_cast<char*>(v->data()), std::streamsize(v->size() * sizeof(double)))) return false;
    return in.peek() == std::ifstream::traits_type::eof();
}

void writeMoments(const fs::path& path, const Moments& m) {
    const fs::path temporary = path.string() + ".tmp-" + std::to_string(::getpid());
    {
        std::ofstream out(temporary, std::ios::binary);
        const uint64_t counts[3] = {m.sum.size(), m.imageMeans.size(), m.nonFinite};
        out.write(kMomentsMagic, sizeof kMomentsMagic);
        out.write(reinterpret_cast<const char*>(counts), sizeof counts);
        for (const std::vector<double>* v : {&m.sum, &m.sumSq, &m.imageMeans})
            out.write(reinterpret_cast<const char*>(v->data()), std::streamsize(v->size() * sizeof(double)));
        if (!out.flush()) throw std::runtime_error("shared reference: cannot write " + temporary.string());
    }
    fs::rename(temporary, path); // atomic: a reader sees the old name absent or the whole file
}

/// An exclusive flock(2) held for the object's lifetime (released by the kernel if the process dies).
class FileLock {
public:
    explicit FileLock(const fs::path& path) : mFd(::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
        if (mFd < 0 || ::flock(mFd, LOCK_EX) != 0) throw std::runtime_error("shared reference: cannot lock " + path.string());
    }
    ~FileLock() { ::close(mFd); }
    FileLock(const FileLock&) = delete;
    FileLock& operator=(const FileLock&) = delete;

private:
    int mFd;
};

} // namespace

Moments sharedDirectLightingReference(const std::shared_ptr<Device>& device, RenderContext& ctx,
                                      const std::string& scenePath, uvec2 dims, uint32_t frames) {
    char key[17];
    std::snprintf(key, sizeof key, "%016llx", static_cast<unsigned long long>(referenceKey(*device, scenePath, dims, frames)));
    const fs::path dir = binaryPath("test-references");
    fs::create_directories(dir);
    const std::string name = fs::path(scenePath).stem().string() + "." + std::to_string(dims.x) + "x" + std::to_string(dims.y) + "." +
                             std::to_string(frames) + "frames." + key;
    const fs::path file = dir / (name + ".moments");
    FileLock lock(dir / (name + ".lock"));
    Moments m;
    if (readMoments(file, uint64_t(dims.x) * dims.y, frames, m)) {
        std::cout << "reference: " << frames << " frames x " << kReferenceSpp << " spp, loaded from " << file.string() << "\n";
        return m;
    }
    const auto t0 = std::chrono::steady_clock::now();
    m = directLightingReference(device, ctx, Scene::load(device, scenePath), dims, frames);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (::testing::Test::HasFailure()) return m; // not for other tests to trust
    writeMoments(file, m);
    std::cout << "reference: " << frames << " frames x " << kReferenceSpp << " spp, rendered in " << seconds << " s, kept in "
              << file.string() << "\n";
    return m;
}

} // namespace viscache::test
