// Shader compile errors point at shaders/FILE:LINE, whichever driver wrote the log.
#include <gtest/gtest.h>

#include "renderer/gl/gl_context.h"
#include "renderer/gl/shader_program.h"

namespace {

TEST(ShaderLog, MesaLinesBecomeFileLineColumn) {
  const std::string log =
      "0:12(5): error: `colour' undeclared\n0:14(1): warning: unused variable\n";
  EXPECT_EQ(rad::gl::format_shader_log("display.frag", log),
            "shaders/display.frag:12:5: error: `colour' undeclared\n"
            "shaders/display.frag:14:1: warning: unused variable");
}

TEST(ShaderLog, NvidiaLinesBecomeFileLine) {
  EXPECT_EQ(rad::gl::format_shader_log("hemicube.vert", "0(7) : error C1008: undefined variable"),
            "shaders/hemicube.vert:7: error C1008: undefined variable");
}

TEST(ShaderLog, AnythingElseIsKeptAndNamed) {
  EXPECT_EQ(rad::gl::format_shader_log("a.comp", "something odd"), "shaders/a.comp: something odd");
  EXPECT_EQ(rad::gl::format_shader_log("a.comp", ""),
            "shaders/a.comp: failed to compile (the driver gave no log)");
}

TEST(ShaderLog, AMissingShaderIsNamed) {
  auto context = rad::gl::create_osmesa_context();
  try {
    rad::gl::ShaderProgram program({"display.vert", "no_such.frag"});
    FAIL() << "a missing shader must not link";
  } catch (const rad::gl::GlError& error) {
    EXPECT_NE(std::string(error.what()).find("shaders/no_such.frag"), std::string::npos)
        << error.what();
  }
}

}  // namespace
