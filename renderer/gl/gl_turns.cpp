#include "renderer/gl/gl_turns.h"

#include <algorithm>
#include <cstdint>

#include "renderer/gl/gl.h"

namespace rad::gl {

void draw_triangles_in_turns(std::size_t first_triangle, std::size_t triangles,
                             std::size_t per_draw, const std::function<void()>& between_draws) {
  const std::size_t step = between_draws ? std::max<std::size_t>(per_draw, 1) : triangles;
  for (std::size_t drawn = 0; drawn < triangles; drawn += step) {
    if (drawn > 0) between_draws();
    glDrawElements(
        GL_TRIANGLES, static_cast<GLsizei>(3 * std::min(step, triangles - drawn)), GL_UNSIGNED_INT,
        reinterpret_cast<const void*>(3 * (first_triangle + drawn) * sizeof(std::uint32_t)));
  }
}

void finish_in_turns(const std::function<void()>& between_waits) {
  if (!between_waits) return;
  constexpr GLuint64 kWaitNanoseconds = 2'000'000;
  GLsync done = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  glFlush();  // the fence must reach the driver, or no wait would ever see it signalled
  while (glClientWaitSync(done, 0, kWaitNanoseconds) == GL_TIMEOUT_EXPIRED) between_waits();
  glDeleteSync(done);
}

}  // namespace rad::gl
