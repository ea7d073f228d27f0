// The closed furnace (a unit cube inside, rho 0.9, E 1 on every element: B = 10 exactly) with the
// program's form factors (GPU hemicube, exact near field): every patch's row once, then what
// the progressive solver converges to with them, found by iteration. A shooting solver needs
// each element's column, sum_p A_p F_pj / A_j, to be 1 (reciprocity), not only each row; this
// prints both, and the worst element. Results in BENCHMARKS.md ("The furnace per element").
//
//   bench_furnace [--cells 16,32] [--resolutions 64,128,256] [--patch-cells C] [--reach R]
//                 [--rotation] [--receiver-side off|hemicube|rays]
// --cells: faces of C x C quads (12 C^2 elements); --patch-cells: gathered patches about 1/C
// across (default: every element its own patch); --reach: the near field's (near_field.h);
// --receiver-side: the factors taken at the receivers (receiver_side.h) with the hemicube's
// visibility, as weak shots have them, or with shadow rays, as strong shots have them.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "radiosity/form_factors/near_field.h"
#include "radiosity/form_factors/receiver_side.h"
#include "radiosity/mesh/element_mesh.h"
#include "renderer/gl/gl_context.h"
#include "renderer/hemicube/hemicube_form_factors.h"
#include "tests/support/scene_builder.h"

namespace {

using glm::dvec3;
using Clock = std::chrono::steady_clock;

std::vector<int> parse_list(const std::string& text) {
  std::vector<int> values;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) values.push_back(std::stoi(item));
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> cells = {16, 32}, resolutions = {64, 128, 256};
  int patch_cells = 0;  // 0: every element its own patch
  bool rotation = false;
  double reach = 1.5;
  std::string receiver_side = "off";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--cells" && i + 1 < argc) {
      cells = parse_list(argv[++i]);
    } else if (arg == "--resolutions" && i + 1 < argc) {
      resolutions = parse_list(argv[++i]);
    } else if (arg == "--patch-cells" && i + 1 < argc) {
      patch_cells = std::atoi(argv[++i]);
    } else if (arg == "--reach" && i + 1 < argc) {
      reach = std::atof(argv[++i]);
    } else if (arg == "--receiver-side" && i + 1 < argc) {
      receiver_side = argv[++i];
    } else if (arg == "--rotation") {
      rotation = true;
    } else {
      std::fprintf(
          stderr,
          "usage: bench_furnace [--cells C,...] [--resolutions N,...] "
          "[--patch-cells C] [--reach R] [--rotation] [--receiver-side off|hemicube|rays]\n");
      return 2;
    }
  }
  const auto context = rad::gl::create_headless_context(rad::gl::HeadlessBackend::OSMesa);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::printf("elements,patches,N,row_min,row_max,column_min,column_max,worst_B_error,seconds\n");
  for (const int c : cells) {
    rad::Scene scene;
    rad::test::add_box_inside(scene, dvec3(0.0), dvec3(1.0),
                              {rad::test::add_material(scene, "furnace", dvec3(0.9))}, c);
    rad::MeshingOptions meshing;
    meshing.max_edge = 1.5 / c;  // one element per cell's triangle
    meshing.gather_patches = patch_cells > 0;
    meshing.patch_max_edge = patch_cells > 0 ? 1.5 / patch_cells : 0.0;
    const rad::ElementMesh mesh = rad::mesh_scene(scene, meshing);
    for (const int n : resolutions) {
      const auto start = Clock::now();
      rad::gl::HemicubeOptions options;
      options.resolution = n;
      options.random_rotation = rotation;
      rad::gl::Hemicube hemicube(mesh, options);
      rad::NearFieldCorrection near_field(mesh, hemicube, reach);
      rad::ReceiverSideOptions receiver_options;
      receiver_options.weak_rows = true;
      rad::ReceiverSideFormFactors receiver(mesh, near_field, &near_field.coincident_faces(),
                                            receiver_options);
      rad::FormFactorSource& source =
          receiver_side == "off" ? static_cast<rad::FormFactorSource&>(near_field) : receiver;
      // Below the threshold for shadow rays, or at it.
      const std::vector<double> importance(
          std::max<std::size_t>(1, source.traits().preferred_batch),
          receiver_side == "rays" ? 1.0 : 0.0);
      const std::size_t patches = mesh.patch_count(), elements = mesh.element_count();
      std::vector<rad::FormFactorRow> rows(patches);
      const std::size_t batch = std::max<std::size_t>(1, source.traits().preferred_batch);
      std::vector<std::uint32_t> shooters;
      for (std::size_t first = 0; first < patches; first += batch) {
        shooters.clear();
        for (std::size_t p = first; p < std::min(patches, first + batch); ++p) {
          shooters.push_back(static_cast<std::uint32_t>(p));
        }
        source.compute_rows(shooters, std::span(rows.data() + first, shooters.size()),
                            std::span(importance.data(), shooters.size()));
      }
      double row_min = INFINITY, row_max = 0.0;
      std::vector<double> column(elements, 0.0);
      for (std::uint32_t p = 0; p < patches; ++p) {
        row_min = std::min(row_min, rows[p].sum());
        row_max = std::max(row_max, rows[p].sum());
        for (std::size_t k = 0; k < rows[p].receivers.size(); ++k) {
          column[rows[p].receivers[k]] += mesh.patch_area[p] * rows[p].factors[k];
        }
      }
      double column_min = INFINITY, column_max = 0.0;
      for (std::size_t e = 0; e < elements; ++e) {
        column[e] /= mesh.area[e];
        column_min = std::min(column_min, column[e]);
        column_max = std::max(column_max, column[e]);
      }
      // Converged shooting: B_j = E + rho sum_p A_p F_pj mean_p(B) / A_j.
      std::vector<double> b(elements, 1.0), patch_mean(patches);
      for (int sweep = 0; sweep < 400; ++sweep) {
        for (std::uint32_t p = 0; p < patches; ++p) {
          double power = 0.0;
          for (std::uint32_t e = mesh.patch_first_element[p]; e < mesh.patch_first_element[p + 1];
               ++e) {
            power += b[e] * mesh.area[e];
          }
          patch_mean[p] = power / mesh.patch_area[p];
        }
        std::vector<double> next(elements, 0.0);
        for (std::uint32_t p = 0; p < patches; ++p) {
          for (std::size_t k = 0; k < rows[p].receivers.size(); ++k) {
            next[rows[p].receivers[k]] += mesh.patch_area[p] * rows[p].factors[k] * patch_mean[p];
          }
        }
        for (std::size_t e = 0; e < elements; ++e) b[e] = 1.0 + 0.9 * next[e] / mesh.area[e];
      }
      double worst = 0.0;
      for (const double value : b) worst = std::max(worst, std::abs(value / 10.0 - 1.0));
      std::printf("%zu,%zu,%d,%.9f,%.9f,%.6f,%.6f,%.5f,%.1f\n", elements, patches, n, row_min,
                  row_max, column_min, column_max, worst,
                  std::chrono::duration<double>(Clock::now() - start).count());
    }
  }
  return 0;
}
