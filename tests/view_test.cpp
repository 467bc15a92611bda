// Views: presets, azimuth/elevation, parsing, projection (features/view.h).
#include "wiresculpt/features/view.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "wiresculpt/core/error.h"

namespace ws {
namespace {

void expect_vec(const Vec3& a, const Vec3& b, double tol = 1e-12) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol)
      << "got (" << a.transpose() << "), expected (" << b.transpose() << ")";
}

TEST(View, PresetsWithYUp) {
  struct Case {
    const char* name;
    Vec3 dir, up;
  };
  const Case cases[] = {
      {"front", Vec3(0, 0, 1), Vec3(0, 1, 0)}, {"back", Vec3(0, 0, -1), Vec3(0, 1, 0)},
      {"right", Vec3(1, 0, 0), Vec3(0, 1, 0)}, {"left", Vec3(-1, 0, 0), Vec3(0, 1, 0)},
      {"top", Vec3(0, 1, 0), Vec3(0, 0, -1)},  {"bottom", Vec3(0, -1, 0), Vec3(0, 0, 1)}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const View v = make_view(parse_view(c.name), Vec3::Zero(), 1.0);
    expect_vec(v.direction, c.dir);
    expect_vec(v.up, c.up);
    expect_vec(v.right, c.up.cross(c.dir));
    EXPECT_EQ(v.name, c.name);
  }
  // front: camera on +Z looking toward -Z, +X to the right of the image.
  const View front = make_view(parse_view("front"), Vec3::Zero(), 1.0);
  expect_vec(front.right, Vec3::UnitX());
  EXPECT_GT(front.eye.z(), 0.0);
}

TEST(View, PresetsWithZUp) {
  CameraOptions cam;
  cam.up = UpAxis::kZ;
  const View front = make_view(parse_view("front"), Vec3::Zero(), 1.0, cam);
  expect_vec(front.direction, Vec3(0, -1, 0));  // camera on -Y looking toward +Y
  expect_vec(front.up, Vec3(0, 0, 1));
  expect_vec(front.right, Vec3(1, 0, 0));
  const View top = make_view(parse_view("top"), Vec3::Zero(), 1.0, cam);
  expect_vec(top.direction, Vec3(0, 0, 1));
  expect_vec(top.up, Vec3(0, 1, 0));  // the model's front (-Y) at the bottom of the image
  expect_vec(make_view(parse_view("right"), Vec3::Zero(), 1.0, cam).direction, Vec3(1, 0, 0));
  expect_vec(make_view(parse_view("back"), Vec3::Zero(), 1.0, cam).direction, Vec3(0, 1, 0));
}

TEST(View, AzimuthElevation) {
  const ViewDirection d = parse_view(" 30 , 15 ");
  EXPECT_DOUBLE_EQ(d.azimuth_deg, 30.0);
  EXPECT_DOUBLE_EQ(d.elevation_deg, 15.0);
  const double az = 30.0 * std::numbers::pi / 180.0, el = 15.0 * std::numbers::pi / 180.0;
  // y-up: F = +Z, R = +X, U = +Y.
  expect_vec(view_direction_vector(d, UpAxis::kY),
             Vec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)));
  // z-up: F = -Y, R = +X, U = +Z.
  expect_vec(view_direction_vector(d, UpAxis::kZ),
             Vec3(std::cos(el) * std::sin(az), -std::cos(el) * std::cos(az), std::sin(el)));
  // Presets are the same as their angles.
  expect_vec(view_direction_vector(parse_view("90,0"), UpAxis::kY),
             view_direction_vector(parse_view("right"), UpAxis::kY));
  const View v = make_view(parse_view("-45,60"), Vec3(1, 2, 3), 2.0);
  EXPECT_NEAR(v.up.dot(v.direction), 0.0, 1e-12);
  EXPECT_NEAR(v.right.dot(v.direction), 0.0, 1e-12);
  EXPECT_NEAR(v.up.norm(), 1.0, 1e-12);
  EXPECT_GT(v.up.y(), 0.0);  // the image's up leans toward the model's up
}

