// Mean wind and Dryden turbulence (MIL-F-8785C, low altitude).
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "cbfnav/sim/wind/dryden_wind.h"

namespace cbfnav::sim {
namespace {

TEST(DrydenWind, IntensitiesAndScaleLengthsFollowMilF8785C) {
  // h = 10 ft: 0.177 + 0.000823 * 10 = 0.18523, so
  //   sigma_w = 0.1 W20 = 0.5 m/s,  sigma_u = sigma_v = 0.5 / 0.18523^0.4 = 0.98149 m/s,
  //   L_w = h = 3.048 m,             L_u = L_v = 10 ft / 0.18523^1.2 = 75.639 ft = 23.055 m.
  const DrydenWind wind(WindParams{}, 0.001);
  EXPECT_NEAR(wind.sigma_mps().z(), 0.5, 1e-12);
  EXPECT_NEAR(wind.sigma_mps().x(), 0.98149, 1e-5);
  EXPECT_EQ(wind.sigma_mps().x(), wind.sigma_mps().y());
  EXPECT_NEAR(wind.scale_length_m().z(), 3.048, 1e-12);
  EXPECT_NEAR(wind.scale_length_m().x(), 23.055, 1e-3);
  EXPECT_EQ(wind.airspeed_mps(), 5.0);
}

TEST(DrydenWind, WithoutTurbulenceItIsTheMeanAlongItsDirection) {
  WindParams p;
  p.turbulence = false;
  p.direction_rad = std::numbers::pi / 6;  // toward 30 degrees from X_W to Y_W
  DrydenWind wind(p, 0.001);
  for (int i = 0; i < 100; ++i) wind.Step();
  EXPECT_TRUE(wind.velocity_W().isApprox(Eigen::Vector3d(5.0 * std::sqrt(3.0) / 2, 2.5, 0.0),
                                         1e-15));
}

// Statistics over 10^6 samples 10 ms apart (10^4 s: 430 correlation times of u, 16000 of w),
// on the filters' own 100 Hz knots.
struct Samples {
  std::vector<Eigen::Vector3d> gust;  // u, v, w in the mean-wind axes (mean along X_W here)
  double dt_s = 0.01;
};

Samples Record(const WindParams& p, int n) {
  Samples s;
  DrydenWind wind(p, s.dt_s);
  s.gust.reserve(n);
  for (int i = 0; i < n; ++i) s.gust.push_back(wind.Step() - wind.mean_W());
  return s;
}

double Correlation(const Samples& s, int axis, int lag) {
  double c0 = 0.0;
  double c = 0.0;
  const int n = static_cast<int>(s.gust.size()) - lag;
  for (int i = 0; i < n; ++i) {
    c0 += s.gust[i][axis] * s.gust[i][axis];
    c += s.gust[i][axis] * s.gust[i + lag][axis];
  }
  return c / c0;
}

TEST(DrydenWind, TurbulenceHasTheModelsVarianceAndCorrelation) {
  const WindParams p;  // mean 5 m/s along X_W
  const Samples s = Record(p, 1000000);
  const DrydenWind model(p, s.dt_s);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d square = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& g : s.gust) {
    mean += g;
    square += g.cwiseAbs2();
  }
  mean /= s.gust.size();
  const Eigen::Vector3d sigma = (square / s.gust.size() - mean.cwiseAbs2()).cwiseSqrt();
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(sigma[axis] / model.sigma_mps()[axis], 1.0, 0.08) << "axis " << axis;
    EXPECT_NEAR(mean[axis], 0.0, 0.15 * model.sigma_mps()[axis]) << "axis " << axis;
  }
  // Autocorrelation one time constant T = L / V apart: exp(-1) = 0.368 for the first-order u;
  // (1 - 1/2) exp(-1) = 0.184 for the Dryden v and w, R(tau) = s^2 (1 - tau/2T) exp(-tau/T).
  const int lag_u = static_cast<int>(std::lround(model.scale_length_m().x() / 5.0 / s.dt_s));
  const int lag_w = static_cast<int>(std::lround(model.scale_length_m().z() / 5.0 / s.dt_s));
  EXPECT_NEAR(Correlation(s, 0, lag_u), std::exp(-1.0), 0.06);
  EXPECT_NEAR(Correlation(s, 1, lag_u), 0.5 * std::exp(-1.0), 0.06);
  EXPECT_NEAR(Correlation(s, 2, lag_w), 0.5 * std::exp(-1.0), 0.03);
}

