#include "groundstar/worlds/primitives.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <utility>

#include "support/mesh_checks.hpp"

namespace groundstar::worlds {
namespace {

using ::groundstar::testing::closed_and_consistent;
using ::groundstar::testing::signed_volume;

double min_area(const TriangleMesh& m) {
  double a = INFINITY;
  for (const auto& t : m.triangles) {
    const Vec3 e1 = m.vertices[t[1]] - m.vertices[t[0]];
    const Vec3 e2 = m.vertices[t[2]] - m.vertices[t[0]];
    a = std::min(a, 0.5 * e1.cross(e2).norm());
  }
  return a;
}

void expect_bounds(const TriangleMesh& m, const Vec3& lo, const Vec3& hi) {
  const Aabb b = m.bounds();
  EXPECT_LT((b.min - lo).norm(), 1e-9) << "min " << b.min.transpose();
  EXPECT_LT((b.max - hi).norm(), 1e-9) << "max " << b.max.transpose();
}

void expect_sound(const TriangleMesh& m, double volume) {
  EXPECT_TRUE(closed_and_consistent(m));
  EXPECT_NEAR(signed_volume(m), volume, 1e-9 * std::max(1.0, volume));
  EXPECT_GT(min_area(m), 0.0);
}

TEST(MakeBox, ClosedOutwardBoxAroundItsCentre) {
  const TriangleMesh m = make_box({Vec3(5, 6, 0.5), Vec3(2, 3, 1), 0.0});
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u);
  expect_sound(m, 6.0);
  expect_bounds(m, Vec3(4, 4.5, 0), Vec3(6, 7.5, 1));
}

TEST(MakeBox, YawTurnsAboutTheCentre) {
  const TriangleMesh q = make_box({Vec3(5, 6, 0.5), Vec3(2, 3, 1), 90.0});
  expect_sound(q, 6.0);
  expect_bounds(q, Vec3(3.5, 5, 0), Vec3(6.5, 7, 1));  // x and y extents swapped

  const TriangleMesh d = make_box({Vec3(0, 0, 0), Vec3(2, 2, 2), 45.0});
  expect_sound(d, 8.0);
  const double r = std::sqrt(2.0);
  expect_bounds(d, Vec3(-r, -r, -1), Vec3(r, r, 1));
}

TEST(MakeRamp, WedgeRisingAlongX) {
  const TriangleMesh m = make_ramp({Vec3(1, 2, 0), 3.0, 2.0, 0.5, 0.0});
  EXPECT_EQ(m.triangles.size(), 8u);
  expect_sound(m, 3.0 * 2.0 * 0.5 / 2.0);
  expect_bounds(m, Vec3(1, 1, 0), Vec3(4, 3, 0.5));
  // The low edge sits on the ground at the origin; the top is only at the far edge.
  for (const Vec3& v : m.vertices) {
    if (v.z() > 0.0) {
      EXPECT_DOUBLE_EQ(v.x(), 4.0);
    }
  }
}

TEST(MakeRamp, YawNinetyRisesAlongY) {
  const TriangleMesh m = make_ramp({Vec3(0, 0, 0), 3.0, 2.0, 0.5, 90.0});
  expect_sound(m, 1.5);
  expect_bounds(m, Vec3(-1, 0, 0), Vec3(1, 3, 0.5));
  for (const Vec3& v : m.vertices) {
    if (v.z() > 0.0) {
      EXPECT_NEAR(v.y(), 3.0, 1e-12);
    }
  }
}

TEST(MakeStairs, OneClosedSolidOfSteps) {
  const StairsSpec s{Vec3(0, 0, 0), 4, 0.15, 0.3, 1.2, 0.0};
  const TriangleMesh m = make_stairs(s);
  // Step i is a column from the ground to (i+1) h: volume w d h n(n+1)/2.
  expect_sound(m, 1.2 * 0.3 * 0.15 * 4 * 5 / 2.0);
  expect_bounds(m, Vec3(0, -0.6, 0), Vec3(1.2, 0.6, 0.6));
}

TEST(MakeStairs, TreadHeights) {
  const StairsSpec s{Vec3(10, 0, 1), 3, 0.2, 0.5, 1.0, 0.0};
  const TriangleMesh m = make_stairs(s);
  // Each tread's front corner is on the mesh at its height, and nothing is higher there.
  for (int i = 0; i < 3; ++i) {
    const double x = 10 + 0.5 * i;
    const double top = 1 + 0.2 * (i + 1);
    bool found = false;
    for (const Vec3& v : m.vertices) {
      if (std::abs(v.x() - x) < 1e-12 && std::abs(v.z() - top) < 1e-12) found = true;
      if (v.x() > x - 1e-12 && v.x() < x + 0.5 - 1e-12) {
        EXPECT_LE(v.z(), top + 1e-12);
      }
    }
    EXPECT_TRUE(found) << "no tread corner for step " << i;
  }
}

TEST(MakeStairs, SingleStepIsABox) {
  const TriangleMesh m = make_stairs({Vec3(0, 0, 0), 1, 0.4, 0.5, 2.0, 0.0});
  expect_sound(m, 0.4 * 0.5 * 2.0);
  expect_bounds(m, Vec3(0, -1, 0), Vec3(0.5, 1, 0.4));
}

TEST(MakeStairs, YawAboutTheOrigin) {
  const TriangleMesh m = make_stairs({Vec3(1, 1, 0), 5, 0.1, 0.25, 1.0, 180.0});
  expect_sound(m, 1.0 * 0.25 * 0.1 * 15);
  expect_bounds(m, Vec3(1 - 1.25, 0.5, 0), Vec3(1, 1.5, 0.5));
}

TEST(MakeStairs, ManyStepsStayClosed) {
  const TriangleMesh m = make_stairs({Vec3(0, 0, 0), 40, 0.17, 0.28, 1.5, 30.0});
  expect_sound(m, 1.5 * 0.28 * 0.17 * 40 * 41 / 2.0);
}

}  // namespace
}  // namespace groundstar::worlds
