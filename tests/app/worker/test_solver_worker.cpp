// The viewer's worker/UI hand-off under stress: many snapshots taken while commands storm in
// (pause, run, step, reset, settings, material edits), with the worker's GL context an OSMesa
// one so no display is needed. CTest runs it twice: as is (label gl), and built with
// -fsanitize=thread in a tree of its own (ThreadSanitizer.SolverWorker, label tsan).
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include "app/worker/solver_worker.h"
#include "renderer/gl/gl_context.h"

namespace {

using namespace std::chrono_literals;

// How long a solve may take to get somewhere: a minute, and four under ThreadSanitizer, which
// slows this code (the hemicube's culling above all) by 5 to 10 times, so that the largest mesh
// here (8,192 patches under a sky) took 53 s alone and over 60 s beside other tests.
#if defined(__SANITIZE_THREAD__)
constexpr std::chrono::seconds kPatience = 240s;
#else
constexpr std::chrono::seconds kPatience = 60s;
#endif

std::shared_ptr<const rad::app::SolverSnapshot> wait_for(const rad::app::SolverWorker& worker,
                                                         rad::app::WorkerState state,
                                                         std::chrono::seconds timeout = kPatience) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    auto snapshot = worker.latest();
    if (snapshot->state == state || std::chrono::steady_clock::now() > deadline) return snapshot;
    std::this_thread::sleep_for(2ms);
  }
}

// The first snapshot for which `done` holds, or the last one at the timeout.
template <typename Predicate>
std::shared_ptr<const rad::app::SolverSnapshot> wait_until(
    const rad::app::SolverWorker& worker, Predicate done,
    std::chrono::seconds timeout = kPatience) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    auto snapshot = worker.latest();
    if (done(*snapshot) || std::chrono::steady_clock::now() > deadline) return snapshot;
    std::this_thread::sleep_for(2ms);
  }
}

rad::app::SolverSettings coarse() {
  rad::app::SolverSettings settings;
  settings.max_edge = 150.0;
  settings.hemicube = 32;
  return settings;
}

std::unique_ptr<rad::gl::Context> worker_context() {
  auto context = rad::gl::create_osmesa_context();
  context->release_current();
  return context;
}

TEST(SolverWorker, ConvergesAndPublishesConsistentSnapshots) {
  rad::app::SolverWorker worker(worker_context(), coarse());
  worker.open(RADIOSITY_ASSETS_DIR "/cornell_box.gltf");
  std::uint64_t last_generation = 0;
  std::shared_ptr<const rad::app::SolverSnapshot> snapshot;
  const auto deadline = std::chrono::steady_clock::now() + kPatience;
  do {
    snapshot = worker.latest();
    ASSERT_GE(snapshot->generation, last_generation) << "snapshots only move forward";
    last_generation = snapshot->generation;
    if (snapshot->mesh) {
      const std::size_t vertices = snapshot->mesh->vertex_count();
      ASSERT_EQ(snapshot->radiosity.size(), vertices);
      ASSERT_EQ(snapshot->radiosity_with_ambient.size(), vertices);
      ASSERT_EQ(snapshot->unshot.size(), vertices);
      ASSERT_EQ(snapshot->surface.size(), vertices);
    }
  } while (snapshot->state != rad::app::WorkerState::Converged &&
           std::chrono::steady_clock::now() < deadline);
  EXPECT_EQ(snapshot->state, rad::app::WorkerState::Converged);
  EXPECT_LE(snapshot->unshot_fraction, 1e-3);
  EXPECT_GT(snapshot->history.size(), 2u);
}

TEST(SolverWorker, MakesItsContextOnItsOwnThreadBelowTheCallersPriority) {
  // A software driver starts its threads for a context (llvmpipe's rasterisers) where the
  // context is made, at that thread's nice value: the worker's, so that its rasterising gives
  // way to the window's frames.
  errno = 0;
  const int caller = getpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()));
  ASSERT_EQ(errno, 0);
  std::thread::id made_on;
  int made_at = caller;
  rad::app::SolverWorker worker(
      [&] {
        made_on = std::this_thread::get_id();
        made_at = getpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()));
        return worker_context();
      },
      coarse());
  EXPECT_NE(made_on, std::this_thread::get_id());
  EXPECT_EQ(made_at, std::min(caller + rad::app::SolverWorker::kWorkerNiceness, 19));
  EXPECT_EQ(getpriority(PRIO_PROCESS, static_cast<id_t>(::gettid())), caller) << "unchanged";
  // The context made there works: the worker solves with it.
  worker.open(RADIOSITY_ASSETS_DIR "/cornell_box.gltf");
  EXPECT_NE(wait_for(worker, rad::app::WorkerState::Converged)->mesh, nullptr);
}

