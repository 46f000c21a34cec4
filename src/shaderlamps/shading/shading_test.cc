#include "shaderlamps/shading/shading.h"

#include <cmath>

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

TEST(ShadeVirtual, LambertUnderAPointLightIsAlbedoOverPiTimesIOverD2) {
  VirtualLight light;
  light.position = Vec3d(0, 0, 2);
  light.intensity = Vec3d(1, 2, 3);
  const Vec3d point = Vec3d::Zero(), normal = Vec3d::UnitZ();
  SurfaceMaterial material;
  material.albedo = Vec3d(0.8, 0.5, 0.2);
  const Vec3d radiance = ShadeVirtual(point, normal, Vec3d(1, 0, 1), material, {EvaluateLight(light, point, 1.0)}, Vec3d::Zero());
  const Vec3d expected = material.albedo.cwiseProduct(light.intensity) / (kPi * 4.0);
  EXPECT_LT((radiance - expected).norm(), 1e-15);
  // Oblique: cos 60 halves it; shadowed: nothing; ambient adds albedo * ambient.
  light.position = Vec3d(2 * std::sin(kPi / 3), 0, 2 * std::cos(kPi / 3));
  const Vec3d oblique = ShadeVirtual(point, normal, Vec3d(0, 0, 1), material, {EvaluateLight(light, point, 1.0)}, Vec3d::Zero());
  EXPECT_LT((oblique - 0.5 * expected).norm(), 1e-15);
  const Vec3d shadowed = ShadeVirtual(point, normal, Vec3d(0, 0, 1), material, {EvaluateLight(light, point, 0.0)}, Vec3d(0.1, 0.1, 0.1));
  EXPECT_LT((shadowed - 0.1 * material.albedo).norm(), 1e-15);
}

// KHR_lights_punctual's spot fall-off, worked by hand: inner 20 and outer 40 degrees; at an
// angle a from the axis, t = (cos a - cos 40) / (cos 20 - cos 40), the factor t^2.
TEST(SpotConeFactor, IsTheSquaredRampInCosineBetweenTheCones) {
  VirtualLight spot;
  spot.type = VirtualLight::Type::kSpot;
  spot.position = Vec3d(0, 0, 2);
  spot.direction = -Vec3d::UnitZ();
  spot.intensity = Vec3d(1, 2, 3);
  spot.inner_cone_deg = 20;
  spot.outer_cone_deg = 40;
  const SpotCone cone = SpotConeOf(spot);
  const double cos_inner = std::cos(20 * kPi / 180), cos_outer = std::cos(40 * kPi / 180);
  const auto at_angle = [](double deg) {
    return Vec3d(std::sin(deg * kPi / 180), 0, -std::cos(deg * kPi / 180));
  };
  EXPECT_DOUBLE_EQ(SpotConeFactor(cone, spot.direction, at_angle(0)), 1.0);
  EXPECT_DOUBLE_EQ(SpotConeFactor(cone, spot.direction, at_angle(19.9)), 1.0);
  EXPECT_EQ(SpotConeFactor(cone, spot.direction, at_angle(40.1)), 0.0);
  EXPECT_EQ(SpotConeFactor(cone, spot.direction, -at_angle(0)), 0.0);  // behind the spot
  for (const double deg : {22.0, 30.0, 38.0}) {
    const double t = (std::cos(deg * kPi / 180) - cos_outer) / (cos_inner - cos_outer);
    EXPECT_NEAR(SpotConeFactor(cone, spot.direction, at_angle(deg)), t * t, 1e-14) << deg;
  }
  // On the floor below: the spot's irradiance is the point light's times the factor, the
  // direction to the light the same.
  VirtualLight point = spot;
  point.type = VirtualLight::Type::kPoint;
  for (const double x : {0.0, 0.5, 1.0, 1.5, 2.0}) {
    const Vec3d on_floor(x, 0, 0);
    const LightAtPoint from_spot = EvaluateLight(spot, on_floor, 1.0), from_point = EvaluateLight(point, on_floor, 1.0);
    const double deg = std::atan2(x, 2.0) * 180 / kPi;
    EXPECT_LT((from_spot.irradiance - SpotConeFactor(cone, spot.direction, at_angle(deg)) * from_point.irradiance).norm(),
              1e-14) << x;
    EXPECT_LT((from_spot.direction_to_light - from_point.direction_to_light).norm(), 1e-15);
  }
  EXPECT_EQ(EvaluateLight(spot, Vec3d(2, 0, 0), 1.0).irradiance, Vec3d::Zero());  // 45 degrees off the axis
}

