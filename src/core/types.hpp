#pragma once
/// \file Basic numeric types: Real (SI double) and the 2D vector Vec2.
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace rbcsph {

/// All physical quantities are SI doubles (2D quantities are per unit depth; see docs/units.md).
using Real = double;

/// A 2D vector (m, m/s, N/m, ... depending on use). Trivially copyable, constexpr arithmetic.
struct Vec2 {
    Real x = 0;
    Real y = 0;

    constexpr Vec2() noexcept = default;
    constexpr Vec2(Real x_, Real y_) noexcept : x(x_), y(y_) {}

    constexpr Vec2& operator+=(Vec2 o) noexcept { x += o.x; y += o.y; return *this; }
    constexpr Vec2& operator-=(Vec2 o) noexcept { x -= o.x; y -= o.y; return *this; }
    constexpr Vec2& operator*=(Real s) noexcept { x *= s; y *= s; return *this; }
    constexpr Vec2& operator/=(Real s) noexcept { x /= s; y /= s; return *this; }
    friend constexpr Vec2 operator+(Vec2 a, Vec2 b) noexcept { return {a.x + b.x, a.y + b.y}; }
    friend constexpr Vec2 operator-(Vec2 a, Vec2 b) noexcept { return {a.x - b.x, a.y - b.y}; }
    friend constexpr Vec2 operator-(Vec2 a) noexcept { return {-a.x, -a.y}; }
    friend constexpr Vec2 operator*(Real s, Vec2 a) noexcept { return {s * a.x, s * a.y}; }
    friend constexpr Vec2 operator*(Vec2 a, Real s) noexcept { return {s * a.x, s * a.y}; }
    friend constexpr Vec2 operator/(Vec2 a, Real s) noexcept { return {a.x / s, a.y / s}; }
    friend constexpr bool operator==(Vec2 a, Vec2 b) noexcept = default;
};

constexpr Real dot(Vec2 a, Vec2 b) noexcept { return a.x * b.x + a.y * b.y; }
/// z-component of the 3D cross product a x b (positive when b is counter-clockwise of a).
constexpr Real cross(Vec2 a, Vec2 b) noexcept { return a.x * b.y - a.y * b.x; }
constexpr Real norm2(Vec2 a) noexcept { return dot(a, a); }
inline Real norm(Vec2 a) noexcept { return std::sqrt(norm2(a)); }
/// a rotated by +90 degrees.
constexpr Vec2 perp(Vec2 a) noexcept { return {-a.y, a.x}; }

}  // namespace rbcsph

namespace rbcsph {
/// Loops over fewer particles than this run serially: OpenMP's fork/join costs more than the
/// work, and stalls badly when the machine is busy (measured: 40x slower at 500 particles).
/// 2048 lets the 2,416-particle shear case use both cores (1.34x idle; docs/performance.md).
inline constexpr std::size_t kParallelMinParticles = 2048;
}  // namespace rbcsph
