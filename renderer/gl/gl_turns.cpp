#include "renderer/gl/gl_turns.h"

#include "renderer/gl/gl.h"

namespace rad::gl {

void finish_in_turns(const std::function<void()>& between_waits) {
  if (!between_waits) return;
  constexpr GLuint64 kWaitNanoseconds = 2'000'000;
  GLsync done = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  glFlush();  // the fence must reach the driver, or no wait would ever see it signalled
  while (glClientWaitSync(done, 0, kWaitNanoseconds) == GL_TIMEOUT_EXPIRED) between_waits();
  glDeleteSync(done);
}

}  // namespace rad::gl
