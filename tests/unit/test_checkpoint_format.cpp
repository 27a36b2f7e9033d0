/// Unit tests of the checkpoint format (io/checkpoint.*): version 2 carries named texts (the
/// resolved case of a checkpoint written from Python), and version 1 files, without them, are
/// still read.
#include <gtest/gtest.h>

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
    const fs::path f = fs::temp_directory_path() / "rbcsph_ck_texts.bin";
    Checkpoint c = smallCheckpoint();
    c.text["case.resolved_toml"] = "[case]\nkind = \"channel\"\n";
    writeCheckpoint(f, c);
    const Checkpoint r = readCheckpoint(f);
    EXPECT_EQ(r.step, 42);
    EXPECT_EQ(r.text.at("case.resolved_toml"), c.text.at("case.resolved_toml"));
    EXPECT_EQ(r.extra.at("loop.counters"), c.extra.at("loop.counters"));
    fs::remove(f);
}

TEST(CheckpointFormat, VersionOneFilesAreStillRead) {
    // A version 1 file is a version 2 file without the texts' count at the end of the payload.
    const fs::path f = fs::temp_directory_path() / "rbcsph_ck_v1.bin";
    writeCheckpoint(f, smallCheckpoint());
    const std::string v2 = readAll(f);
    constexpr std::size_t head = 8 + 4 + 8;
    std::uint64_t size;
    std::memcpy(&size, v2.data() + 12, 8);
    const std::string payload = v2.substr(head, size - 8);  // drop the u64 count of texts (0)
    std::string v1 = v2.substr(0, 8);
    const std::uint32_t version = 1;
    const std::uint64_t newSize = payload.size(), sum = fnv1a(payload);
    v1.append(reinterpret_cast<const char*>(&version), 4);
    v1.append(reinterpret_cast<const char*>(&newSize), 8);
    v1 += payload;
    v1.append(reinterpret_cast<const char*>(&sum), 8);
    std::ofstream(f, std::ios::binary | std::ios::trunc) << v1;
    const Checkpoint r = readCheckpoint(f);
    EXPECT_EQ(r.step, 42);
    EXPECT_EQ(r.particles.size(), 2u);
    EXPECT_TRUE(r.text.empty());
    // A version from the future is refused with both ends of the readable range.
    v1[8] = 3;
    std::ofstream(f, std::ios::binary | std::ios::trunc) << v1;
    try {
        (void)readCheckpoint(f);
        ADD_FAILURE() << "version 3 read";
    } catch (const UserError& e) {
        EXPECT_NE(std::string(e.what()).find("format version 3, this rbcsph reads 1 to 2"), std::string::npos) << e.what();
    }
    fs::remove(f);
}

}  // namespace
}  // namespace rbcsph::io
