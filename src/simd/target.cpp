#include "simd/target.hpp"

#include <hwy/highway.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cstdlib>

#include "core/error.hpp"

namespace rbcsph::simd {

namespace {
/// The bits of a target set, best (lowest bit) first.
std::vector<Target> bitsOf(std::int64_t set) {
    std::vector<Target> out;
    for (; set != 0; set &= set - 1) out.push_back(set & -set);
    return out;
}

/// The values RBCSPH_SIMD knows, whether or not this machine has them.
constexpr const char* kOptions[] = {"avx512", "avx2", "sse4", "neon", "scalar"};

std::string joined(const std::vector<Target>& ts) {
    std::string s;
    for (Target t : ts) {
        const std::string o = optionName(t);
        if (s.find(o) != std::string::npos) continue;  // AVX3_DL and AVX3 are both "avx512"
        s += (s.empty() ? "" : ", ") + o;
    }
    return s;
}

Target choose() {
    const std::vector<Target> available = availableTargets();
    RBCSPH_CHECK(!available.empty());
    const char* env = std::getenv("RBCSPH_SIMD");
    if (env == nullptr || *env == '\0') return available.front();
    std::string want(env);
    std::transform(want.begin(), want.end(), want.begin(), [](unsigned char c) { return std::tolower(c); });
    if (const Target t = targetFromOption(want, available); t != 0) return t;
    const bool known = std::find(std::begin(kOptions), std::end(kOptions), want) != std::end(kOptions);
    throw UserError("RBCSPH_SIMD=" + std::string(env) +
                    (known ? ": not available on this processor or not compiled into this build"
                           : ": unknown target (valid: avx512, avx2, sse4, neon, scalar)") +
                    " (available: " + joined(available) + ")");
}
}  // namespace

std::vector<Target> compiledTargets() { return bitsOf(HWY_TARGETS); }

std::vector<Target> availableTargets() { return bitsOf(HWY_TARGETS & hwy::SupportedTargets()); }

Target chosenTarget() {
    // Decided once: a function-local static is initialised thread-safely, and a throw leaves
    // it uninitialised (the next call throws the same error).
    static const Target chosen = choose();
    return chosen;
}

std::string targetName(Target t) { return hwy::TargetName(t); }

std::string optionName(Target t) {
    if (t == HWY_AVX3 || t == HWY_AVX3_DL) return "avx512";
    if (t == HWY_EMU128 || t == HWY_SCALAR) return "scalar";
    std::string s = hwy::TargetName(t);
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

Target targetFromOption(const std::string& option, const std::vector<Target>& available) {
    for (Target t : available)  // best first: "avx512" is AVX3_DL where both are there
        if (optionName(t) == option) return t;
    return 0;
}

std::size_t dispatchIndex(Target t) {
    // Highway's own mapping from a target to its slot in HWY_EXPORT tables, on a local
    // object (Highway's process-wide one, used by HWY_DYNAMIC_DISPATCH, is left alone);
    // worked out once per bit (the kernels ask per chunk of particles).
    static const std::array<std::size_t, 64> slots = [] {
        std::array<std::size_t, 64> s{};
        for (std::size_t bit = 0; bit < 64; ++bit) {
            hwy::ChosenTarget slot;
            slot.Update(std::int64_t{1} << bit);
            s[bit] = slot.GetIndex();
        }
        return s;
    }();
    RBCSPH_CHECK(t != 0 && (t & (t - 1)) == 0);
    return slots[static_cast<std::size_t>(std::countr_zero(static_cast<std::uint64_t>(t)))];
}

}  // namespace rbcsph::simd