TEST(SolverWorker, AContextThatCannotBeMadeIsTheConstructorsError) {
  const auto no_context = []() -> std::unique_ptr<rad::gl::Context> {
    throw rad::gl::GlError("no EGL display");
  };
  EXPECT_THROW(rad::app::SolverWorker(no_context, coarse()), rad::gl::GlError);
}

TEST(SolverWorker, SurvivesACommandStorm) {
  rad::app::SolverWorker worker(worker_context(), coarse());
  worker.open(RADIOSITY_ASSETS_DIR "/cornell_box.gltf");
  ASSERT_NE(wait_for(worker, rad::app::WorkerState::Running)->mesh, nullptr);
  rad::app::SolverSettings settings = coarse();
  for (int round = 0; round < 200; ++round) {
    switch (round % 7) {
      case 0:
        worker.pause();
        break;
      case 1:
        worker.step(3);
        break;
      case 2:
        worker.run();
        break;
      case 3:
        worker.reset();
        break;
      case 4:
        settings.hemicube = round % 2 ? 32 : 16;
        worker.apply(settings);
        break;
      case 5:
        worker.set_material(0, glm::dvec3(0.5 + 0.001 * round), glm::dvec3(0.0));
        break;
      case 6:
        worker.latest();
        break;
    }
    const auto snapshot = worker.latest();
    if (snapshot->mesh) {
      ASSERT_EQ(snapshot->radiosity.size(), snapshot->mesh->vertex_count());
    }
  }
  // After the storm it still converges, with the last settings.
  worker.run();
  const auto done = wait_for(worker, rad::app::WorkerState::Converged);
  EXPECT_EQ(done->state, rad::app::WorkerState::Converged);
  EXPECT_EQ(done->settings.hemicube, settings.hemicube);
}

TEST(SolverWorker, MaterialEditReSolvesFromCachedFormFactors) {
  rad::app::SolverWorker worker(worker_context(), coarse());
  worker.open(RADIOSITY_ASSETS_DIR "/cornell_box.gltf");
  const auto first = wait_for(worker, rad::app::WorkerState::Converged);
  ASSERT_EQ(first->state, rad::app::WorkerState::Converged);
  // Material 0 is the white of the walls: make it darker.
  worker.set_material(0, glm::dvec3(0.3), glm::dvec3(0.0));
  std::shared_ptr<const rad::app::SolverSnapshot> second;
  const auto deadline = std::chrono::steady_clock::now() + kPatience;
  do {
    second = worker.latest();
    std::this_thread::sleep_for(2ms);
  } while (!(second->state == rad::app::WorkerState::Converged &&
             second->generation > first->generation && second->shots < first->shots) &&
           std::chrono::steady_clock::now() < deadline);
  ASSERT_EQ(second->state, rad::app::WorkerState::Converged);
  EXPECT_LT(second->new_hemicubes, first->new_hemicubes / 4)
      << "form factors depend on geometry only: most rows come from the cache";
  // Darker walls, darker picture.
  double before = 0.0, after = 0.0;
  for (std::size_t v = 0; v < first->radiosity.size(); ++v) {
    before += first->radiosity[v].x;
    after += second->radiosity[v].x;
  }
  EXPECT_LT(after, 0.9 * before);
}

TEST(SolverWorker, ABadFileKeepsTheSceneAndSaysWhy) {
  rad::app::SolverWorker worker(worker_context(), coarse());
  worker.open(RADIOSITY_ASSETS_DIR "/cornell_box.gltf");
  const auto before = wait_for(worker, rad::app::WorkerState::Converged);
  worker.open(RADIOSITY_TEST_DATA_DIR "/bad/malformed_json.gltf");
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  std::shared_ptr<const rad::app::SolverSnapshot> after;
  do {
    after = worker.latest();
    std::this_thread::sleep_for(2ms);
  } while (after->message.empty() && std::chrono::steady_clock::now() < deadline);
  EXPECT_NE(after->message.find("malformed_json.gltf"), std::string::npos) << after->message;
  EXPECT_EQ(after->scene, before->scene) << "the scene already loaded stays";
}

