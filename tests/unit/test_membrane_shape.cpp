// Presets and their N-rescaling, ring construction, rotation-invariant shape metrics (checked on
// the circle and on the Evans & Fung 1972 section), and reading shape.csv back.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "core/error.hpp"
#include "membrane/membrane_params.hpp"
#include "membrane/ring_energy.hpp"
#include "membrane/ring_shape.hpp"

using namespace rbcsph;
using namespace rbcsph::membrane;

namespace {
constexpr Real kPi = std::numbers::pi;
}

TEST(MembraneParams, PresetsAreThePapersNumbersAtTheReferenceRing) {
    const MembraneParams a = MembraneParams::section21();
    EXPECT_DOUBLE_EQ(a.kl, 3e-12);
    EXPECT_DOUBLE_EQ(a.kb, 3e-12);
    EXPECT_DOUBLE_EQ(a.ks, 3e-8);
    EXPECT_DOUBLE_EQ(a.se, 0.55 * kPi * 2.8e-6 * 2.8e-6);
    EXPECT_DOUBLE_EQ(a.l0, 2 * 2.8e-6 * std::sin(kPi / 88));
    const MembraneParams b = MembraneParams::table1();
    EXPECT_DOUBLE_EQ(b.kl, 5e-8);
    EXPECT_DOUBLE_EQ(b.kb, 5e-10);
    EXPECT_DOUBLE_EQ(b.ks, 5e-5);
    // REFERENCES.md section 1: kappa = Kb l0/4 = 1.5e-19 J, Kl/l0 = 15 uN/m (rounded there to
    // 2 digits, hence 1 %).
    EXPECT_NEAR(a.bendingRigidity(), 1.5e-19, 0.01 * 1.5e-19);
    EXPECT_NEAR(a.stretchModulus(), 15e-6, 0.01 * 15e-6);
    EXPECT_EQ(presetByName("table-1").kl, 5e-8);
    EXPECT_THROW(presetByName("table-2"), UserError);
}

TEST(MembraneParams, RescalingKeepsTheContinuumModuli) {
    const MembraneParams ref = MembraneParams::section21();
    for (int n : {44, 176, 300}) {
        const MembraneParams p = MembraneParams::section21(n);
        // kappa = Kb l0/4 and Kl/l0 fixed (exact up to round-off); Ks and se unchanged.
        EXPECT_NEAR(p.bendingRigidity(), ref.bendingRigidity(), 1e-14 * ref.bendingRigidity());
        EXPECT_NEAR(p.stretchModulus(), ref.stretchModulus(), 1e-14 * ref.stretchModulus());
        EXPECT_EQ(p.ks, ref.ks);
        EXPECT_EQ(p.se, ref.se);
        EXPECT_NEAR(p.l0 * n, ref.l0 * 88, 1e-3 * ref.l0 * 88);  // chord ~ 2 pi R0/N
    }
}

TEST(RingShape, CircleMetrics) {
    const Real r = 2.8e-6;
    const auto ring = makeCircle(400, r, {1e-6, -3e-6});
    const ShapeMetrics m = measureShape(ring);
    // The inscribed 400-gon: extents are 2r up to cos(pi/400) (3e-5), area and perimeter up
    // to the polygon's (pi/400)^2 deficit (4e-5 and 1e-5); 1e-4 covers all.
    EXPECT_NEAR(m.length, 2 * r, 1e-4 * r);
    EXPECT_NEAR(m.rimThickness, 2 * r, 1e-4 * r);
    EXPECT_NEAR(m.centreThickness, 2 * r, 1e-4 * r);
    EXPECT_NEAR(m.area, kPi * r * r, 1e-4 * m.area);
    EXPECT_NEAR(m.perimeter, 2 * kPi * r, 1e-4 * m.perimeter);
    EXPECT_NEAR(m.reducedArea, 1.0, 1e-4);
    EXPECT_NEAR(m.centroid.x, 1e-6, 1e-12);
    EXPECT_NEAR(m.centroid.y, -3e-6, 1e-12);
}

TEST(RingShape, EvansFungSectionReproducesThePublishedNumbers) {
    const ShapeMetrics m = measureShape(makeEvansFungSection(4000));
    using EF = EvansFung;
    // Diameter and centre thickness are exact properties of the formula (D, D c0/2).
    EXPECT_NEAR(m.length, EF::diameter, 1e-6 * EF::diameter);
    EXPECT_NEAR(m.centreThickness, EF::centreThickness, 1e-3 * EF::centreThickness);
    // The formula's maximum thickness is 2.566 um; Evans & Fung quote 2.58 um from the data
    // the formula was fitted to: 1 %.
    EXPECT_NEAR(m.rimThickness, EF::rimThickness, 0.01 * EF::rimThickness);
    // REFERENCES.md gives area and perimeter to 4 digits: 0.05 %.
    EXPECT_NEAR(m.area, EF::sectionArea, 5e-4 * EF::sectionArea);
    EXPECT_NEAR(m.perimeter, EF::sectionPerimeter, 5e-4 * EF::sectionPerimeter);
    EXPECT_NEAR(m.rimThicknessA, m.rimThicknessB, 1e-9 * m.rimThickness);
}

