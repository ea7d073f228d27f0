// Headless pictures of the Cornell box: the bake's PNG against a golden image, and the two
// headless backends against each other.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include <gtest/gtest.h>

#include "radiosity/mesh/element_mesh.h"
#include "radiosity/output/vertex_colors.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "radiosity/scene/scene.h"
#include "renderer/display/display_pass.h"
#include "renderer/display/gpu_mesh.h"
#include "renderer/display/snapshot.h"
#include "renderer/gl/framebuffer.h"
#include "renderer/gl/gl_context.h"
#include "tests/support/image_compare.h"
#include "tests/support/run_command.h"
#include "tests/support/scene_builder.h"

namespace fs = std::filesystem;

namespace {

const fs::path kAssets = RADIOSITY_ASSETS_DIR;
const fs::path kGolden = fs::path(RADIOSITY_TEST_DATA_DIR) / "golden";

// Tolerance: at most 0.5% of the pixels may differ by more than 8 levels (of 255) in a channel,
// and the mean difference stays under 1 level. Edges rasterised a little differently by another
// Mesa version pass; a wrong camera, colour or missing wall does not.
constexpr int kThreshold = 8;
constexpr double kMaxFractionOver = 0.005;
constexpr double kMaxMeanDifference = 1.0;

void expect_matches(const rad::Image& actual, const rad::Image& expected) {
  const auto difference = rad::test::compare_images(actual, expected, kThreshold);
  ASSERT_TRUE(difference.same_size);
  EXPECT_LE(difference.fraction_over, kMaxFractionOver);
  EXPECT_LE(difference.mean_abs, kMaxMeanDifference);
}

TEST(Snapshot, ConvergedCornellBoxMatchesGolden) {
  // A coarse mesh and a small hemicube keep the bake to a second or two; the golden image was
  // made by this command and checked by eye.
  const fs::path out = rad::test::scratch_directory("snapshot-test") / "cornell.png";
  const auto result = rad::test::run_command(
      std::string(RADIOSITY_BAKE_EXECUTABLE) + " " + (kAssets / "cornell_box.gltf").string() +
      " --out-png " + out.string() + " --max-edge 100 --hemicube 64 --width 160 --quiet");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const rad::Image actual = rad::read_png(out);
  expect_matches(actual, rad::read_png(kGolden / "cornell_converged_160.png"));

  // Whatever the golden says, the picture is the Cornell box from Cornell's camera: the red
  // wall on the left, the green one on the right, the light at the top centre, and the blocks'
  // sides facing away from the light darker than the floor.
  auto pixel = [&](int x, int y, int c) { return actual.rgba[4 * (y * actual.width + x) + c]; };
  EXPECT_GT(pixel(8, 80, 0), 2 * pixel(8, 80, 1)) << "left wall is red";
  EXPECT_GT(pixel(151, 80, 1), pixel(151, 80, 0) + 20) << "right wall is green";
  EXPECT_EQ(pixel(80, 22, 1), 255) << "light at the top centre";
  EXPECT_LT(pixel(110, 110, 1), pixel(80, 150, 1) / 2) << "the short block's front is in shade";
}

rad::Image render_cornell(rad::gl::HeadlessBackend backend) {
  const rad::Scene scene = rad::load_gltf(kAssets / "cornell_box.gltf");
  const rad::ElementMesh mesh = rad::mesh_scene(scene);
  const auto context = rad::gl::create_headless_context(backend);
  rad::gl::GpuMesh gpu_mesh(mesh, scene.bounds().center());
  gpu_mesh.set_colors(rad::element_to_vertex_colors(mesh, rad::emission_plus_reflectance(mesh)));
  rad::gl::DisplayPass display;
  rad::gl::DisplaySettings settings;
  settings.headlight = 0.6f;
  return rad::gl::render_snapshot(display, gpu_mesh, rad::initial_view(scene, 1.0), settings, 96,
                                  96);
}

TEST(Snapshot, OsmesaAndEglAgree) {
  const rad::Image osmesa = render_cornell(rad::gl::HeadlessBackend::OSMesa);
  rad::Image egl;
  try {
    egl = render_cornell(rad::gl::HeadlessBackend::Egl);
  } catch (const rad::gl::GlError& error) {
    GTEST_SKIP() << "no EGL here: " << error.what();
  }
  expect_matches(egl, osmesa);
  EXPECT_GT(rad::test::mean_channel(osmesa, 0), 40.0) << "not black";
}

// A 32 x 32 picture of `mesh` from `position`, looking along z towards the plane z = 0.
rad::Image snapshot_along_z(const rad::gl::GpuMesh& mesh, glm::dvec3 position) {
  rad::View view;
  view.position = position;
  view.forward = glm::dvec3(0.0, 0.0, position.z > 0.0 ? -1.0 : 1.0);
  view.znear = 0.1;
  view.zfar = 20.0;
  return rad::gl::render_snapshot(rad::gl::DisplayPass(), mesh, view, {}, 32, 32);
}

// The picture's centre pixel, RGB.
glm::ivec3 centre_pixel(const rad::Image& image) {
  const std::uint8_t* centre = &image.rgba[4 * (image.height / 2 * image.width + image.width / 2)];
  return glm::ivec3(centre[0], centre[1], centre[2]);
}

// A box seen from outside, its walls facing inwards: red nearest the eye (+z), green at the far
// end (-z). One-sided, the near wall shows its back and is culled, so the far wall shows through;
// doubleSided, the near wall hides it.
// With `near_colour`, the near wall is glass of that colour and transmission 1 instead.
rad::Image box_from_outside(bool double_sided,
                            std::optional<glm::dvec3> near_colour = std::nullopt) {
  rad::Scene scene;
  const auto white = rad::test::add_material(scene, "white", glm::dvec3(0.8));
  const auto green = rad::test::add_material(scene, "green", glm::dvec3(0.1, 0.8, 0.1));
  const auto red =
      rad::test::add_material(scene, "red", near_colour.value_or(glm::dvec3(0.8, 0.1, 0.1)));
  for (rad::Material& material : scene.materials) material.double_sided = double_sided;
  if (near_colour) scene.materials[red].transmission = 1.0;
  rad::test::add_box_inside(scene, glm::dvec3(-1.0), glm::dvec3(1.0),
                            {white, white, white, white, green, red});
  const rad::ElementMesh mesh = rad::mesh_scene(scene);
  std::vector<glm::dvec3> shown(mesh.element_count());
  for (std::size_t e = 0; e < shown.size(); ++e) {
    shown[e] = mesh.reflectance[e];
  }
  const auto context = rad::gl::create_headless_context(rad::gl::HeadlessBackend::OSMesa);
  rad::gl::GpuMesh gpu_mesh(mesh, glm::dvec3(0.0), scene.materials);
  gpu_mesh.set_colors(rad::element_to_vertex_colors(mesh, shown));
  return snapshot_along_z(gpu_mesh, glm::dvec3(0.0, 0.0, 5.0));
}

// Two tinted panes (transmittance 0.5), red at z = 0.5 and green at z = -0.5, the red one first
// in the mesh: drawn back to front, the nearer pane's own light comes out whole and the farther
// one's at half, from either side, after the eye has moved (the panes sorted again).
TEST(Snapshot, OverlappingPanesBlendBackToFrontFromEitherSide) {
  rad::Scene scene;
  const auto near_glass = rad::test::add_material(scene, "red glass", glm::dvec3(1.0));
  const auto far_glass = rad::test::add_material(scene, "green glass", glm::dvec3(1.0));
  for (rad::Material& material : scene.materials) {
    material.double_sided = true;
    material.transmission = 0.5;
  }
  rad::test::add_square_z(scene, 0.5, true, near_glass, 1.0);
  rad::test::add_square_z(scene, -0.5, true, far_glass, 1.0);
  const rad::ElementMesh mesh = rad::mesh_scene(scene);
  ASSERT_FALSE(mesh.transmittance.empty());
  std::vector<glm::dvec3> shown(mesh.side_count());
  for (std::size_t s = 0; s < shown.size(); ++s) {
    const bool red = mesh.element_material[mesh.side_element(s)] == near_glass;
    shown[s] = red ? glm::dvec3(0.5, 0.0, 0.0) : glm::dvec3(0.0, 0.5, 0.0);
  }
  const auto context = rad::gl::create_headless_context(rad::gl::HeadlessBackend::OSMesa);
  rad::gl::GpuMesh gpu_mesh(mesh, glm::dvec3(0.0), scene.materials);
  gpu_mesh.set_colors(rad::element_to_vertex_colors(mesh, shown));
  // Over the squares' centres; the same GpuMesh from both sides, so its panes sort again.
  const glm::ivec3 front = centre_pixel(snapshot_along_z(gpu_mesh, {0.5, 0.5, 5.0}));  // red nearer
  EXPECT_NEAR(front.g, front.r / 2.0, 1.5) << front.r << " " << front.g;
  const glm::ivec3 back = centre_pixel(snapshot_along_z(gpu_mesh, {0.5, 0.5, -5.0}));
  EXPECT_NEAR(back.r, back.g / 2.0, 1.5) << back.r << " " << back.g;
  EXPECT_GT(front.r, 150);
  EXPECT_EQ(front.r, back.g);
}

// The viewer spreads a redraw of a large scene over frames: the opaque elements in parts, then
// the panes. The parts make exactly the picture of one draw, however they are cut.
TEST(Snapshot, ARedrawInPartsIsTheSamePictureAsOneDraw) {
  rad::Scene scene;
  const auto wall = rad::test::add_material(scene, "wall", glm::dvec3(0.8, 0.6, 0.3));
  const auto glass = rad::test::add_material(scene, "glass", glm::dvec3(0.2, 0.9, 0.9));
  scene.materials[glass].transmission = 0.6;
  scene.materials[glass].double_sided = true;
  rad::test::add_box_inside(scene, glm::dvec3(-1.0), glm::dvec3(1.0),
                            {wall, wall, wall, wall, wall, glass});
  rad::MeshingOptions meshing;
  meshing.max_edge = 0.2;
  const rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
  std::vector<glm::dvec3> shown(mesh.side_count());
  for (std::size_t s = 0; s < shown.size(); ++s) {
    shown[s] = mesh.reflectance[mesh.side_element(s)] * (0.5 + 0.5 * std::sin(0.37 * double(s)));
  }
  const auto context = rad::gl::create_headless_context(rad::gl::HeadlessBackend::OSMesa);
  rad::gl::GpuMesh gpu_mesh(mesh, glm::dvec3(0.0), scene.materials);
  gpu_mesh.set_colors(rad::element_to_vertex_colors(mesh, shown));
  ASSERT_TRUE(gpu_mesh.has_transmissive());
  ASSERT_GT(gpu_mesh.opaque_count(), 100u);
  rad::View view;
  view.position = glm::dvec3(0.3, 0.4, 4.0);
  view.forward = glm::normalize(glm::dvec3(-0.1, -0.1, -1.0));
  view.znear = 0.1;
  view.zfar = 20.0;
  const rad::gl::DisplayPass pass;
  const rad::Image whole = rad::gl::render_snapshot(pass, gpu_mesh, view, {}, 64, 64);
  for (const std::size_t part : {std::size_t{1}, std::size_t{37}, gpu_mesh.opaque_count()}) {
    rad::gl::Framebuffer target(64, 64, 4);
    target.bind();
    for (std::size_t first = 0; first < gpu_mesh.opaque_count(); first += part) {
      pass.draw_opaque_part(gpu_mesh, view, 1.0, {}, first,
                            std::min(part, gpu_mesh.opaque_count() - first));
    }
    pass.draw_transmissive_part(gpu_mesh, view, 1.0, {});
    EXPECT_EQ(target.read_rgba(), whole.rgba) << "parts of " << part;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  EXPECT_GT(rad::test::mean_channel(whole, 0), 20.0) << "not black";
}

TEST(Snapshot, OneSidedBacksAreCulledAndDoubleSidedOnesShow) {
  const glm::ivec3 one_sided = centre_pixel(box_from_outside(false));
  EXPECT_GT(one_sided.g, 2 * one_sided.r) << "the far wall, green, shows";
  const glm::ivec3 double_sided = centre_pixel(box_from_outside(true));
  EXPECT_GT(double_sided.r, 2 * double_sided.g) << "the near wall, red, hides it";
}

TEST(Snapshot, GlassShowsWhatLiesBehindItThroughItsColour) {
  // A clear near wall (transmission 1, white) reflects nothing and shows the far wall as if it
  // were not there; a tinted one passes its colour of it (in displayed values).
  const glm::ivec3 open = centre_pixel(box_from_outside(false));
  const glm::ivec3 clear = centre_pixel(box_from_outside(true, glm::dvec3(1.0)));
  const glm::ivec3 tinted = centre_pixel(box_from_outside(true, glm::dvec3(0.5, 0.5, 0.0)));
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(clear[c], open[c]) << "channel " << c;
    EXPECT_NEAR(tinted[c], (c == 2 ? 0.0 : 0.5) * open[c], 1.0) << "channel " << c;
  }
}

// A doubleSided box seen from outside with its sides' own colours (vertex_colors.h): the fronts
// (inside) red, the backs (outside) blue. The near wall shows its back: blue.
TEST(Snapshot, DoubleSidedSurfacesShowEachSideItsOwnColour) {
  rad::Scene scene;
  const auto white = rad::test::add_material(scene, "white", glm::dvec3(0.8));
  scene.materials[white].double_sided = true;
  rad::test::add_box_inside(scene, glm::dvec3(-1.0), glm::dvec3(1.0), {white});
  const rad::ElementMesh mesh = rad::mesh_scene(scene);
  ASSERT_EQ(mesh.side_count(), 2 * mesh.element_count());
  std::vector<glm::dvec3> shown(mesh.side_count());
  for (std::size_t s = 0; s < shown.size(); ++s) {
    shown[s] = mesh.is_back(s) ? glm::dvec3(0.1, 0.1, 0.8) : glm::dvec3(0.8, 0.1, 0.1);
  }
  const auto context = rad::gl::create_headless_context(rad::gl::HeadlessBackend::OSMesa);
  rad::gl::GpuMesh gpu_mesh(mesh, glm::dvec3(0.0), scene.materials);
  gpu_mesh.set_colors(rad::element_to_vertex_colors(mesh, shown));
  const glm::ivec3 centre = centre_pixel(snapshot_along_z(gpu_mesh, glm::dvec3(0.0, 0.0, 5.0)));
  EXPECT_GT(centre.b, 2 * centre.r) << "the near wall's back, blue";
}

}  // namespace