// Opens the lone floor under the default sky, changes the sky, then turns it off.
void check_sky_on_a_lone_floor(const rad::app::SolverSettings& settings) {
  rad::app::SolverWorker worker(worker_context(), settings);
  worker.open(RADIOSITY_TEST_DATA_DIR "/no_emitter.gltf");  // a grey floor (rho = 0.5) alone
  const auto first = wait_for(worker, rad::app::WorkerState::Converged);
  ASSERT_EQ(first->state, rad::app::WorkerState::Converged) << first->message;
  ASSERT_TRUE(first->sky.has_value());
  EXPECT_EQ(*first->sky, glm::dvec3(1.0));
  EXPECT_NE(first->message.find("sky"), std::string::npos) << first->message;
  // The floor sees the whole sky: B = rho S.
  for (const glm::vec3& b : first->radiosity) EXPECT_NEAR(b.x, 0.5f, 1e-6f);

  worker.set_sky(glm::dvec3(2.0, 1.0, 0.0));
  std::shared_ptr<const rad::app::SolverSnapshot> second;
  const auto deadline = std::chrono::steady_clock::now() + kPatience;
  do {
    second = worker.latest();
    std::this_thread::sleep_for(2ms);
  } while (!(second->state == rad::app::WorkerState::Converged && second->sky &&
             second->sky->x == 2.0) &&
           std::chrono::steady_clock::now() < deadline);
  ASSERT_EQ(second->state, rad::app::WorkerState::Converged);
  for (const glm::vec3& b : second->radiosity) {
    EXPECT_NEAR(b.x, 1.0f, 1e-6f);
    EXPECT_NEAR(b.y, 0.5f, 1e-6f);
    EXPECT_EQ(b.z, 0.0f);
  }

  worker.set_sky(std::nullopt);  // now nothing lights it: it says so and keeps the picture
  std::shared_ptr<const rad::app::SolverSnapshot> third;
  const auto until = std::chrono::steady_clock::now() + 10s;
  do {
    third = worker.latest();
    std::this_thread::sleep_for(2ms);
  } while (third->message.find("nothing lights") == std::string::npos &&
           std::chrono::steady_clock::now() < until);
  EXPECT_NE(third->message.find("nothing lights"), std::string::npos) << third->message;
  EXPECT_EQ(third->state, rad::app::WorkerState::Unlit);
  EXPECT_EQ(third->radiosity, second->radiosity);
}

TEST(SolverWorker, ASceneWithoutLightOpensUnderASkyThatTheUserCanChange) {
  check_sky_on_a_lone_floor(coarse());
}

TEST(SolverWorker, ASkyOverManyPatchesComesFromParallelPassesAndChangesWithoutThem) {
  // 8,192 patches: above gl::SkyOptions::row_patches, so the sky is rendered by passes once per
  // mesh (under the driver lock) and a sky edit reuses their fractions.
  rad::app::SolverSettings settings = coarse();
  settings.max_edge = 0.03;
  settings.patch_max_edge = 0.0;
  check_sky_on_a_lone_floor(settings);
}