TEST(DrydenWind, IsInterpolatedBetweenItsKnots) {
  // Stepped at 1 ms, the 100 Hz wind moves in ten equal increments from knot to knot.
  DrydenWind wind(WindParams{}, 0.001);
  const Eigen::Vector3d knot0 = wind.velocity_W();
  Eigen::Vector3d previous = knot0;
  Eigen::Vector3d first_increment = Eigen::Vector3d::Zero();
  for (int i = 1; i <= 10; ++i) {
    const Eigen::Vector3d now = wind.Step();
    if (i == 1) first_increment = now - previous;
    if (i < 10) {
      EXPECT_TRUE((now - previous).isApprox(first_increment, 1e-9)) << i;
    }
    previous = now;
  }
  EXPECT_GT(first_increment.norm(), 0.0);
  EXPECT_TRUE((previous - knot0).isApprox(10.0 * first_increment, 1e-9));
}

TEST(DrydenWind, IsSeededAndReproducible) {
  WindParams p;
  DrydenWind a(p, 0.001);
  DrydenWind b(p, 0.001);
  p.seed = 99;
  DrydenWind c(p, 0.001);
  for (int i = 0; i < 1000; ++i) {
    a.Step();
    b.Step();
    c.Step();
  }
  EXPECT_EQ(a.velocity_W(), b.velocity_W());
  EXPECT_NE(a.velocity_W(), c.velocity_W());
  const Eigen::Vector3d after_1000 = a.velocity_W();
  a.Reset();
  for (int i = 0; i < 1000; ++i) a.Step();
  EXPECT_EQ(a.velocity_W(), after_1000);
}

TEST(WindParams, OutOfRangeValuesAreNamed) {
  WindParams p;
  p.altitude_m = 1.0;  // below the model's 10 ft
  EXPECT_NE(p.Validate().find("altitude_m = 1"), std::string::npos);
  EXPECT_THROW(DrydenWind(p, 0.001), std::invalid_argument);
  EXPECT_THROW(DrydenWind(WindParams{}, 0.0), std::invalid_argument);
}

TEST(LandingGust, IsTheOneMinusCosineShapeAfterTheLandingStartsPlusItsDelay) {
  // 4 m/s peak over 2 s, 1 s after the landing starts at t = 10 s, toward +Y_W (90 degrees).
  LandingGust gust({4.0, 2.0, 1.0, std::numbers::pi / 2});
  EXPECT_FALSE(gust.VelocityAt(11.5).has_value());  // not armed: the landing has not started
  gust.Arm(10.0);
  gust.Arm(20.0);  // a later call keeps the first start
  EXPECT_FALSE(gust.VelocityAt(10.99).has_value());
  // Half-way (t0 + T/2 = 12 s): the peak, along +Y_W; a quarter in: A/2 (1 - cos(pi/2)) = 2.
  const auto peak = gust.VelocityAt(12.0);
  ASSERT_TRUE(peak.has_value());
  EXPECT_NEAR(peak->y(), 4.0, 1e-12);
  EXPECT_NEAR(peak->x(), 0.0, 1e-12);
  EXPECT_EQ(peak->z(), 0.0);
  EXPECT_NEAR(gust.VelocityAt(11.5)->norm(), 2.0, 1e-12);
  EXPECT_NEAR(gust.VelocityAt(11.0)->norm(), 0.0, 1e-12);
  EXPECT_FALSE(gust.VelocityAt(13.01).has_value());
  // Peak 0 is no gust at all.
  LandingGust calm({0.0, 2.0, 0.0, 0.0});
  calm.Arm(0.0);
  EXPECT_FALSE(calm.VelocityAt(1.0).has_value());
}

TEST(LandingGust, OutOfRangeValuesAreNamedUnderTheWindsKey) {
  WindParams p;
  p.landing_gust.duration_s = 0.0;
  EXPECT_NE(p.Validate().find("landing_gust.duration_s = 0"), std::string::npos) << p.Validate();
  p.landing_gust = {};
  p.landing_gust.peak_speed_mps = -1.0;
  EXPECT_NE(p.Validate().find("landing_gust.peak_speed_mps = -1"), std::string::npos);
}

}  // namespace
}  // namespace cbfnav::sim
