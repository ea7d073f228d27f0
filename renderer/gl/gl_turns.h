#pragma once
// For a caller that shares the driver with another thread's context and serialises their GL
// work (the viewer's driver lock): sections of GL work it runs under its lock, and a wait for the
// rasteriser that hands the turn on. The renderer knows nothing of the lock itself.

#include <cstddef>
#include <functional>

namespace rad::gl {

// Runs a piece of GL work: at once, or under the caller's lock. Long set-up that needs no GL (a
// culling hierarchy, a BVH for rays) is kept outside it.
using GlSection = std::function<void(const std::function<void()>& work)>;

// `work` through `section`, or at once where the section is empty.
inline void run_gl(const GlSection& section, const std::function<void()>& work) {
  if (section) {
    section(work);
  } else {
    work();
  }
}

// Triangles a draw takes when a caller lets another thread draw between draws: about 3 ms of
// llvmpipe's binning on 2 cores, or 5 to 10 ms for the viewer's worker, which runs at a lower
// priority than the window's thread (solver_worker.cpp). A frame waits for at most one such draw.
inline constexpr std::size_t kTrianglesPerTurn = std::size_t{1} << 14;

// Draws `triangles` indexed triangles from `first_triangle` of the bound element buffer (32-bit
// indices): in one draw where `between_draws` is empty, else `per_draw` (at least 1) at a time,
// calling `between_draws` between them.
void draw_triangles_in_turns(std::size_t first_triangle, std::size_t triangles,
                             std::size_t per_draw, const std::function<void()>& between_draws);

// A read-back waits for the rasteriser to finish everything submitted before it, which on a
// software driver is most of the work (tens of milliseconds a hemicube batch on a large scene).
// This waits for it first, calling `between_waits` every couple of milliseconds until it is
// done (where another thread may draw in its own context, as between draws). Returns at once
// when `between_waits` is empty: the read-back then waits.
void finish_in_turns(const std::function<void()>& between_waits);

}  // namespace rad::gl