TEST(View, ParsingRefusesUnknownViews) {
  for (const char* bad : {"sideways", "", "30", "30,", "a,b", "30,100", "0,-91", "1e400,0"}) {
    SCOPED_TRACE(bad);
    try {
      parse_view(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const OptionError& e) {
      EXPECT_NE(std::string(e.what()).find("view"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(parse_view("Front"));
  EXPECT_NO_THROW(parse_view("-30.5,-90"));
  EXPECT_EQ(parse_up_axis("Z"), UpAxis::kZ);
  EXPECT_EQ(parse_up_axis("y"), UpAxis::kY);
  EXPECT_THROW(parse_up_axis("x"), OptionError);
  CameraOptions cam;
  cam.fov = 0.0;
  EXPECT_THROW(make_view(parse_view("front"), Vec3::Zero(), 1.0, cam), OptionError);
  cam.fov = std::numbers::pi;
  EXPECT_THROW(make_view(parse_view("front"), Vec3::Zero(), 1.0, cam), OptionError);
}

TEST(View, AutoIsADirectionStillToBeChosen) {
  for (const char* text : {"auto", " Auto "}) {
    const ViewDirection d = parse_view(text);
    EXPECT_TRUE(d.automatic) << text;
    EXPECT_EQ(d.name, "auto");
    EXPECT_EQ(d.azimuth_deg, 0.0);  // the angles of front until chosen
    EXPECT_EQ(d.elevation_deg, 0.0);
  }
  EXPECT_FALSE(parse_view("front").automatic);
  EXPECT_FALSE(parse_view("30,15").automatic);
  // A view keeps the direction it was made from, so a chosen view can be named again.
  const View v = make_view(parse_view("-135,35.26"), Vec3::Zero(), 1.0);
  EXPECT_EQ(v.angles.name, "-135,35.26");
  EXPECT_EQ(v.angles.azimuth_deg, -135.0);
  EXPECT_EQ(v.angles.elevation_deg, 35.26);
}

TEST(View, BoundingSphereFillsTheImage) {
  // Points on a sphere about c: the largest image radius is 1 (perspective: the tangent cone's
  // half angle is fov / 2; orthographic: the image spans the radius).
  const Vec3 c(0.5, -1.0, 2.0);
  const double r = 3.0;
  Eigen::MatrixX3d V(2000, 3);
  for (int i = 0; i < V.rows(); ++i) {  // a Fibonacci sphere
    const double z = 1.0 - 2.0 * (i + 0.5) / V.rows(), phi = 2.39996322972865332 * i;
    const double s = std::sqrt(1.0 - z * z);
    V.row(i) = (c + r * Vec3(s * std::cos(phi), s * std::sin(phi), z)).transpose();
  }
  for (bool ortho : {false, true}) {
    SCOPED_TRACE(ortho ? "orthographic" : "perspective");
    CameraOptions cam;
    cam.orthographic = ortho;
    const View v = make_view(parse_view("20,10"), c, r, cam);
    EXPECT_NEAR(v.distance, r / std::sin(0.35), 1e-12);
    double max_radius = 0.0;
    for (int i = 0; i < V.rows(); ++i) {
      const Vec2 q = project(v, V.row(i).transpose());
      max_radius = std::max(max_radius, q.norm());
      EXPECT_GT(view_depth(v, V.row(i).transpose()), 0.0);
    }
    EXPECT_LE(max_radius, 1.0 + 1e-9);
    EXPECT_GT(max_radius, 0.99);
    EXPECT_NEAR(project(v, c).norm(), 0.0, 1e-12);
    // Image axes: right is +x, up is +y.
    EXPECT_GT(project(v, c + 0.1 * v.right).x(), 0.0);
    EXPECT_GT(project(v, c + 0.1 * v.up).y(), 0.0);
    // Depth grows away from the camera.
    EXPECT_LT(view_depth(v, c + v.direction), view_depth(v, c - v.direction));
  }
  // The model's own fit: centre of the bounding box, farthest vertex.
  const View fit = make_view(parse_view("front"), V);
  EXPECT_NEAR((fit.target - c).norm(), 0.0, 0.05);
  EXPECT_NEAR(fit.radius, r, 0.05);
}

TEST(View, ToCamera) {
  const View persp = make_view(parse_view("front"), Vec3::Zero(), 1.0);
  const Vec3 p(0.3, -0.2, 0.1);
  expect_vec(to_camera(persp, p), (persp.eye - p).normalized());
  CameraOptions cam;
  cam.orthographic = true;
  const View ortho = make_view(parse_view("left"), Vec3::Zero(), 1.0, cam);
  expect_vec(to_camera(ortho, p), Vec3(-1, 0, 0));
  expect_vec(to_camera(ortho, Vec3(5, 5, 5)), Vec3(-1, 0, 0));
}

}  // namespace
}  // namespace ws
