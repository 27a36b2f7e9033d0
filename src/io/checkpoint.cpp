#include "io/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "io/json_writer.hpp"

namespace rbcsph::io {

namespace {

constexpr char kMagic[8] = {'R', 'B', 'C', 'S', 'P', 'H', 'C', 'K'};

std::uint64_t fnv1a(const std::string& s) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : s) { h ^= c; h *= 1099511628211ull; }
    return h;
}

class Writer {
public:
    template <class T>
    void pod(const T& v) { buf_.append(reinterpret_cast<const char*>(&v), sizeof v); }
    void str(const std::string& s) { pod(static_cast<std::uint64_t>(s.size())); buf_ += s; }
    template <class T>
    void vec(const std::vector<T>& v) {
        pod(static_cast<std::uint64_t>(v.size()));
        buf_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
    const std::string& data() const { return buf_; }

private:
    std::string buf_;
};

class Reader {
public:
    Reader(const std::string& data, std::string file) : d_(data), file_(std::move(file)) {}
    template <class T>
    T pod() {
        need(sizeof(T));
        T v;
        std::memcpy(&v, d_.data() + pos_, sizeof v);
        pos_ += sizeof v;
        return v;
    }
    std::string str() {
        const auto n = pod<std::uint64_t>();
        need(n);
        std::string s = d_.substr(pos_, n);
        pos_ += n;
        return s;
    }
    template <class T>
    std::vector<T> vec() {
        const auto n = pod<std::uint64_t>();
        if (n > d_.size() / sizeof(T)) fail("array length beyond the file");
        need(n * sizeof(T));
        std::vector<T> v(n);
        std::memcpy(v.data(), d_.data() + pos_, n * sizeof(T));
        pos_ += n * sizeof(T);
        return v;
    }
    bool done() const { return pos_ == d_.size(); }
    [[noreturn]] void fail(const std::string& what) const {
        throw UserError(file_ + ": corrupt checkpoint: " + what);
    }

private:
    void need(std::uint64_t n) const {
        if (n > d_.size() - pos_) fail("truncated payload");
    }
    const std::string& d_;
    std::string file_;
    std::size_t pos_ = 0;
};

}  // namespace

void writeCheckpoint(const std::filesystem::path& file, const Checkpoint& c) {
    Writer w;
    w.pod(c.time);
    w.pod(static_cast<std::int64_t>(c.step));
    w.pod(static_cast<std::uint64_t>(c.particles.size()));
    for (const auto& f : ParticleSet::realFields()) { w.str(std::string(f.name)); w.vec(c.particles.*f.member); }
    for (const auto& f : ParticleSet::intFields()) { w.str(std::string(f.name)); w.vec(c.particles.*f.member); }
    for (const auto& f : ParticleSet::idFields()) { w.str(std::string(f.name)); w.vec(c.particles.*f.member); }
    w.pod(static_cast<std::uint64_t>(c.extra.size()));
    for (const auto& [k, v] : c.extra) { w.str(k); w.vec(v); }
    w.pod(static_cast<std::uint64_t>(c.text.size()));
    for (const auto& [k, v] : c.text) { w.str(k); w.str(v); }

    std::string out(kMagic, sizeof kMagic);
    const std::uint32_t version = kCheckpointVersion;
    out.append(reinterpret_cast<const char*>(&version), sizeof version);
    const auto size = static_cast<std::uint64_t>(w.data().size());
    out.append(reinterpret_cast<const char*>(&size), sizeof size);
    out += w.data();
    const std::uint64_t sum = fnv1a(w.data());
    out.append(reinterpret_cast<const char*>(&sum), sizeof sum);

    // New file complete on disk before the old one moves aside: at every moment one good
    // checkpoint exists.
    const std::filesystem::path tmp = file.string() + ".new";
    writeFileAtomic(tmp, out);
    std::error_code ec;
    if (std::filesystem::exists(file)) std::filesystem::rename(file, file.string() + ".prev", ec);
    std::filesystem::rename(tmp, file, ec);
    if (ec) throw UserError(file.string() + ": cannot write checkpoint: " + ec.message());
}

Checkpoint readCheckpoint(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw UserError(file.string() + ": no checkpoint to resume from");
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string all = ss.str();
    const std::string name = file.string();
    constexpr std::size_t head = sizeof kMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t);
    if (all.size() < head + sizeof(std::uint64_t) || std::memcmp(all.data(), kMagic, sizeof kMagic) != 0)
        throw UserError(name + ": not an rbcsph checkpoint (bad magic or too short)");
    std::uint32_t version;
    std::memcpy(&version, all.data() + sizeof kMagic, sizeof version);
    if (version < kCheckpointOldestVersion || version > kCheckpointVersion)
        throw UserError(name + ": checkpoint format version " + std::to_string(version) + ", this rbcsph reads " +
                        std::to_string(kCheckpointOldestVersion) + " to " + std::to_string(kCheckpointVersion));
    std::uint64_t size;
    std::memcpy(&size, all.data() + sizeof kMagic + sizeof version, sizeof size);
    if (size != all.size() - head - sizeof(std::uint64_t))
        throw UserError(name + ": corrupt checkpoint: truncated (payload size does not match the file)");
    const std::string payload = all.substr(head, size);
    std::uint64_t sum;
    std::memcpy(&sum, all.data() + head + size, sizeof sum);
    if (sum != fnv1a(payload)) throw UserError(name + ": corrupt checkpoint: checksum mismatch");

    Reader r(payload, name);
    Checkpoint c;
    c.time = r.pod<Real>();
    c.step = r.pod<std::int64_t>();
    const auto n = r.pod<std::uint64_t>();
    auto expectName = [&](std::string_view want) {
        if (r.str() != want) r.fail("field '" + std::string(want) + "' missing or out of order");
    };
    for (const auto& f : ParticleSet::realFields()) {
        if (version < 3 && (f.name == "avx" || f.name == "avy")) {  // not in versions 1 and 2
            (c.particles.*f.member).assign(n, 0.0);
            continue;
        }
        expectName(f.name);
        c.particles.*f.member = r.vec<Real>();
    }
    for (const auto& f : ParticleSet::intFields()) { expectName(f.name); c.particles.*f.member = r.vec<std::int32_t>(); }
    for (const auto& f : ParticleSet::idFields()) { expectName(f.name); c.particles.*f.member = r.vec<std::int64_t>(); }
    for (const auto& f : ParticleSet::realFields())
        if ((c.particles.*f.member).size() != n) r.fail("field '" + std::string(f.name) + "' has the wrong length");
    const auto ne = r.pod<std::uint64_t>();
    for (std::uint64_t k = 0; k < ne; ++k) {
        std::string key = r.str();
        c.extra[key] = r.vec<Real>();
    }
    if (version >= 2) {
        const auto nt = r.pod<std::uint64_t>();
        for (std::uint64_t k = 0; k < nt; ++k) {
            std::string key = r.str();
            c.text[key] = r.str();
        }
    }
    if (!r.done()) r.fail("trailing bytes");
    return c;
}

}  // namespace rbcsph::io
