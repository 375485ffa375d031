// The force functions against hand-computed values and their own definitions.
#include <gtest/gtest.h>

#include <cmath>

#include "core/physics.h"

namespace tsg {
namespace {

TEST(ContactForce, ZeroAtTouchAndBeyond) {
  bool capped;
  EXPECT_EQ(contact_force_magnitude(1.0, 1.0, 0.5, 1.0, capped), 0.0);
  EXPECT_EQ(contact_force_magnitude(1.3, 1.0, 0.5, 1.0, capped), 0.0);
  EXPECT_GT(contact_force_magnitude(0.999, 1.0, 0.5, 1.0, capped), 0.0);
}

TEST(ContactForce, HandComputedValue) {
  // r = 0.9, R = 1.1 (radii 0.5 and 0.6), strength 0.4:
  // q = (1.1/0.9)^6 = 3.33... ; F = 0.4 * 1.21 / 5.4 * q (q - 1)
  const double q = std::pow(1.1 / 0.9, 6);
  const double expected = 0.4 * 1.21 / (6 * 0.9) * q * (q - 1);
  bool capped;
  EXPECT_NEAR(contact_force_magnitude(0.9, 1.1, 0.4, 10.0, capped), expected, 1e-14);
  EXPECT_FALSE(capped);
}

TEST(ContactForce, StiffnessAtFirstTouchIsTheCollisionStrength) {
  bool capped;
  const double h = 1e-6, strength = 0.7, touch = 1.3;
  const double slope = contact_force_magnitude(touch - h, touch, strength, 10.0, capped) / h;
  EXPECT_NEAR(slope, strength, 1e-4);
}

TEST(ContactForce, IsMinusTheDerivativeOfTheEnergy) {
  bool capped;
  for (double r : {0.6, 0.8, 0.95, 0.999}) {
    const double h = 1e-7;
    const double dU = (contact_energy(r + h, 1.0, 0.5) - contact_energy(r - h, 1.0, 0.5)) / (2 * h);
    EXPECT_NEAR(-dU, contact_force_magnitude(r, 1.0, 0.5, 1e9, capped), 1e-6) << r;
  }
}

TEST(ContactForce, CapLimitsAndIsReported) {
  bool capped;
  EXPECT_EQ(contact_force_magnitude(0.3, 1.0, 0.5, 0.1, capped), 0.1);
  EXPECT_TRUE(capped);
  EXPECT_EQ(contact_force_magnitude(0.0, 1.0, 0.5, 0.1, capped), 0.1);
  EXPECT_TRUE(capped);
}

TEST(ContactForce, ExactlyAntisymmetric) {
  const Vec3d a{0.1, 0.2, 0.3}, b{0.6, -0.1, 0.45};
  bool t1, c1, t2, c2;
  const Vec3d fa = contact_force(a, b, 0, 1, 1.0, 0.5, 1.0, t1, c1);
  const Vec3d fb = contact_force(b, a, 1, 0, 1.0, 0.5, 1.0, t2, c2);
  EXPECT_TRUE(t1 && t2);
  EXPECT_EQ(fa, -fb);
  EXPECT_LT(dot(fa, b - a), 0.0) << "repulsive";
}

TEST(SpringForce, HookeAlongTheLine) {
  const Vec3d f = spring_force(Vec3d{0, 0, 0}, Vec3d{3, 4, 0}, 4.0, 0.5);
  // stretched by 1: pulled towards the other node with 0.5
  EXPECT_NEAR(f.x, 0.5 * 0.6, 1e-15);
  EXPECT_NEAR(f.y, 0.5 * 0.8, 1e-15);
  EXPECT_EQ(f.z, 0.0);
  const Vec3d g = spring_force(Vec3d{0, 0, 0}, Vec3d{1, 0, 0}, 2.0, 0.5);
  EXPECT_NEAR(g.x, -0.5, 1e-15) << "compressed springs push";
  EXPECT_EQ(spring_force(Vec3d{1, 1, 1}, Vec3d{1, 1, 1}, 1.0, 0.5), Vec3d{});
}

// One spring's two ends at once are each end's spring_force, bit for bit, at k_a != k_b.
TEST(SpringForce, BothEndsAtOnceAreEachEndsForce) {
  const Vec3d xa{0.3, -1.7, 2.25}, xb{1.9, 0.4, -0.6};
  for (double rest : {0.0, 1.0, 3.7, 9.0}) {
    const SpringEnds<double> f = spring_forces(xa, xb, rest, 0.37, 1.9);
    EXPECT_EQ(f.on_a, spring_force(xa, xb, rest, 0.37)) << rest;
    EXPECT_EQ(f.on_b, spring_force(xb, xa, rest, 1.9)) << rest;
  }
  const SpringEnds<double> none = spring_forces(xa, xa, 1.0, 0.5, 2.0);
  EXPECT_EQ(none.on_a, Vec3d{});
  EXPECT_EQ(none.on_b, Vec3d{});
}

// The kick variance makes the damped recursion V = a^2 (V + s^2) stationary at V = kT.
TEST(Brownian, HalfWidthGivesStationaryVarianceKT) {
  for (double drag : {0.01, 0.05, 0.3, 0.9}) {
    const double kT = 3e-4, a = 1 - drag;
    const double w = brownian_half_width(kT, drag);
    const double s2 = w * w / 3;
    EXPECT_NEAR(a * a * s2 / (1 - a * a), kT, 1e-15) << drag;
  }
  EXPECT_EQ(brownian_half_width(1.0, 0.0), 0.0);
}

TEST(Brownian, KickIsAPureFunctionOfSeedNodeAndCycle) {
  EXPECT_EQ(brownian_kick(3, 10, 99, 1.0), brownian_kick(3, 10, 99, 1.0));
  EXPECT_FALSE(brownian_kick(3, 10, 99, 1.0) == brownian_kick(3, 11, 99, 1.0));
  const Vec3f kf = brownian_kick(3, 10, 99, 1.0f);
  const Vec3d kd = brownian_kick(3, 10, 99, 1.0);
  EXPECT_NEAR(kf.x, kd.x, 1e-7) << "float and double backends see the same kicks";
}

TEST(Integrate, ThesisUpdate) {
  Vec3d x{1, 2, 3}, v{0.1, 0, 0};
  integrate(x, v, Vec3d{0.1, 0.2, 0}, 0.5);
  EXPECT_EQ(v, (Vec3d{0.1, 0.1, 0}));
  EXPECT_EQ(x, (Vec3d{1.1, 2.1, 3}));
}

}  // namespace
}  // namespace tsg
