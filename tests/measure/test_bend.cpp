// The cantilever bend: the static solve agrees with the thesis's dynamic protocol, and the
// bending profile follows the cantilever equation (Eq. 28).
#include <gtest/gtest.h>

#include <algorithm>

#include "backends/registry.h"
#include "core/error.h"
#include "core/units.h"
#include "measure/baseline.h"
#include "measure/bend.h"
#include "measure/calibrate.h"

namespace tsg::test {
namespace {

// 1 %: the bound. The dynamic run stops when the estimated creep left is below 0.1 % of
// y(L); the rest of the difference is the linearisation of the static solve (y/L = 1 %).
// Eq. 25 and 28 by hand: F = 2 on the end of L = 10 deflecting it by 5 gives EI = 2000 / 15;
// the curve passes through y(L) and at L / 2 is (3/4 - 1/8) / 2 = 5/16 of it.
TEST(Bend, CantileverEquations) {
  const double ei = cantilever_ei(2, 10, 5);
  EXPECT_DOUBLE_EQ(ei, 2000.0 / 15);
  EXPECT_DOUBLE_EQ(cantilever_deflection(2, 10, ei, 10), 5);
  EXPECT_DOUBLE_EQ(cantilever_deflection(2, 10, ei, 5), 5 * 5.0 / 16);
  EXPECT_EQ(cantilever_deflection(2, 10, ei, 0), 0);
}

// The spring-compound baseline has no bending stiffness: its end drifts on under the load,
// while the filament has settled.
TEST(Bend, TheCompoundBaselineKeepsDrifting) {
  const double early = compound_deflection(make_backend("cpu", {1}), 30, 1e-6, 5, 5, 5000);
  const double late = compound_deflection(make_backend("cpu", {1}), 30, 1e-6, 5, 5, 10000);
  EXPECT_GT(early, 0);
  EXPECT_GT(late, 1.2 * early);
}

TEST(Bend, StaticAndDynamicAgreeWithinOnePercent) {
  for (double k : {0.1, 0.3}) {
    TensegrityParams p;
    p.k_aa = p.k_ap = k;
    const Cantilever c = make_small_deflection_cantilever(p);
    const BendResult s = bend_static(c), d = bend_dynamic(c, make_backend("cpu"));
    std::printf("k_aa = k_ap = %.2f: static EI_sim %.5g, dynamic %.5g after %llu cycles\n", k,
                s.ei_sim, d.ei_sim, (unsigned long long)d.cycles);
    EXPECT_TRUE(d.converged);
    EXPECT_NEAR(d.ei_sim / s.ei_sim, 1.0, 0.01) << "k " << k;
    EXPECT_NEAR(s.deflection_end / c.length, 0.01, 1e-9);
  }
}

// The cuda issue's bound: the dynamic bend on cuda agrees with cpu within 0.5 % (both in float;
// they differ in nothing but the device), for the default filament and for one calibrated to
// 1e-25 N m^2 (the calibration's dynamic check, `tsg calibrate --verify --backend cuda`).
// Skips where cuda is not built or has no device.
TEST(Bend, CudaAgreesWithCpuWithinHalfAPercent) {
  const std::vector<std::string> names = backend_names();
  if (std::find(names.begin(), names.end(), "cuda") == names.end())
    GTEST_SKIP() << "this build has no cuda backend (no CUDA compiler was found)";
  if (const std::string why = backend_unavailable("cuda"); !why.empty()) GTEST_SKIP() << why;
  CalibrateRequest q;
  q.ei_sim = 1e-25 / microtubule_units().flexural_rigidity_si(1.0);
  for (const TensegrityParams& p : {TensegrityParams{}, calibrate(q).params}) {
    const Cantilever c = make_small_deflection_cantilever(p);
    const BendResult cpu = bend_dynamic(c, make_backend("cpu"));
    const BendResult gpu = bend_dynamic(c, make_backend("cuda"));
    std::printf("EI_sim: cpu %.6g (%llu cycles), cuda %.6g (%llu cycles)\n", cpu.ei_sim,
                (unsigned long long)cpu.cycles, gpu.ei_sim, (unsigned long long)gpu.cycles);
    EXPECT_TRUE(gpu.converged);
    EXPECT_NEAR(gpu.ei_sim / cpu.ei_sim, 1.0, 0.005);
    EXPECT_NEAR(gpu.deflection_end / cpu.deflection_end, 1.0, 0.005);
  }
}

// Eq. 28 within 2 % of y(L) (the bound) for a flexible, a default and a rigid object.
TEST(Bend, ProfileFollowsTheCantileverEquation) {
  for (double k : {0.02, 0.1, 0.3}) {
    TensegrityParams p;
    p.k_aa = p.k_ap = k;
    const BendResult s = bend_static(make_small_deflection_cantilever(p));
    EXPECT_LT(s.profile_max_error, 0.02) << "k " << k;
    EXPECT_GT(s.ei_sim, 0);
  }
  TensegrityParams p;
  const BendResult d = bend_dynamic(make_small_deflection_cantilever(p), make_backend("cpu"));
  EXPECT_LT(d.profile_max_error, 0.02);
}

TEST(Bend, RigidityGrowsWithTheAnchorConstants) {
  TensegrityParams soft, stiff;
  stiff.k_ap = 2 * soft.k_ap;
  const double a = bend_static(make_small_deflection_cantilever(soft)).ei_sim;
  const double b = bend_static(make_small_deflection_cantilever(stiff)).ei_sim;
  EXPECT_GT(b, 1.5 * a);  // SPEC section 8: EI exactly proportional to k_ap (here 2x)
  EXPECT_NEAR(b / a, 2.0, 0.02);
}

TEST(Bend, BadInputsAreRefused) {
  TensegrityParams p;
  EXPECT_THROW(make_cantilever(p, 0, 0.0), ParameterError);
  EXPECT_THROW(make_cantilever(p, 1000, 1e-5), ParameterError);
  p.n_sections = 0;
  EXPECT_THROW(make_cantilever(p, 0, 1e-5), ParameterError);
}

}  // namespace
}  // namespace tsg::test
