#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "render/camera_view.hpp"
#include "render/footage.hpp"

namespace millfire::render::testing {
namespace {

constexpr double kVialRadius = 0.019, kVialHalfLength = 0.029, kStroke = 0.025;

std::vector<CameraSpec> parse(const char* toml_text) {
  const toml::table config = toml::parse(toml_text);
  return parse_cameras(config["camera"].as_array(), kVialRadius, kVialHalfLength, kStroke);
}

std::string parse_error(const char* toml_text) {
  try {
    parse(toml_text);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(CameraParsing, NoCamerasGiveTopAndLateral) {
  const auto cameras = parse_cameras(nullptr, kVialRadius, kVialHalfLength, kStroke);
  ASSERT_EQ(cameras.size(), 2u);
  EXPECT_EQ(cameras[0].name, "top");
  EXPECT_EQ(cameras[0].preset, CameraPreset::top);
  EXPECT_EQ(cameras[1].name, "lateral");
  EXPECT_EQ(cameras[1].preset, CameraPreset::lateral);
  EXPECT_EQ(cameras[0].fps, 1000);
  EXPECT_DOUBLE_EQ(cameras[0].exposure_s, 1e-3);
  EXPECT_FALSE(cameras[0].colour);
  EXPECT_EQ(cameras[0].stroke_amplitude_m, kStroke);
}

TEST(CameraParsing, ExplicitCameraKeepsEveryKey) {
  const auto cameras = parse(R"(
    [[camera]]
    name = "close_up"
    frame = "vial"
    position_m = [0.0, 0.0, 0.1]
    target_m = [0.01, 0, 0]
    up = [0, 1, 0]
    fov_deg = 20
    width_px = 320
    height_px = 240
    fps = 8000
    gain = 2.5
    ambient = 0
    colour = true
    motion_blur_subframes = 4
  )");
  ASSERT_EQ(cameras.size(), 1u);
  const CameraSpec& c = cameras[0];
  EXPECT_EQ(c.name, "close_up");
  EXPECT_EQ(c.frame, CameraFrame::vial);
  EXPECT_EQ(c.position_m, Eigen::Vector3d(0, 0, 0.1));
  EXPECT_EQ(c.target_m, Eigen::Vector3d(0.01, 0, 0));
  EXPECT_EQ(c.fov_deg, 20);
  EXPECT_EQ(c.width_px, 320);
  EXPECT_EQ(c.height_px, 240);
  EXPECT_EQ(c.fps, 8000);
  EXPECT_DOUBLE_EQ(c.exposure_s, 1.0 / 8000);
  EXPECT_EQ(c.gain, 2.5);
  EXPECT_EQ(c.ambient, 0);
  EXPECT_TRUE(c.colour);
  EXPECT_EQ(c.motion_blur_subframes, 4);
}

TEST(CameraParsing, UnknownKeyIsNamedWithTheAllowedOnes) {
  const std::string message = parse_error(R"(
    [[camera]]
    preset = "top"
    [[camera]]
    preset = "lateral"
    fov = 30
  )");
  EXPECT_NE(message.find("camera[1].fov: unknown key"), std::string::npos) << message;
  EXPECT_NE(message.find("fov_deg"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(CameraParsing, BadValuesAreNamed) {
  EXPECT_NE(parse_error("[[camera]]\npreset = \"top\"\nfov_deg = -3").find("camera[0].fov_deg"), std::string::npos);
  EXPECT_NE(parse_error("[[camera]]\npreset = \"top\"\nwidth_px = 0").find("camera[0].width_px"), std::string::npos);
  EXPECT_NE(parse_error("[[camera]]\npreset = \"top\"\nfps = 0").find("camera[0].fps"), std::string::npos);
  EXPECT_NE(parse_error("[[camera]]\npreset = \"top\"\nexposure_s = 0.01").find("camera[0].exposure_s"),
            std::string::npos);
  EXPECT_NE(parse_error("[[camera]]\npreset = \"side\"").find("camera[0].preset"), std::string::npos);
  EXPECT_NE(parse_error("[[camera]]\nposition_m = [0, 0, 1]").find("camera[0].target_m"), std::string::npos);
  EXPECT_NE(parse_error("[[camera]]\npreset = \"top\"\nposition_m = [0, 0, 1]").find("camera[0].position_m"),
            std::string::npos);
  EXPECT_NE(parse_error("[[camera]]\npreset = \"top\"\ncolour = 1").find("camera[0].colour"), std::string::npos);
  EXPECT_NE(parse_error("[[camera]]\npreset = \"top\"\nname = \"a/b\"").find("camera[0].name"), std::string::npos);
  EXPECT_NE(parse_error("[[camera]]\npreset = \"top\"\n[[camera]]\npreset = \"top\"").find("camera[1].name"),
            std::string::npos);
}

// The vial's eight box corners at `pose`, in normalised device coordinates of `camera`.
std::vector<Eigen::Vector2d> vial_corners_on_screen(const CameraSpec& camera, const Eigen::Isometry3d& pose) {
  SceneSnapshot scene;
  scene.vial_radius_m = kVialRadius;
  scene.vial_half_length_m = kVialHalfLength;
  scene.vial_pose = pose;
  const CameraView view = camera_view(camera, scene);
  std::vector<Eigen::Vector2d> corners;
  for (double x : {-kVialHalfLength, kVialHalfLength})
    for (double y : {-kVialRadius, kVialRadius})
      for (double z : {-kVialRadius, kVialRadius}) {
        const Eigen::Vector4f clip =
            view.clip_from_camera * view.camera_from_vial * Eigen::Vector4f(float(x), float(y), float(z), 1);
        corners.emplace_back(clip.x() / clip.w(), clip.y() / clip.w());
      }
  return corners;
}

// A preset must keep the vial in frame over its whole stroke, for both the
// harmonic motion (axis along lab x at the origin) and the SPEX rest pose
// (centre at lab (0.1, 0, 0), axis along lab y).
void expect_stroke_in_frame(CameraPreset preset, const Eigen::Isometry3d& rest_pose) {
  CameraSpec camera;
  camera.name = "preset";
  camera.preset = preset;
  camera.vial_radius_m = kVialRadius;
  camera.vial_half_length_m = kVialHalfLength;
  camera.stroke_amplitude_m = kStroke;
  const CameraSpec resolved = resolve_preset(camera, rest_pose);
  ASSERT_EQ(resolved.preset, CameraPreset::none);
  double widest = 0;
  for (double shift : {-kStroke, kStroke})  // along the vial axis
    for (const Eigen::Vector2d& ndc : vial_corners_on_screen(resolved, rest_pose * Eigen::Translation3d(shift, 0, 0))) {
      EXPECT_LT(std::abs(ndc.x()), 1.0) << "shift " << shift;
      EXPECT_LT(std::abs(ndc.y()), 1.0) << "shift " << shift;
      widest = std::max(widest, std::abs(ndc.x()));
    }
  EXPECT_GT(widest, 0.7) << "the stroke should fill most of the frame's width";
}

TEST(CameraPresets, FrameTheWholeStroke) {
  Eigen::Isometry3d spex = Eigen::Isometry3d::Identity();
  spex.translate(Eigen::Vector3d(0.10, 0, 0));
  spex.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  for (CameraPreset preset : {CameraPreset::top, CameraPreset::lateral}) {
    expect_stroke_in_frame(preset, Eigen::Isometry3d::Identity());
    expect_stroke_in_frame(preset, spex);
  }
}

// Over a cycle on an arc (a SPEX-like yaw of +-0.3 rad about a fulcrum 0.1 m away, the
// vial's centre swinging from x = 0.05 to 0.15 with its axis tangent), the presets frame the
// swept box centred: the vial's ends at the two extremes of the swing lie symmetric about
// the image centre, inside the frame, and fill most of it.
TEST(CameraPresets, FrameTheBoxTheVialSweepsOverACycle) {
  std::vector<Eigen::Isometry3d> cycle;
  for (int k = 0; k < 64; ++k) {
    const double psi = 0.3 * std::sin(2 * M_PI * k / 64);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translate(Eigen::Vector3d(0.10 + 0.1 * std::sin(psi), 0.1 * (1 - std::cos(psi)), 0.002));
    pose.rotate(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()));
    cycle.push_back(pose);
  }
  for (CameraPreset preset : {CameraPreset::top, CameraPreset::lateral}) {
    CameraSpec camera;
    camera.name = "preset";
    camera.preset = preset;
    camera.vial_radius_m = kVialRadius;
    camera.vial_half_length_m = kVialHalfLength;
    const CameraSpec resolved = resolve_preset(camera, cycle);
    ASSERT_EQ(resolved.preset, CameraPreset::none);
    double lowest = 1, highest = -1;
    for (const auto& pose : cycle)
      for (const Eigen::Vector2d& ndc : vial_corners_on_screen(resolved, pose)) {
        EXPECT_LT(std::abs(ndc.y()), 1.0) << "preset " << static_cast<int>(preset);
        lowest = std::min(lowest, ndc.x());
        highest = std::max(highest, ndc.x());
      }
    EXPECT_GT(lowest, -1.0);
    EXPECT_LT(highest, 1.0);
    EXPECT_NEAR(lowest + highest, 0.0, 0.1) << "centred (preset " << static_cast<int>(preset) << ")";
    EXPECT_GT(highest - lowest, 1.4) << "fills most of the frame's width";
  }
}

TEST(CameraPresets, TopLooksDownAndLateralLooksAcross) {
  CameraSpec camera;
  camera.name = "preset";
  camera.vial_radius_m = kVialRadius;
  camera.vial_half_length_m = kVialHalfLength;
  camera.stroke_amplitude_m = kStroke;
  Eigen::Isometry3d spex = Eigen::Isometry3d::Identity();
  spex.translate(Eigen::Vector3d(0.10, 0, 0));
  spex.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  camera.preset = CameraPreset::top;
  const CameraSpec top = resolve_preset(camera, spex);
  EXPECT_NEAR(top.position_m.x(), 0.10, 1e-12);
  EXPECT_GT(top.position_m.z(), 0.05);
  camera.preset = CameraPreset::lateral;
  const CameraSpec lateral = resolve_preset(camera, spex);
  EXPECT_NEAR(lateral.position_m.z(), 0, 1e-12);
  EXPECT_NEAR(lateral.position_m.y(), 0, 1e-12) << "perpendicular to the axis (lab y)";
  EXPECT_GT(std::abs(lateral.position_m.x() - 0.10), 0.05);
}

}  // namespace
}  // namespace millfire::render::testing
