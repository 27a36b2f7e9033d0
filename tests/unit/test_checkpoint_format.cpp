/// Unit tests of the checkpoint format (io/checkpoint.*): version 2 carries named texts (the
/// resolved case of a checkpoint written from Python), and version 1 files, without them, are
/// still read.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "io/checkpoint.hpp"

namespace rbcsph::io {
namespace {

namespace fs = std::filesystem;

Checkpoint smallCheckpoint() {
    Checkpoint c;
    c.time = 1.5e-3;
    c.step = 42;
    ParticleInit pi;
    pi.r = {1e-6, 2e-6};
    pi.rho = pi.rho0 = 1000;
    c.particles.add(pi);
    pi.id = 1;
    c.particles.add(pi);
    c.extra["loop.counters"] = {1, 2, 3};
    return c;
}

std::string readAll(const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::uint64_t fnv1a(const std::string& s) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : s) { h ^= c; h *= 1099511628211ull; }
    return h;
}

TEST(CheckpointFormat, TextsRoundTrip) {
    const fs::path f = fs::temp_directory_path() / ("rbcsph_ck_texts_" + std::to_string(::getpid()) + ".bin");
    Checkpoint c = smallCheckpoint();
    c.text["case.resolved_toml"] = "[case]\nkind = \"channel\"\n";
    writeCheckpoint(f, c);
    const Checkpoint r = readCheckpoint(f);
    EXPECT_EQ(r.step, 42);
    EXPECT_EQ(r.text.at("case.resolved_toml"), c.text.at("case.resolved_toml"));
    EXPECT_EQ(r.extra.at("loop.counters"), c.extra.at("loop.counters"));
    fs::remove(f);
}

/// The current file re-encoded as an older version: without the avx, avy arrays (added in 3),
/// and for version 1 without the texts' count at the end of the payload (added in 2).
std::string olderVersion(const std::string& current, std::uint32_t version) {
    constexpr std::size_t head = 8 + 4 + 8;
    std::uint64_t size;
    std::memcpy(&size, current.data() + 12, 8);
    std::string payload = current.substr(head, size);
    for (const std::string name : {"avx", "avy"}) {
        // A field is its name (u64 length, bytes) and its array (u64 count, 8-byte values).
        std::string key(8, '\0');
        const std::uint64_t len = name.size();
        std::memcpy(key.data(), &len, 8);
        key += name;
        const std::size_t at = payload.find(key);
        EXPECT_NE(at, std::string::npos) << name;
        std::uint64_t n;
        std::memcpy(&n, payload.data() + at + key.size(), 8);
        payload.erase(at, key.size() + 8 + n * 8);
    }
    if (version == 1) payload.resize(payload.size() - 8);  // the u64 count of texts (0)
    std::string out = current.substr(0, 8);
    const std::uint64_t newSize = payload.size(), sum = fnv1a(payload);
    out.append(reinterpret_cast<const char*>(&version), 4);
    out.append(reinterpret_cast<const char*>(&newSize), 8);
    out += payload;
    out.append(reinterpret_cast<const char*>(&sum), 8);
    return out;
}

TEST(CheckpointFormat, VersionOneAndTwoFilesAreStillRead) {
    const fs::path f = fs::temp_directory_path() / ("rbcsph_ck_old_" + std::to_string(::getpid()) + ".bin");
    Checkpoint c = smallCheckpoint();
    c.particles.avx = {1.0, 2.0};  // not in the older versions: read back as 0
    writeCheckpoint(f, c);
    const std::string current = readAll(f);
    for (std::uint32_t version : {1u, 2u}) {
        std::ofstream(f, std::ios::binary | std::ios::trunc) << olderVersion(current, version);
        const Checkpoint r = readCheckpoint(f);
        EXPECT_EQ(r.step, 42) << version;
        EXPECT_EQ(r.particles.size(), 2u) << version;
        EXPECT_EQ(r.particles.x, c.particles.x) << version;
        EXPECT_EQ(r.particles.avx, (std::vector<Real>{0.0, 0.0})) << version;
        EXPECT_EQ(r.particles.avy, (std::vector<Real>{0.0, 0.0})) << version;
        EXPECT_TRUE(r.text.empty()) << version;
        EXPECT_EQ(r.extra.at("loop.counters"), c.extra.at("loop.counters")) << version;
    }
    // A version from the future is refused with both ends of the readable range.
    std::string future = current;
    future[8] = 4;
    std::ofstream(f, std::ios::binary | std::ios::trunc) << future;
    try {
        (void)readCheckpoint(f);
        ADD_FAILURE() << "version 4 read";
    } catch (const UserError& e) {
        EXPECT_NE(std::string(e.what()).find("format version 4, this rbcsph reads 1 to 3"), std::string::npos) << e.what();
    }
    fs::remove(f);
}

}  // namespace
}  // namespace rbcsph::io
