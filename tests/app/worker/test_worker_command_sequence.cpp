// The viewer's worker driven through a long random sequence of the commands the panel sends
// (open a good file or a bad one, sky on and off, hemicube size and per-shot resolution, element
// sizes, material edits, reset, step, run, pause), with a fixed seed. After each command the
// newest snapshot must hold its invariants (vertex arrays sized to the mesh, a state that
// matches what is held, a scene once opened never lost); after each flush (SolverWorker::flush,
// after each open and at random one command in 16) also the settings and the sky last asked for,
// and no build left half done. Tiny scenes, coarse meshes and small hemicubes keep each command
// cheap. CTest runs it as is (label gl) and built with ThreadSanitizer (label tsan), where
// RADIOSITY_COMMANDS shortens it.
#include <cmath>
#include <cstdlib>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/worker/driver_lock.h"
#include "app/worker/solver_worker.h"
#include "renderer/gl/gl_context.h"

namespace {

using rad::app::SolverSnapshot;
using rad::app::WorkerState;

std::unique_ptr<rad::gl::Context> worker_context() {
  auto context = rad::gl::create_osmesa_context();
  context->release_current();
  return context;
}

struct GoodFile {
  const char* path;
  bool opens_under_the_sky;  // no emission and no light in the file
};

const GoodFile kGoodFiles[] = {
    {RADIOSITY_TEST_DATA_DIR "/small_room.gltf", false},
    {RADIOSITY_TEST_DATA_DIR "/no_emitter.gltf", true},
    {RADIOSITY_TEST_DATA_DIR "/lights.gltf", false},
};
const char* const kBadFiles[] = {
    RADIOSITY_TEST_DATA_DIR "/bad/malformed_json.gltf",
    RADIOSITY_TEST_DATA_DIR "/bad/missing_buffer.gltf",
    RADIOSITY_TEST_DATA_DIR "/bad/nan_position.gltf",
    RADIOSITY_TEST_DATA_DIR "/bad/no_triangles.gltf",
    RADIOSITY_TEST_DATA_DIR "/no_such_file.gltf",
};

bool finite(const std::vector<glm::vec3>& values) {
  for (const glm::vec3& v : values) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) return false;
  }
  return true;
}

// What the test expects of the worker as of its last flush.
struct Expected {
  rad::app::SolverSettings settings;
  std::optional<glm::dvec3> sky;
  bool opened = false;  // a good file has been opened
};

// What holds of every snapshot, whenever it was taken.
void check_any(const SolverSnapshot& s, bool seen_a_mesh, int command) {
  SCOPED_TRACE("after command " + std::to_string(command) + ": " + s.message);
  if (!s.phase.empty()) {
    EXPECT_EQ(s.state, WorkerState::Loading);
  }
  if (seen_a_mesh) {
    ASSERT_NE(s.mesh, nullptr) << "a scene once opened is never lost";
  }
  if (!s.mesh) {
    EXPECT_TRUE(s.radiosity.empty() && s.surface.empty());
    EXPECT_TRUE(s.state == WorkerState::Loading || s.state == WorkerState::Failed);
    return;
  }
  ASSERT_NE(s.scene, nullptr);
  EXPECT_NE(s.state, WorkerState::Failed);
  const std::size_t vertices = s.mesh->vertex_count();
  ASSERT_GT(vertices, 0u);
  ASSERT_EQ(s.radiosity.size(), vertices);
  ASSERT_EQ(s.radiosity_with_ambient.size(), vertices);
  ASSERT_EQ(s.unshot.size(), vertices);
  ASSERT_EQ(s.surface.size(), vertices);
  EXPECT_TRUE(finite(s.radiosity) && finite(s.unshot) && finite(s.surface));
  EXPECT_EQ(s.history.size(), s.history_seconds.size());
  EXPECT_LE(s.new_hemicubes, s.hemicubes);
  if (s.last_shooter >= 0) {
    EXPECT_LT(std::size_t(s.last_shooter), s.mesh->patch_count());
  }
}

// And of a snapshot taken once every command posted has been carried out.
void check_settled(const SolverSnapshot& s, const Expected& expected, int command) {
  SCOPED_TRACE("after command " + std::to_string(command) + " (flushed): " + s.message);
  EXPECT_TRUE(s.phase.empty()) << "a build left under way: " << s.phase;
  EXPECT_NE(s.state, WorkerState::Loading);
  EXPECT_EQ(s.settings.hemicube, expected.settings.hemicube);
  EXPECT_EQ(s.settings.adaptive_resolution, expected.settings.adaptive_resolution);
  EXPECT_EQ(s.settings.max_edge, expected.settings.max_edge);
  EXPECT_EQ(s.sky, expected.sky);
  EXPECT_EQ(s.mesh != nullptr, expected.opened);
}