// Issue 13's crash: a scene with no light comes up under the sky; the sky goes off; a hemicube
// change rebuilds (and used to drop the solver, since nothing lit the new one); the sky back on
// was then ignored and a material edit dereferenced the missing solver.
TEST(SolverWorker, ARebuildWhileNothingLightsKeepsTheSolveAndTheSkyComesBack) {
  rad::app::SolverWorker worker(worker_context(), coarse());
  worker.open(RADIOSITY_TEST_DATA_DIR "/no_emitter.gltf");
  const auto lit = wait_for(worker, rad::app::WorkerState::Converged);
  ASSERT_EQ(lit->state, rad::app::WorkerState::Converged) << lit->message;
  worker.set_sky(std::nullopt);
  const auto dark = wait_until(worker, [](const rad::app::SolverSnapshot& s) { return !s.sky; });
  EXPECT_EQ(dark->radiosity.size(), lit->radiosity.size()) << "the last picture stays";
  rad::app::SolverSettings settings = coarse();
  settings.hemicube = 16;
  worker.apply(settings);
  worker.set_sky(glm::dvec3(1.0));
  const auto relit = wait_until(worker, [](const rad::app::SolverSnapshot& s) {
    return s.state == rad::app::WorkerState::Converged && s.sky && s.settings.hemicube == 16;
  });
  ASSERT_EQ(relit->state, rad::app::WorkerState::Converged) << relit->message;
  ASSERT_TRUE(relit->sky.has_value()) << relit->message;
  ASSERT_EQ(relit->radiosity.size(), relit->mesh->vertex_count());
  for (const glm::vec3& b : relit->radiosity) EXPECT_NEAR(b.x, 0.5f, 1e-6f);  // B = rho S
  EXPECT_EQ(relit->settings.hemicube, 16) << "the size asked for while dark, applied once lit";

  worker.set_material(0, glm::dvec3(0.25), glm::dvec3(0.0));  // crashed here
  const auto edited = wait_until(worker, [](const rad::app::SolverSnapshot& s) {
    return s.state == rad::app::WorkerState::Converged && !s.radiosity.empty() &&
           std::abs(s.radiosity.front().x - 0.25f) < 1e-4f;
  });
  ASSERT_EQ(edited->state, rad::app::WorkerState::Converged) << edited->message;
  for (const glm::vec3& b : edited->radiosity) EXPECT_NEAR(b.x, 0.25f, 1e-6f);
}

double mean_red(const rad::app::SolverSnapshot& snapshot) {
  double sum = 0.0;
  for (const glm::vec3& b : snapshot.radiosity) sum += b.x;
  return sum / std::max<std::size_t>(snapshot.radiosity.size(), 1);
}

// The viewer's "every shot at the receivers": applied to a solved dense furnace (rho 0.9, E 1:
// B = 10; 768 elements at N = 16, whose aliasing scatters the plain rows' elements), it
// rebuilds the form factors on the same mesh and solves again, each vertex now right.
TEST(SolverWorker, EveryShotAtTheReceiversResolvesTheSameMesh) {
  rad::app::SolverSettings settings;
  settings.max_edge = 0.2;
  settings.hemicube = 16;
  settings.stop_unshot = 1e-4;
  rad::app::SolverWorker worker(worker_context(), settings);
  worker.open(RADIOSITY_ASSETS_DIR "/closed_cube.gltf");
  auto worst = [](const rad::app::SolverSnapshot& s) {
    double error = 0.0;
    for (const glm::vec3& b : s.radiosity_with_ambient) {
      error = std::max(error, std::abs(double(b.x) / 10.0 - 1.0));
    }
    return error;
  };
  const auto plain = wait_for(worker, rad::app::WorkerState::Converged);
  ASSERT_EQ(plain->state, rad::app::WorkerState::Converged) << plain->message;
  ASSERT_EQ(plain->mesh->element_count(), 768u);
  settings.receivers_every_shot = true;
  worker.apply(settings);
  const auto exact = wait_until(worker, [&](const rad::app::SolverSnapshot& s) {
    return s.state == rad::app::WorkerState::Converged && s.settings.receivers_every_shot;
  });
  ASSERT_EQ(exact->state, rad::app::WorkerState::Converged) << exact->message;
  EXPECT_EQ(exact->mesh, plain->mesh) << "the mesh is kept";
  std::printf("worst vertex: %.4f with the plain rows, %.5f at the receivers\n", worst(*plain),
              worst(*exact));
  // Measured 8.6% and 0.13%.
  EXPECT_GT(worst(*plain), 0.01);
  EXPECT_LT(worst(*exact), 5e-3);
}