TEST(ShadeVirtual, HighlightFollowsTheShadingViewNotTheProjector) {
  VirtualLight light;
  light.type = VirtualLight::Type::kDirectional;
  light.direction = Vec3d(-1, 0, -1).normalized();  // arrives from +x, 45 degrees up
  light.intensity = Vec3d::Ones();
  SurfaceMaterial material;
  material.albedo = Vec3d::Zero();
  material.specular = Vec3d::Ones();
  material.shininess = 50;
  const Vec3d point = Vec3d::Zero(), normal = Vec3d::UnitZ();
  const auto lights = std::vector<LightAtPoint>{EvaluateLight(light, point, 1.0)};
  // The mirror direction of the light is towards -x, 45 degrees up: n.h = 1 there.
  const Vec3d mirror = ShadeVirtual(point, normal, Vec3d(-3, 0, 3), material, lights, Vec3d::Zero());
  const double expected = (50 + 8) / (8 * kPi) * std::cos(kPi / 4);
  EXPECT_NEAR(mirror.x(), expected, 1e-12);
  const Vec3d elsewhere = ShadeVirtual(point, normal, Vec3d(3, 0, 3), material, lights, Vec3d::Zero());
  EXPECT_LT(elsewhere.x(), 1e-3 * expected);
}

TEST(RequiredIntensity, InvertsLambertianReflectionOfTheProjectorsLight) {
  // Paper Eq. 4: the neutral surface (k_u) lit with the required intensity shows L.
  const Vec3d point(0.1, 0.2, 0.3), normal = Vec3d(0.2, -1, 0.1).normalized();
  const Vec3d centre(0.5, -2.0, 0.8);
  const Vec3d radiance(0.3, 0.2, 0.1);
  const double k_u = 0.8;
  const Vec3d intensity = RequiredIntensity(radiance, point, normal, centre, k_u, 0.5);
  const double d = (centre - point).norm();
  const double cos_theta = CosTheta(point, normal, centre);
  const Vec3d reflected = k_u / kPi * intensity * cos_theta / (d * d);
  EXPECT_LT((reflected - radiance).norm(), 1e-15);
  // Beyond theta_max: not lit.
  EXPECT_EQ(RequiredIntensity(radiance, point, Vec3d::UnitX(), centre, k_u, 0.5), Vec3d::Zero());
}

TEST(Response, EncodeInvertsDecodeForGammaAndLutWithBlackLevel) {
  ProjectorResponse gamma;
  gamma.gamma = 2.4;
  gamma.black_level = 0.01;
  ProjectorResponse lut = gamma;
  for (int i = 0; i <= 16; ++i) {
    const double d = i / 16.0;
    lut.lut.push_back({std::pow(d, 2.0), std::pow(d, 2.2), d});
  }
  for (const ProjectorResponse& response : {gamma, lut}) {
    for (int c = 0; c < 3; ++c) {
      for (double drive = 0; drive <= 1.0; drive += 0.05) {
        const double v = DecodeDrive(drive, c, response);
        EXPECT_NEAR(EncodeDrive(v, c, response), drive, 1e-9) << "channel " << c;
      }
      EXPECT_EQ(EncodeDrive(0.005, c, response), 0.0);  // below the black level
      EXPECT_EQ(EncodeDrive(2.0, c, response), 1.0);    // clipped
    }
  }
}

TEST(RadianceAdjustment, TheWholeChainReproducesTheTargetRadiance) {
  ProjectorResponse response;
  response.gamma = 2.2;
  response.gain = Vec3d(0.9, 1.0, 1.1);
  response.black_level = 0.0;
  response.max_intensity = 30.0;
  const Vec3d point(0, 0, 0.2), normal = Vec3d(0, -1, 0), centre(0.4, -1.8, 0.6);
  const Vec3d target(0.05, 0.04, 0.03);
  const double k_u = 0.8, s = 0.7, w = 0.6;
  const Vec3d v = LinearValue(RequiredIntensity(target, point, normal, centre, k_u, 0.5), w, s, response);
  ASSERT_LT(v.maxCoeff(), 1.0);
  Vec3d drive;
  for (int c = 0; c < 3; ++c) drive[c] = EncodeDrive(v[c], c, response);
  const double d = (centre - point).norm();
  const Vec3d perceived = k_u / kPi * IrradianceFromDrive(drive, d, CosTheta(point, normal, centre), response);
  EXPECT_LT((perceived - w * s * target).norm(), 1e-12);
}

TEST(AutomaticBrightnessScale, MapsThePercentileToOne) {
  std::vector<double> values;
  for (int i = 1; i <= 1000; ++i) values.push_back(i * 0.01);
  values.push_back(0.0);  // unlit pixels do not count
  EXPECT_NEAR(AutomaticBrightnessScale(values, 100.0), 1.0 / 10.0, 1e-12);
  EXPECT_NEAR(AutomaticBrightnessScale(values, 50.0), 1.0 / 5.0, 0.01 / 5.0);
  EXPECT_EQ(AutomaticBrightnessScale({}, 99.9), 1.0);
}

}  // namespace
}  // namespace shaderlamps