int command_count() {
  const char* text = std::getenv("RADIOSITY_COMMANDS");
  return text ? std::atoi(text) : 10000;
}

enum Kind {
  kOpen,
  kOpenBad,
  kSky,
  kHemicube,
  kEdge,
  kMaterial,
  kReset,
  kStep,
  kRun,
  kPause,
  kKinds
};
// Per hundred commands. Those that rebuild (open, hemicube, edge) are rarer: each compiles the
// hemicube's shaders, tens of milliseconds on llvmpipe.
const int kWeights[kKinds] = {4, 4, 8, 4, 4, 16, 12, 16, 16, 16};

TEST(SolverWorkerSequence, TenThousandRandomCommandsLeaveAValidSnapshotAfterEach) {
  Expected expected;
  expected.settings.max_edge = 0.0;  // the scenes' default: 1/16 of the diagonal
  expected.settings.patch_max_edge = 0.0;
  expected.settings.hemicube = 16;
  expected.settings.stop_unshot = 1e-2;
  expected.settings.max_shots = 6;  // a solve soon stops, so a flush seldom waits for shots
  // The driver lock on, as the viewer has it on llvmpipe: a command that took it twice would
  // hang here.
  rad::app::DriverLock::configure_for("llvmpipe");
  rad::app::SolverWorker worker(worker_context(), expected.settings);
  std::mt19937 random(13);  // fixed: a failure replays
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(random); };
  auto uniform = [&](double low, double high) {
    return std::uniform_real_distribution<double>(low, high)(random);
  };
  std::discrete_distribution<int> kinds(std::begin(kWeights), std::end(kWeights));
  const double edges[] = {0.0, 0.5, 0.8, 1.5};
  const int hemicubes[] = {16, 64};  // 64: weak shots at 32 with adaptive_resolution
  std::uint64_t generation = 0;
  bool seen_a_mesh = false;
  int counts[kKinds] = {};
  int flushes = 0;
  const int commands = command_count();
  for (int command = 0; command < commands; ++command) {
    const int kind = kinds(random);
    ++counts[kind];
    switch (kind) {
      case kOpen: {
        const GoodFile& file = kGoodFiles[pick(3)];
        worker.open(file.path);
        expected.opened = true;
        expected.sky = file.opens_under_the_sky ? std::optional(glm::dvec3(1.0)) : std::nullopt;
        break;
      }
      case kOpenBad:
        worker.open(kBadFiles[pick(5)]);
        break;
      case kSky:
        expected.sky = pick(2) ? std::optional(glm::dvec3(uniform(0.0, 2.0))) : std::nullopt;
        worker.set_sky(expected.sky);
        break;
      case kHemicube:
        expected.settings.hemicube = hemicubes[pick(2)];
        expected.settings.adaptive_resolution = pick(2) != 0;
        worker.apply(expected.settings);
        break;
      case kEdge:
        expected.settings.max_edge = edges[pick(4)];
        worker.apply(expected.settings);
        break;
      case kMaterial:  // material 3 is past the end of every file here: refused
        worker.set_material(std::uint32_t(pick(4)), glm::dvec3(uniform(0.0, 1.2)),
                            pick(3) ? glm::dvec3(0.0) : glm::dvec3(uniform(0.0, 3.0)));
        break;
      case kReset:
        worker.reset();
        break;
      case kStep:
        worker.step(std::uint64_t(1 + pick(5)));
        break;
      case kRun:
        worker.run();
        break;
      case kPause:
        worker.pause();
        break;
    }
    // Now and then the test waits for the worker, so that both a backlog of commands and each
    // one carried out on its own are seen. It always waits after an open: one posted before
    // the last is done cancels it (test_solver_worker.cpp checks that), which would make what
    // the test expects depend on timing.
    const bool settle =
        kind == kOpen || kind == kOpenBad || pick(16) == 0 || command + 1 == commands;
    if (settle) {
      worker.flush();
      ++flushes;
    }
    const auto snapshot = worker.latest();
    ASSERT_NE(snapshot, nullptr);
    ASSERT_GE(snapshot->generation, generation) << "snapshots only move forward";
    if (settle) {
      ASSERT_GT(snapshot->generation, generation) << "a flush publishes";
    }
    generation = snapshot->generation;
    check_any(*snapshot, seen_a_mesh, command);
    if (settle) check_settled(*snapshot, expected, command);
    seen_a_mesh |= snapshot->mesh != nullptr;
    if (::testing::Test::HasFailure()) return;  // the first failure is the one to read
  }
  for (int kind = 0; kind < kKinds; ++kind) {
    EXPECT_GT(counts[kind], commands * kWeights[kind] / 200) << "kind " << kind;
  }
  EXPECT_GT(flushes, commands / 32);
  EXPECT_TRUE(seen_a_mesh);
}

}  // namespace