TEST(SolverWorker, TheElementGroupsSwitchOffAndOnAndTheLastChoiceHolds) {
  // Elements larger than the Cornell box's triangles: each wall's triangles receive as one
  // element group (17 of them). The panel's checkbox switched off, on and off again in a row,
  // faster than the solves: the mesh ends without groups, then with them again.
  rad::app::SolverSettings settings;
  settings.max_edge = 2000.0;
  settings.patch_max_edge = 4000.0;
  settings.hemicube = 16;
  rad::app::SolverWorker worker(worker_context(), settings);
  worker.open(RADIOSITY_ASSETS_DIR "/cornell_box.gltf");
  const auto grouped = wait_for(worker, rad::app::WorkerState::Converged);
  ASSERT_EQ(grouped->state, rad::app::WorkerState::Converged) << grouped->message;
  ASSERT_TRUE(grouped->mesh->grouped());
  EXPECT_EQ(grouped->mesh->group_count(), 17u);
  for (const bool on : {false, true, false}) {
    settings.group_elements = on;
    worker.apply(settings);
  }
  const auto separate = wait_until(worker, [&](const rad::app::SolverSnapshot& s) {
    return s.state == rad::app::WorkerState::Converged && !s.settings.group_elements;
  });
  ASSERT_EQ(separate->state, rad::app::WorkerState::Converged) << separate->message;
  EXPECT_FALSE(separate->mesh->grouped());
  EXPECT_EQ(separate->mesh->element_count(), grouped->mesh->element_count());
  settings.group_elements = true;
  worker.apply(settings);
  const auto again = wait_until(worker, [&](const rad::app::SolverSnapshot& s) {
    return s.state == rad::app::WorkerState::Converged && s.settings.group_elements;
  });
  ASSERT_EQ(again->state, rad::app::WorkerState::Converged) << again->message;
  EXPECT_TRUE(again->mesh->grouped());
}

// Issue 13: after an edit, a re-mesh rebuilt from the file's materials while the panel still
// showed the edited values (mean red radiosity 1.224, 0.895 after the edit, 1.127 after the
// re-mesh). The worker now applies its edits to every mesh it builds.
TEST(SolverWorker, AMaterialEditSurvivesARemesh) {
  rad::app::SolverWorker worker(worker_context(), coarse());
  worker.open(RADIOSITY_ASSETS_DIR "/cornell_box.gltf");
  const auto original = wait_for(worker, rad::app::WorkerState::Converged);
  ASSERT_EQ(original->state, rad::app::WorkerState::Converged) << original->message;
  const double before = mean_red(*original);

  worker.set_material(0, glm::dvec3(0.3), glm::dvec3(0.0));  // the white walls, grey
  const auto edited = wait_until(worker, [&](const rad::app::SolverSnapshot& s) {
    return s.state == rad::app::WorkerState::Converged && mean_red(s) < 0.9 * before;
  });
  ASSERT_EQ(edited->state, rad::app::WorkerState::Converged) << edited->message;
  const double after_edit = mean_red(*edited);
  // The surface's colours are made once per surface: the edit makes them again.
  EXPECT_TRUE(std::any_of(edited->surface.begin(), edited->surface.end(),
                          [](const glm::vec3& c) { return std::abs(c.x - 0.3f) < 1e-4f; }));
  for (const glm::vec3& surface : edited->surface) EXPECT_GT(std::abs(surface.x - 0.725f), 1e-4f);

  rad::app::SolverSettings finer = coarse();
  finer.max_edge = 100.0;
  worker.apply(finer);
  const auto remeshed = wait_until(worker, [&](const rad::app::SolverSnapshot& s) {
    return s.state == rad::app::WorkerState::Converged && s.mesh && s.mesh != edited->mesh;
  });
  ASSERT_EQ(remeshed->state, rad::app::WorkerState::Converged) << remeshed->message;
  ASSERT_NE(remeshed->mesh, edited->mesh);
  EXPECT_GT(remeshed->mesh->element_count(), edited->mesh->element_count());
  const double after_remesh = mean_red(*remeshed);
  std::printf("mean red radiosity per vertex: %.3f, %.3f after the edit, %.3f after the re-mesh\n",
              before, after_edit, after_remesh);
  EXPECT_NEAR(after_remesh, after_edit, 0.05 * after_edit) << "the edit is still in";
  EXPECT_LT(after_remesh, 0.9 * before);
  // Each welded vertex belongs to one material: none shows the file's white (red 0.725) now.
  for (const glm::vec3& surface : remeshed->surface) EXPECT_GT(std::abs(surface.x - 0.725f), 1e-4f);
}

