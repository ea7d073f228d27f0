// How long a user waits in the viewer: the viewer's worker (app/worker/solver_worker.h, on an
// OSMesa context, as the viewer's is without EGL) opens a scene at the default settings, and
// this prints when each phase of the load began, when the first lit picture was published, when
// the sky's remaining passes were done and when the solve stopped (BENCHMARKS.md, "The first
// picture in the viewer"). The window's own work (uploading the colours, drawing) is not in it.
//
//   bench_first_picture SCENE [--stop-unshot F] [--patch-max-edge E] [--timeout SECONDS]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "app/worker/solver_worker.h"
#include "renderer/gl/gl_context.h"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

int usage() {
  std::fprintf(stderr,
               "usage: bench_first_picture SCENE [--stop-unshot F] [--patch-max-edge E] "
               "[--timeout SECONDS]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  rad::app::SolverSettings settings;
  double timeout = 600.0;
  for (int i = 2; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) return usage();
    if (flag == "--stop-unshot") {
      settings.stop_unshot = std::atof(argv[++i]);
    } else if (flag == "--patch-max-edge") {
      settings.patch_max_edge = std::atof(argv[++i]);  // 0: single-level, as the viewer's flag
    } else if (flag == "--timeout") {
      timeout = std::atof(argv[++i]);
    } else {
      return usage();
    }
  }
  auto context = rad::gl::create_osmesa_context();
  context->release_current();
  rad::app::SolverWorker worker(std::move(context), settings);
  const Clock::time_point start = Clock::now();
  worker.open(argv[1]);
  std::string phase;
  bool pictured = false, sky_done = false;
  for (;;) {
    const auto s = worker.latest();
    const double t = seconds_since(start);
    if (s->phase != phase && !s->phase.empty()) {
      std::printf("%8.2f s  %s\n", t, s->phase.c_str());
    }
    phase = s->phase;
    const bool lit =
        s->state == rad::app::WorkerState::Running || s->state == rad::app::WorkerState::Converged;
    if (lit && !pictured) {
      pictured = true;
      std::printf("%8.2f s  first picture (%zu elements, %zu patches; sky passes %d of %d)\n", t,
                  s->mesh->element_count(), s->mesh->patch_count(), s->sky_passes_done,
                  s->sky_passes_total);
    }
    if (pictured && !sky_done && s->sky_passes_total == 0) {
      sky_done = true;
      std::printf("%8.2f s  the sky's passes all done (%llu shots, unshot %.3g)\n", t,
                  static_cast<unsigned long long>(s->shots), s->unshot_fraction);
    }
    if (s->state == rad::app::WorkerState::Failed) {
      std::fprintf(stderr, "bench_first_picture: %s\n", s->message.c_str());
      return 1;
    }
    if (sky_done && s->state == rad::app::WorkerState::Converged) {
      std::printf("%8.2f s  converged to %.3g (%llu shots, %llu hemicubes)\n", t,
                  s->unshot_fraction, static_cast<unsigned long long>(s->shots),
                  static_cast<unsigned long long>(s->hemicubes));
      return 0;
    }
    if (t > timeout) {
      std::printf("%8.2f s  timed out (%llu shots, unshot %.3g)\n", t,
                  static_cast<unsigned long long>(s->shots), s->unshot_fraction);
      return 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}
