// radiosity-bench: error against run time. For a scene and a mesh it computes a reference
// solution (exact CPU form factors for every element pair, then Gauss-Seidel to a residual of
// 1e-10), then runs the progressive solver with the GPU hemicube under each setting and records
// the error of B against the reference as it converges. With --discretisation it instead solves
// the scene on several meshes and compares each with a solution on a finer one.
// Usage: radiosity-bench --help. The plots come from scripts/plot_bench.py.
#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli/cli_parsing.h"
#include "radiosity/common/atomic_file.h"
#include "radiosity/common/errors.h"
#include "radiosity/form_factors/reference_form_factors.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/gltf/gltf_loader.h"
#include "radiosity/scene/scene.h"
#include "radiosity/solve/direct_solver.h"
#include "radiosity/solve/progressive_solver.h"
#include "renderer/gl/gl_context.h"
#include "renderer/hemicube/hemicube_form_factors.h"
#include "tests/bench/solution_error.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kUsage = R"(Usage: radiosity-bench SCENE [options]

Same-mesh mode (default): an exact reference on SCENE's mesh, then one convergence curve per
hemicube resolution and overshooting setting, each with and without the ambient term.
  --max-edge L           element size (default: the scene's default, as radiosity-bake)
  --hemicube LIST        resolutions, comma-separated (default 32,64,128,256)
  --overshoot LIST       on, off or on,off (default on,off)
  --rotate LIST          random hemicube rotation per shot: on, off or on,off (default off)
  --adaptive LIST        per-shot hemicube resolution (--adaptive-resolution): on, off or on,off
                         (default off)
  --receiver-side LIST   form factors taken at the receivers (receiver_side.h): on, off or on,off
                         (default on, as the bake has them)
  --group-elements LIST  element groups of triangles smaller than an element (patch_gathering.h):
                         on, off or on,off (default on, as the bake has them). In both modes; the
                         reference is of single triangles either way
  --adaptive-below H,Q   with it, N/2 for shots whose importance (unshot power / emitted) is
                         below H, N/4 below Q (default: the hemicube's defaults)
  --stop-unshot F        run each setting until this unshot fraction (default 1e-4)
  --time-limit S         or this many seconds of solving (default 120)
  --cache DIR            keep reference matrices here between runs (default bench-cache)
  --out-csv FILE         one row per checkpoint: scene,elements,patches,hemicube,overshoot,rotate,
                         adaptive,shots,hemicubes,seconds,unshot_fraction,l2,l2_ambient,
                         reflected_l2,reflected_l2_ambient,max_rel,max_rel_ambient,receiver_side,
                         reflected_p99,reflected_max,groups

Discretisation mode: the scene meshed at each size, solved at each resolution to --stop-unshot,
against a finer mesh solved with a fine hemicube.
  --discretisation LIST  max edges, comma-separated
  --patch-max-edge LIST  patch bounds to try with each (0: single-level; default 0); a bound not
                         above the max edge is skipped. In same-mesh mode too: the two-level
                         meshes hold the reference mesh's elements
  --adaptive on|off      (first value) per-shot resolution in the discretisation runs
  --hemicube, --rotate   as above; the curves are checkpointed against the fine solution
  --fine-max-edge L      the reference mesh (required with --discretisation)
  --fine-scene FILE      mesh the reference from this file instead: the same geometry in fewer
                         triangles (a dense export's original), its elements found by place
  --fine-hemicube N      its hemicube resolution (default 512)
  --fine-stop F          its unshot fraction (default 1e-5)
  --out-csv FILE         scene,max_edge,patch_max_edge,elements,patches,hemicube,rotate,shots,
                         hemicubes,seconds,unshot_fraction,l2,reflected_l2,max_rel,groups
)";

struct Options {
  fs::path scene;
  double max_edge = 0.0;
  std::vector<int> resolutions{32, 64, 128, 256};
  std::vector<bool> overshoot{true, false};
  std::vector<bool> rotate{false};
  std::vector<bool> adaptive{false};
  std::vector<bool> receiver_side{true};
  std::vector<bool> group_elements{true};
  double half_below = rad::gl::HemicubeOptions{}.half_resolution_below;
  double quarter_below = rad::gl::HemicubeOptions{}.quarter_resolution_below;
  double stop_unshot = 1e-4;
  double time_limit = 120.0;
  fs::path cache = "bench-cache";
  fs::path out_csv;
  std::vector<double> discretisation;
  std::vector<double> patch_edges{0.0};
  double fine_max_edge = 0.0;
  fs::path fine_scene;
  int fine_hemicube = 512;
  double fine_stop = 1e-5;
};

template <typename T, typename Parse>
std::vector<T> parse_list(std::string_view flag, std::string_view text, Parse parse) {
  std::vector<T> values;
  std::stringstream stream{std::string(text)};
  std::string item;
  while (std::getline(stream, item, ',')) values.push_back(parse(flag, item));
  if (values.empty()) throw rad::app::UsageError(std::string(flag) + " needs at least one value");
  return values;
}

Options parse_options(int argc, char** argv) {
  namespace app = rad::app;
  Options options;
  app::ArgumentReader arguments(argc, argv);
  while (arguments.next()) {
    const std::string_view flag = arguments.current();
    if (flag == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (flag == "--max-edge") {
      options.max_edge = app::parse_positive(flag, arguments.value());
    } else if (flag == "--hemicube") {
      options.resolutions = parse_list<int>(flag, arguments.value(), [](auto f, auto t) {
        return app::parse_int_in(f, t, 16, 1024);
      });
    } else if (flag == "--overshoot") {
      options.overshoot = parse_list<bool>(flag, arguments.value(), app::parse_switch);
    } else if (flag == "--rotate") {
      options.rotate = parse_list<bool>(flag, arguments.value(), app::parse_switch);
    } else if (flag == "--adaptive") {
      options.adaptive = parse_list<bool>(flag, arguments.value(), app::parse_switch);
    } else if (flag == "--receiver-side") {
      options.receiver_side = parse_list<bool>(flag, arguments.value(), app::parse_switch);
    } else if (flag == "--group-elements") {
      options.group_elements = parse_list<bool>(flag, arguments.value(), app::parse_switch);
    } else if (flag == "--adaptive-below") {
      const auto below = parse_list<double>(flag, arguments.value(), app::parse_positive);
      if (below.size() != 2) throw rad::app::UsageError("--adaptive-below expects H,Q");
      options.half_below = below[0];
      options.quarter_below = below[1];
    } else if (flag == "--stop-unshot") {
      options.stop_unshot = app::parse_double_in(flag, arguments.value(), 1e-12, 1.0);
    } else if (flag == "--time-limit") {
      options.time_limit = app::parse_positive(flag, arguments.value());
    } else if (flag == "--cache") {
      options.cache = arguments.value();
    } else if (flag == "--out-csv") {
      options.out_csv = arguments.value();
    } else if (flag == "--discretisation") {
      options.discretisation = parse_list<double>(flag, arguments.value(), app::parse_positive);
    } else if (flag == "--patch-max-edge") {
      options.patch_edges = parse_list<double>(flag, arguments.value(), [](auto f, auto t) {
        return t == "0" ? 0.0 : app::parse_positive(f, t);
      });
    } else if (flag == "--fine-max-edge") {
      options.fine_max_edge = app::parse_positive(flag, arguments.value());
    } else if (flag == "--fine-scene") {
      options.fine_scene = arguments.value();
    } else if (flag == "--fine-hemicube") {
      options.fine_hemicube = app::parse_int_in(flag, arguments.value(), 16, 1024);
    } else if (flag == "--fine-stop") {
      options.fine_stop = app::parse_double_in(flag, arguments.value(), 1e-12, 1.0);
    } else if (!flag.starts_with("-") && options.scene.empty()) {
      options.scene = flag;
    } else {
      throw app::UsageError("unknown argument " + std::string(flag));
    }
  }
  if (options.scene.empty()) throw app::UsageError("no scene given");
  if (!options.discretisation.empty() && options.fine_max_edge == 0.0) {
    throw app::UsageError("--discretisation needs --fine-max-edge");
  }
  return options;
}

// FNV-1a over the bytes of everything that decides a cached result.
struct Hash {
  std::uint64_t value = 1469598103934665603ull;
  void add(const void* data, std::size_t size) {
    for (std::size_t k = 0; k < size; ++k) {
      value = (value ^ static_cast<const unsigned char*>(data)[k]) * 1099511628211ull;
    }
  }
  template <typename T>
  void add(const T& v) {
    add(&v, sizeof v);
  }
};

std::uint64_t mesh_key(const fs::path& scene_file, const rad::ElementMesh& mesh,
                       std::string_view what) {
  Hash hash;
  std::ifstream file(scene_file, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(file), {}};
  hash.add(bytes.data(), bytes.size());
  hash.add(what.data(), what.size());
  hash.add(mesh.element_count());
  for (const glm::dvec3& c : mesh.centroid) hash.add(c);
  return hash.value;
}

struct Prepared {
  rad::Scene scene;
  rad::ElementMesh mesh;
};

Prepared prepare(const fs::path& path, double max_edge, double patch_max_edge = 0.0,
                 bool group_elements = false) {
  Prepared prepared;
  prepared.scene = rad::load_gltf(path);
  rad::MeshingOptions meshing;
  meshing.max_edge = max_edge;
  meshing.patch_max_edge = patch_max_edge;
  meshing.group_elements = group_elements;
  prepared.mesh = rad::mesh_scene(prepared.scene, meshing);
  rad::clamp_reflectance(prepared.mesh, prepared.scene.materials);
  return prepared;
}

// The tables' and CSVs' groups column: the group count, or "-" for a mesh without groups.
std::string group_count_text(const rad::ElementMesh& mesh) {
  return mesh.grouped() ? std::to_string(mesh.group_count()) : "-";
}

// The exact reference on `mesh`, from the cache when an earlier run made it.
std::vector<glm::dvec3> reference_solution(const Options& options, const rad::ElementMesh& mesh) {
  const std::uint64_t key = mesh_key(options.scene, mesh, "reference-v1");
  fs::create_directories(options.cache);
  char name[64];
  std::snprintf(name, sizeof name, "reference-%016" PRIx64 ".ffm", key);
  const fs::path file = options.cache / name;
  rad::FormFactorMatrix matrix;
  const auto start = Clock::now();
  if (rad::load_form_factor_matrix(file, key, mesh.element_count(), matrix)) {
    std::fprintf(stderr, "reference form factors from %s\n", file.c_str());
  } else {
    rad::ReferenceFormFactors exact(mesh);
    matrix = rad::compute_form_factor_matrix(mesh, exact, [&](std::size_t done, std::size_t all) {
      if (done % std::max<std::size_t>(1, all / 20) == 0 || done == all) {
        const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
        std::fprintf(stderr, "reference form factors: %zu / %zu rows, %.0f s\n", done, all,
                     seconds);
      }
    });
    rad::save_form_factor_matrix(file, key, matrix);
  }
  const rad::DirectSolution solution = rad::solve_direct(mesh, matrix, 1e-10);
  std::fprintf(stderr, "reference solution: %zu nonzero form factors, %d sweeps, residual %.2g\n",
               matrix.nonzeros(), solution.sweeps, solution.residual);
  if (solution.residual > 1e-10) throw rad::InputError("the reference solve did not converge");
  return solution.radiosity;
}

rad::gl::HemicubeOptions hemicube_options(const Options& options, int resolution, bool rotate,
                                          bool adaptive = false) {
  rad::gl::HemicubeOptions hemicube;
  hemicube.resolution = resolution;
  hemicube.random_rotation = rotate;
  hemicube.adaptive_resolution = adaptive;
  hemicube.half_resolution_below = options.half_below;
  hemicube.quarter_resolution_below = options.quarter_below;
  return hemicube;
}

// The bake's receiver-side factors, or none (every row as the hemicube and near field give it).
rad::ReceiverSideOptions receiver_side_options(bool on) {
  rad::ReceiverSideOptions receiver_side;
  if (!on) {
    receiver_side.rays_from = 2.0;
    receiver_side.weak_rows = false;
  }
  return receiver_side;
}

// A progressive solve with the GPU hemicube, timed apart from whatever `checkpoint` does.
class TimedSolve {
 public:
  TimedSolve(const rad::ElementMesh& mesh, const rad::gl::HemicubeOptions& hemicube, bool overshoot,
             bool receiver_side = true)
      : form_factors_(mesh, hemicube, rad::FormFactorCache::kDefaultBudget, {},
                      receiver_side_options(receiver_side)),
        solver_(mesh, form_factors_, overshoot) {}

  // Shoots until the unshot fraction or the time limit; `checkpoint` runs at shots growing by
  // about 5% (and at the end), outside the timed part.
  void run(double stop_unshot, double time_limit,
           const std::function<void(const rad::ProgressiveSolver&, double seconds)>& checkpoint) {
    std::uint64_t next = 1;
    checkpoint(solver_, 0.0);
    while (solver_.unshot_fraction() > stop_unshot && seconds_ < time_limit) {
      const auto start = Clock::now();
      const std::size_t shot = solver_.shoot();
      seconds_ += std::chrono::duration<double>(Clock::now() - start).count();
      if (shot == 0) break;
      if (solver_.shots() >= next) {
        checkpoint(solver_, seconds_);
        next = std::max(next + 1, static_cast<std::uint64_t>(next * 1.05));
      }
    }
    checkpoint(solver_, seconds_);
  }
  const rad::ProgressiveSolver& solver() const { return solver_; }
  double seconds() const { return seconds_; }
  std::uint64_t hemicubes() const { return form_factors_.hemicubes_rendered(); }

 private:
  rad::gl::HemicubeFormFactors form_factors_;
  rad::ProgressiveSolver solver_;
  double seconds_ = 0.0;
};

void write_csv(const fs::path& path, const std::string& text) {
  if (path.empty()) return;
  rad::write_file_atomic(path, text);
  std::fprintf(stderr, "wrote %s\n", path.c_str());
}

std::string seconds_to(const std::vector<std::pair<double, double>>& curve, double error) {
  for (const auto& [seconds, e] : curve) {
    if (e <= error) {
      char text[32];
      std::snprintf(text, sizeof text, "%.2f s", seconds);
      return text;
    }
  }
  return "not reached";
}

void same_mesh(const Options& options) {
  const Prepared prepared = prepare(options.scene, options.max_edge);
  const rad::ElementMesh& mesh = prepared.mesh;
  const std::string scene_name = options.scene.stem().string();
  std::fprintf(stderr, "%s: %zu elements (max edge %g)\n", scene_name.c_str(), mesh.element_count(),
               mesh.max_edge);
  const std::vector<glm::dvec3> reference = reference_solution(options, mesh);

  std::string csv =
      "scene,elements,patches,hemicube,overshoot,rotate,adaptive,shots,hemicubes,seconds,"
      "unshot_fraction,l2,l2_ambient,reflected_l2,reflected_l2_ambient,max_rel,max_rel_ambient,"
      "receiver_side,reflected_p99,reflected_max\n";
  std::printf(
      "| patches | groups | N | overshoot | rotate | adaptive N | receiver side | time to 1%% | "
      "to 0.1%% | with ambient: to 1%% | to 0.1%% | final L2 | final L2 of reflected | final max | "
      "reflected: p99 | reflected: max | shots | hemicubes | seconds |\n"
      "| --- | ---: | ---: | --- | --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | "
      "---: | ---: | ---: | ---: | ---: | ---: |\n");
  // Two-level and grouped meshes hold exactly the reference mesh's elements, reordered
  // (element_mesh.h, patch_gathering.h), so one reference serves them all.
  struct Solved {
    Prepared prepared;
    std::vector<std::uint32_t> in_reference;  // element -> the reference's element
  };
  std::vector<Solved> meshes;
  for (const double patch_edge : options.patch_edges) {
    if (patch_edge != 0.0 && patch_edge <= mesh.max_edge) continue;
    for (const bool group : options.group_elements) {
      Solved solved{prepare(options.scene, mesh.max_edge, patch_edge, group), {}};
      solved.in_reference = rad::bench::match_elements(solved.prepared.mesh, mesh);
      meshes.push_back(std::move(solved));
    }
  }
  struct Setting {
    const Solved* solved;
    int resolution;
    bool overshoot, rotate, adaptive, receiver_side;
  };
  std::vector<Setting> settings;
  for (const Solved& solved : meshes) {
    for (const int resolution : options.resolutions) {
      for (const bool overshoot : options.overshoot) {
        for (const bool rotate : options.rotate) {
          for (const bool adaptive : options.adaptive) {
            for (const bool receiver_side : options.receiver_side) {
              settings.push_back({&solved, resolution, overshoot, rotate, adaptive, receiver_side});
            }
          }
        }
      }
    }
  }
  auto on_off = [](bool on) { return on ? "on" : "off"; };
  for (const Setting& setting : settings) {
    const rad::ElementMesh& solved = setting.solved->prepared.mesh;
    const std::string groups = group_count_text(solved);
    TimedSolve solve(
        solved, hemicube_options(options, setting.resolution, setting.rotate, setting.adaptive),
        setting.overshoot, setting.receiver_side);
    std::vector<std::pair<double, double>> plain, ambient;
    rad::bench::SolutionError last;
    solve.run(options.stop_unshot, options.time_limit,
              [&](const rad::ProgressiveSolver& solver, double seconds) {
                const auto& order = setting.solved->in_reference;
                const auto error = rad::bench::solution_error(
                    mesh, rad::bench::reordered(solver.radiosity(), order), reference);
                const auto with_ambient = rad::bench::solution_error(
                    mesh, rad::bench::reordered(solver.radiosity_with_ambient(), order), reference);
                plain.emplace_back(seconds, error.relative_l2);
                ambient.emplace_back(seconds, with_ambient.relative_l2);
                last = error;
                char row[512];
                std::snprintf(row, sizeof row,
                              "%s,%zu,%zu,%d,%s,%s,%s,%" PRIu64 ",%" PRIu64
                              ",%.6f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s,%.6g,%.6g,%s\n",
                              scene_name.c_str(), mesh.element_count(), solved.patch_count(),
                              setting.resolution, on_off(setting.overshoot), on_off(setting.rotate),
                              on_off(setting.adaptive), solver.shots(), solve.hemicubes(), seconds,
                              solver.unshot_fraction(), error.relative_l2, with_ambient.relative_l2,
                              error.reflected_l2, with_ambient.reflected_l2, error.max_relative,
                              with_ambient.max_relative, on_off(setting.receiver_side),
                              error.reflected_p99, error.reflected_max, groups.c_str());
                csv += row;
              });
    std::printf(
        "| %zu | %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %.2e | %.2e | %.2e | %.3g | "
        "%.3g | %" PRIu64 " | %" PRIu64 " | %.2f |\n",
        solved.patch_count(), groups.c_str(), setting.resolution, on_off(setting.overshoot),
        on_off(setting.rotate), on_off(setting.adaptive), on_off(setting.receiver_side),
        seconds_to(plain, 1e-2).c_str(), seconds_to(plain, 1e-3).c_str(),
        seconds_to(ambient, 1e-2).c_str(), seconds_to(ambient, 1e-3).c_str(), last.relative_l2,
        last.reflected_l2, last.max_relative, last.reflected_p99, last.reflected_max,
        solve.solver().shots(), solve.hemicubes(), solve.seconds());
    std::fflush(stdout);
  }
  write_csv(options.out_csv, csv);
}

// The fine mesh's solution, cached as raw doubles after a key.
std::vector<glm::dvec3> fine_solution(const Options& options, const rad::ElementMesh& fine) {
  Hash hash;
  hash.add(
      mesh_key(options.fine_scene.empty() ? options.scene : options.fine_scene, fine, "fine-v1"));
  hash.add(options.fine_hemicube);
  hash.add(options.fine_stop);
  hash.add(true);  // rotated hemicubes
  fs::create_directories(options.cache);
  char name[64];
  std::snprintf(name, sizeof name, "fine-%016" PRIx64 ".bin", hash.value);
  const fs::path file = options.cache / name;
  std::vector<glm::dvec3> b(fine.element_count());
  {
    std::ifstream in(file, std::ios::binary);
    std::uint64_t key = 0;
    if (in.read(reinterpret_cast<char*>(&key), sizeof key) && key == hash.value &&
        in.read(reinterpret_cast<char*>(b.data()),
                static_cast<std::streamsize>(b.size() * sizeof(glm::dvec3)))) {
      std::fprintf(stderr, "fine solution from %s\n", file.c_str());
      return b;
    }
  }
  TimedSolve solve(fine, hemicube_options(options, options.fine_hemicube, /*rotate=*/true), true);
  solve.run(options.fine_stop, 1e9, [](const rad::ProgressiveSolver& solver, double seconds) {
    if (solver.shots() % 1000 < 20 || solver.shots() < 2) {
      std::fprintf(stderr, "fine solve: %" PRIu64 " shots, unshot %.2e, %.0f s\n", solver.shots(),
                   solver.unshot_fraction(), seconds);
    }
  });
  b = solve.solver().radiosity();
  std::string bytes(reinterpret_cast<const char*>(&hash.value), sizeof hash.value);
  bytes.append(reinterpret_cast<const char*>(b.data()), b.size() * sizeof(glm::dvec3));
  rad::write_file_atomic(file, bytes);
  return b;
}

void discretisation(const Options& options) {
  const bool same_file = options.fine_scene.empty();
  const Prepared fine =
      prepare(same_file ? options.scene : options.fine_scene, options.fine_max_edge);
  const std::string scene_name = options.scene.stem().string();
  std::fprintf(stderr, "%s: fine mesh %zu elements, N = %d, to unshot %g\n", scene_name.c_str(),
               fine.mesh.element_count(), options.fine_hemicube, options.fine_stop);
  const std::vector<glm::dvec3> reference = fine_solution(options, fine.mesh);

  std::string csv =
      "scene,max_edge,patch_max_edge,elements,patches,hemicube,rotate,shots,hemicubes,seconds,"
      "unshot_fraction,l2,reflected_l2,max_rel,groups\n";
  std::printf(
      "| max edge | patch edge | elements | patches | groups | N | rotate | time to 2%% | to 1%% | "
      "converged | shots | hemicubes | L2 vs fine | of reflected | max vs fine |\n"
      "| ---: | ---: | ---: | ---: | ---: | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | "
      "---: | ---: |\n");
  for (const double max_edge : options.discretisation) {
    for (const double patch_edge : options.patch_edges) {
      if (patch_edge != 0.0 && patch_edge <= max_edge) continue;
      for (const bool group : options.group_elements) {
        const Prepared coarse = prepare(options.scene, max_edge, patch_edge, group);
        const std::string groups = group_count_text(coarse.mesh);
        const auto located = same_file ? rad::bench::locate_in_coarse_mesh(coarse.mesh, fine.mesh)
                                       : rad::bench::locate_by_place(coarse.mesh, fine.mesh);
        for (const int resolution : options.resolutions) {
          for (const bool rotate : options.rotate) {
            TimedSolve solve(
                coarse.mesh,
                hemicube_options(options, resolution, rotate, options.adaptive.front()), true);
            std::vector<std::pair<double, double>> curve;
            rad::bench::SolutionError error;
            solve.run(options.stop_unshot, options.time_limit,
                      [&](const rad::ProgressiveSolver& solver, double seconds) {
                        error = rad::bench::discretisation_error(solver.radiosity(), fine.mesh,
                                                                 reference, located);
                        curve.emplace_back(seconds, error.relative_l2);
                        char row[512];
                        std::snprintf(row, sizeof row,
                                      "%s,%g,%g,%zu,%zu,%d,%s,%" PRIu64 ",%" PRIu64
                                      ",%.6f,%.6g,%.6g,%.6g,%.6g,%s\n",
                                      scene_name.c_str(), max_edge, coarse.mesh.patch_max_edge,
                                      coarse.mesh.element_count(), coarse.mesh.patch_count(),
                                      resolution, rotate ? "on" : "off", solver.shots(),
                                      solve.hemicubes(), seconds, solver.unshot_fraction(),
                                      error.relative_l2, error.reflected_l2, error.max_relative,
                                      groups.c_str());
                        csv += row;
                      });
            const rad::ProgressiveSolver& solver = solve.solver();
            std::printf("| %g | %g | %zu | %zu | %s | %d | %s | %s | %s | %.2f s | %" PRIu64
                        " | %" PRIu64 " | %.2e | %.2e | %.2e |\n",
                        max_edge, coarse.mesh.patch_max_edge, coarse.mesh.element_count(),
                        coarse.mesh.patch_count(), groups.c_str(), resolution,
                        rotate ? "on" : "off", seconds_to(curve, 2e-2).c_str(),
                        seconds_to(curve, 1e-2).c_str(), solve.seconds(), solver.shots(),
                        solve.hemicubes(), error.relative_l2, error.reflected_l2,
                        error.max_relative);
            std::fflush(stdout);
          }
        }
      }
    }
  }
  write_csv(options.out_csv, csv);
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    options = parse_options(argc, argv);
  } catch (const rad::app::UsageError& error) {
    std::fprintf(stderr, "radiosity-bench: error: %s (see radiosity-bench --help)\n", error.what());
    return 2;
  }
  try {
    const auto context = rad::gl::create_headless_context(rad::gl::HeadlessBackend::OSMesa);
    if (options.discretisation.empty()) {
      same_mesh(options);
    } else {
      discretisation(options);
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "radiosity-bench: error: %s\n", error.what());
    return 1;
  }
  return 0;
}