// A floor of cells x cells grey quads (2 cells^2 triangles, facing +y) with no light, written
// as a .gltf and its .bin under the test's temporary folder: a scene slow to load and light.
// Bumpy, its sky takes longest (a hemicube per patch); flat, the form factors' set-up (the near
// field's search for coincident faces among so many coplanar triangles).
std::filesystem::path write_dense_floor(const std::string& name, int cells, bool flat = false) {
  const std::filesystem::path folder = std::filesystem::path(::testing::TempDir()) / "dense";
  std::filesystem::create_directories(folder);
  std::vector<float> positions;
  for (int i = 0; i <= cells; ++i) {
    for (int j = 0; j <= cells; ++j) {
      const float height = flat ? 0.0f : 0.01f * float((i * 7 + j * 13) % 5);
      positions.insert(positions.end(), {float(i) / cells, height, float(j) / cells});
    }
  }
  std::vector<std::uint32_t> indices;
  auto at = [&](int i, int j) { return std::uint32_t(i * (cells + 1) + j); };
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      indices.insert(indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      indices.insert(indices.end(), {at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  }
  const std::size_t position_bytes = positions.size() * sizeof(float);
  const std::size_t index_bytes = indices.size() * sizeof(std::uint32_t);
  {
    std::ofstream bin(folder / (name + ".bin"), std::ios::binary);
    bin.write(reinterpret_cast<const char*>(positions.data()), std::streamsize(position_bytes));
    bin.write(reinterpret_cast<const char*>(indices.data()), std::streamsize(index_bytes));
  }
  std::ofstream gltf(folder / (name + ".gltf"));
  gltf << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
    "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1]}}],
    "buffers": [{"uri": ")"
       << name << R"(.bin", "byteLength": )" << position_bytes + index_bytes << R"(}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": )"
       << position_bytes << R"(, "target": 34962},
                    {"buffer": 0, "byteOffset": )"
       << position_bytes << R"(, "byteLength": )" << index_bytes << R"(, "target": 34963}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": )"
       << positions.size() / 3 << R"(, "type": "VEC3", "min": [0, 0, 0], "max": [1, )"
       << (flat ? 0.0 : 0.04) << R"(, 1]},
                  {"bufferView": 1, "componentType": 5125, "count": )"
       << indices.size() << R"(, "type": "SCALAR"}]})";
  return folder / (name + ".gltf");
}

// 45,000 triangles: reading and meshing take about 0.05 s, the form factors' set-up 0.15 s and
// the sky (a hemicube for each of its patches) some 20 s on llvmpipe.
constexpr int kDenseCells = 150;

bool under_the_sky(const rad::app::SolverSnapshot& s) {
  return s.phase == "sky";
}

// Under ThreadSanitizer the worker's own code runs 10 to 30 times slower (meshing this floor:
// 0.08 s, 1.0 s with TSan); Mesa's, which draws the hemicubes, does not.
#if defined(__SANITIZE_THREAD__)
constexpr double kHalfASecond = 5.0;
#else
constexpr double kHalfASecond = 0.5;
#endif

// Issue 13 item 6: loading shows its phases, and closing the viewer does not wait for it.
TEST(SolverWorker, ClosingDuringALoadReturnsWithinHalfASecond) {
  const auto dense = write_dense_floor("dense_close", kDenseCells);
  double seconds = 0.0;
  std::string phase;
  {
    auto worker = std::make_unique<rad::app::SolverWorker>(worker_context(), coarse());
    worker->open(dense);
    const auto loading = wait_until(*worker, under_the_sky);
    phase = loading->phase;
    EXPECT_EQ(loading->state, rad::app::WorkerState::Loading);
    // Some hemicubes in, the fraction moves on within the phase.
    const auto later = wait_until(*worker, [&](const rad::app::SolverSnapshot& s) {
      return s.phase_fraction > loading->phase_fraction;
    });
    EXPECT_GT(later->phase_fraction, loading->phase_fraction);
    EXPECT_LT(later->phase_fraction, 0.9);
    EXPECT_EQ(later->phase, "sky");
    const auto start = std::chrono::steady_clock::now();
    worker.reset();
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  EXPECT_EQ(phase, "sky");
  EXPECT_LT(seconds, kHalfASecond);
  std::printf("closed during %s in %.3f s\n", phase.c_str(), seconds);
}

TEST(SolverWorker, OpeningAnotherFileCancelsALoadWithinHalfASecond) {
  const auto dense = write_dense_floor("dense_open", kDenseCells);
  rad::app::SolverWorker worker(worker_context(), coarse());
  worker.open(dense);
  std::vector<std::string> phases;
  const auto loading = wait_until(worker, [&](const rad::app::SolverSnapshot& s) {
    if (!s.phase.empty() && (phases.empty() || phases.back() != s.phase)) {
      phases.push_back(s.phase);
    }
    return under_the_sky(s);
  });
  ASSERT_EQ(loading->phase, "sky");
  EXPECT_EQ(phases.front(), "reading");
  EXPECT_EQ(loading->mesh, nullptr) << "nothing shown before the first scene is up";
  const auto start = std::chrono::steady_clock::now();
  worker.open(RADIOSITY_TEST_DATA_DIR "/no_emitter.gltf");
  const auto small = wait_until(worker, [](const rad::app::SolverSnapshot& s) {
    return s.mesh && s.phase.empty() && s.state != rad::app::WorkerState::Loading;
  });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_NE(small->mesh, nullptr) << small->message;
  EXPECT_LT(small->mesh->element_count(), 1000u) << "the small scene, not the dense one";
  EXPECT_LT(seconds, kHalfASecond);
  std::printf("the second file was up %.3f s after it was opened\n", seconds);
}

TEST(SolverWorker, ARebuildThatFailsKeepsThePreviousSolveAndSaysWhy) {
  rad::app::SolverWorker worker(worker_context(), coarse());
  worker.open(RADIOSITY_ASSETS_DIR "/cornell_box.gltf");
  const auto before = wait_for(worker, rad::app::WorkerState::Converged);
  ASSERT_EQ(before->state, rad::app::WorkerState::Converged) << before->message;
  rad::app::SolverSettings settings = coarse();
  settings.hemicube = 8;  // below the hemicube's 16: its constructor throws
  worker.apply(settings);
  worker.flush();
  const auto after = worker.latest();
  EXPECT_NE(after->message.find("kept the solve as it was"), std::string::npos) << after->message;
  EXPECT_NE(after->message.find("16..1024"), std::string::npos) << after->message;
  EXPECT_EQ(after->mesh, before->mesh);
  EXPECT_EQ(after->radiosity, before->radiosity);
  EXPECT_EQ(after->state, rad::app::WorkerState::Converged);
  // And the next valid size rebuilds.
  settings.hemicube = 16;
  worker.apply(settings);
  worker.flush();
  const auto rebuilt = worker.latest();
  EXPECT_EQ(rebuilt->settings.hemicube, 16);
  EXPECT_EQ(rebuilt->message, "");
  EXPECT_EQ(rebuilt->mesh, before->mesh) << "a new hemicube, the same geometry";
  EXPECT_NE(rebuilt->state, rad::app::WorkerState::Unlit);
}

TEST(SolverWorker, ClosingDuringTheFormFactorsSetUpReturnsWithinHalfASecond) {
  // 80,000 coplanar triangles: the near field's set-up takes about 2.5 s on its own.
  const auto flat = write_dense_floor("flat_close", 200, /*flat=*/true);
  double seconds = 0.0;
  double fraction = 0.0;
  {
    auto worker = std::make_unique<rad::app::SolverWorker>(worker_context(), coarse());
    worker->open(flat);
    const auto setting_up = wait_until(
        *worker,
        [](const rad::app::SolverSnapshot& s) {
          return s.phase == "form factors" && s.phase_fraction > 0.2;  // inside the search
        },
        20s);
    ASSERT_EQ(setting_up->phase, "form factors");
    fraction = setting_up->phase_fraction;
    const auto start = std::chrono::steady_clock::now();
    worker.reset();
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  EXPECT_GT(fraction, 0.2);
  EXPECT_LT(fraction, 0.4);
  EXPECT_LT(seconds, kHalfASecond);
  std::printf("closed during the form factors' set-up (at %.2f) in %.3f s\n", fraction, seconds);
}

}  // namespace
