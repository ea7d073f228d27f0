#pragma once
// One headless OSMesa context for all the GL tests of a test binary.

#include <memory>

#include "renderer/gl/gl_context.h"

namespace rad::test {

inline gl::Context& shared_gl_context() {
  static std::unique_ptr<gl::Context> context = gl::create_osmesa_context();
  context->make_current();
  return *context;
}

}  // namespace rad::test