TEST(RingShape, MetricsAreRotationAndTranslationInvariant) {
    const auto ef = makeEvansFungSection(500);
    const ShapeMetrics ref = measureShape(ef);
    for (Real angle : {0.3, 1.2, 2.9}) {
        std::vector<Vec2> r(ef.size());
        for (std::size_t i = 0; i < ef.size(); ++i)
            r[i] = Vec2{5e-6, 1e-6} + Vec2{std::cos(angle) * ef[i].x - std::sin(angle) * ef[i].y,
                                          std::sin(angle) * ef[i].x + std::cos(angle) * ef[i].y};
        const ShapeMetrics m = measureShape(r);
        // Round-off on the principal-axis angle and on the vertex abscissae: 1e-9 relative.
        EXPECT_NEAR(m.length, ref.length, 1e-9 * ref.length);
        EXPECT_NEAR(m.rimThickness, ref.rimThickness, 1e-9 * ref.length);
        EXPECT_NEAR(m.centreThickness, ref.centreThickness, 1e-9 * ref.length);
        EXPECT_NEAR(m.area, ref.area, 1e-12 * ref.area);
        const auto aligned = alignShape(r, false, {});
        const ShapeMetrics ma = measureShape(aligned);
        EXPECT_NEAR(ma.majorAxisAngle, 0.0, 1e-9);
        EXPECT_NEAR(norm(ma.centroid), 0.0, 1e-15);
        const ShapeMetrics mv = measureShape(alignShape(r, true, {1e-6, 1e-6}));
        EXPECT_NEAR(std::abs(mv.majorAxisAngle), kPi / 2, 1e-9);
    }
}

TEST(RingShape, PerturbationsAreDeterministicAndMode2IsAnEllipse) {
    auto a = makeCircle(88, 2.8e-6);
    auto b = a;
    perturbRandom(a, 1e-8, 42);
    perturbRandom(b, 1e-8, 42);
    EXPECT_EQ(a, b);
    auto e = makeCircle(88, 2.8e-6);
    perturbMode(e, 2, 0.01);
    const ShapeMetrics m = measureShape(e);
    // r = R (1 + 0.01 cos 2 phi): extents 2R(1.01) along x and 2R(0.99) along y.
    EXPECT_NEAR(m.length, 2 * 2.8e-6 * 1.01, 1e-9);
    EXPECT_NEAR(m.centreThickness, 2 * 2.8e-6 * 0.99, 1e-9);
}

TEST(ShapeFile, RoundTripAndErrors) {
    const auto dir = std::filesystem::temp_directory_path() / ("rbcsph_test_shape_file_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto ring = makeEvansFungSection(50);
    {
        std::ofstream out(dir / "shape.csv");
        out << "x [m],y [m]\n";
        out.precision(17);
        for (const Vec2& v : ring) out << v.x << ',' << v.y << '\n';
    }
    const auto back = loadShape(dir / "shape.csv");
    ASSERT_EQ(back.size(), ring.size());
    for (std::size_t i = 0; i < ring.size(); ++i) EXPECT_EQ(back[i], ring[i]);
    EXPECT_THROW(loadShape(dir / "missing.csv"), UserError);
    {
        std::ofstream out(dir / "bad.csv");
        out << "x [m],y [m]\n1e-6,2e-6\n1e-6,abc\n";
    }
    EXPECT_THROW(loadShape(dir / "bad.csv"), UserError);
    {
        std::ofstream out(dir / "short.csv");
        out << "x [m],y [m]\n1e-6,2e-6\n2e-6,2e-6\n";
    }
    EXPECT_THROW(loadShape(dir / "short.csv"), UserError);
    // A flat ring (all points on a line: no area) and one with a repeated point (a spring of
    // zero length) are refused by name, not left to become NaN in the first step.
    {
        std::ofstream out(dir / "flat.csv");
        out << "x [m],y [m]\n";
        for (int k = 0; k < 10; ++k) out << k * 1e-7 << ",0\n";
    }
    EXPECT_THROW(loadShape(dir / "flat.csv"), UserError);
    {
        std::ofstream out(dir / "repeated.csv");
        out << "x [m],y [m]\n0,0\n1e-6,0\n1e-6,0\n0,1e-6\n";
    }
    try {
        loadShape(dir / "repeated.csv");
        ADD_FAILURE() << "a repeated point was accepted";
    } catch (const UserError& e) {
        EXPECT_NE(std::string(e.what()).find("points 2 and 3"), std::string::npos) << e.what();
    }
    // A square of side 1 um passes (area 1e-12 m^2 against 1.6e-17 for the threshold).
    {
        std::ofstream out(dir / "square.csv");
        out << "x [m],y [m]\n0,0\n1e-6,0\n1e-6,1e-6\n0,1e-6\n";
    }
    EXPECT_EQ(loadShape(dir / "square.csv").size(), 4U);
    std::filesystem::remove_all(dir);
}

TEST(AlignShape, AnyMajorAxisAngle) {
    // membrane.angle (issue 12): the rest shape rotated so that its major axis makes the given
    // angle with +x, its centroid moved to the given centre; the orientations' angles (0 and
    // pi/2) give the shapes of alignShape(ring, bool) bit for bit.
    const auto ring = makeEvansFungSection(88);
    for (const Real angle : {0.3, -1.2, 1.5}) {
        const auto placed = alignShape(ring, angle, Vec2{5e-6, 6e-6});
        const ShapeMetrics m = measureShape(placed);
        EXPECT_NEAR(m.majorAxisAngle, angle, 1e-12) << angle;
        EXPECT_NEAR(m.centroid.x, 5e-6, 1e-18);
        EXPECT_NEAR(m.centroid.y, 6e-6, 1e-18);
    }
    EXPECT_EQ(alignShape(ring, std::numbers::pi / 2, Vec2{1e-6, 2e-6}), alignShape(ring, true, Vec2{1e-6, 2e-6}));
    EXPECT_EQ(alignShape(ring, 0.0, Vec2{1e-6, 2e-6}), alignShape(ring, false, Vec2{1e-6, 2e-6}));
}
