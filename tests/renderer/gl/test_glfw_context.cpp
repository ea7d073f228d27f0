// The GLFW contexts the viewer uses, under a real X server (CTest runs this under xvfb-run):
// a window, and a hidden context sharing its objects that another thread makes current.
#include <thread>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include "renderer/gl/gl.h"
#include "renderer/gl/gl_context.h"

namespace {

class GlfwContextTest : public testing::Test {
 protected:
  // CTest starts this under xvfb-run, so a display is always there.
  void SetUp() override { ASSERT_TRUE(glfwInit()) << "GLFW found no display"; }
  void TearDown() override { glfwTerminate(); }
};

TEST_F(GlfwContextTest, WindowAndSharedWorkerContext) {
  rad::gl::GlfwContext window("radiosity test", 64, 48, /*visible=*/false);
  EXPECT_EQ(window.backend(), "glfw");
  EXPECT_NE(rad::gl::Context::describe_current().find("OpenGL"), std::string::npos);
  window.release_current();

  rad::gl::GlfwContext worker("radiosity worker", 1, 1, /*visible=*/false, &window);
  worker.release_current();
  // The worker fills a buffer on its own thread; the window's context reads it back.
  GLuint buffer = 0;
  std::thread thread([&] {
    worker.make_current();
    const float values[4] = {1.0f, 2.0f, 3.0f, 4.0f};
    glCreateBuffers(1, &buffer);
    glNamedBufferStorage(buffer, sizeof values, values, 0);
    glFinish();
    worker.release_current();
  });
  thread.join();
  window.make_current();
  float read[4] = {};
  glGetNamedBufferSubData(buffer, 0, sizeof read, read);
  EXPECT_EQ(read[2], 3.0f);
  glDeleteBuffers(1, &buffer);
}

}  // namespace
