#pragma once
/// \file Named phase timers for the step loop and the benchmarks (wall-clock seconds).
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace rbcsph {

class Timers {
public:
    /// Index of a named phase, created on first use. Not thread-safe: call from serial code.
    std::size_t slot(const std::string& name) {
        for (std::size_t i = 0; i < entries_.size(); ++i)
            if (entries_[i].first == name) return i;
        entries_.emplace_back(name, 0.0);
        return entries_.size() - 1;
    }
    void add(std::size_t slot, double seconds) { entries_[slot].second += seconds; }
    const std::vector<std::pair<std::string, double>>& entries() const { return entries_; }
    void reset() { for (auto& e : entries_) e.second = 0.0; }

private:
    std::vector<std::pair<std::string, double>> entries_;
};

/// Adds the lifetime of the object to one slot of a Timers.
class ScopedTimer {
public:
    ScopedTimer(Timers& t, std::size_t slot) : t_(t), slot_(slot), start_(std::chrono::steady_clock::now()) {}
    ~ScopedTimer() {
        t_.add(slot_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
    }
    ScopedTimer(const ScopedTimer&) = delete;
    ScopedTimer& operator=(const ScopedTimer&) = delete;

private:
    Timers& t_;
    std::size_t slot_;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace rbcsph
