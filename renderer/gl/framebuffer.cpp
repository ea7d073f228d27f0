#include "renderer/gl/framebuffer.h"

#include <cstring>
#include <string>

#include "renderer/gl/gl_context.h"

namespace rad::gl {
namespace {

GLuint make_renderbuffer(GLenum format, int width, int height, int samples) {
  GLuint renderbuffer = 0;
  glCreateRenderbuffers(1, &renderbuffer);
  if (samples > 1) {
    glNamedRenderbufferStorageMultisample(renderbuffer, samples, format, width, height);
  } else {
    glNamedRenderbufferStorage(renderbuffer, format, width, height);
  }
  return renderbuffer;
}

void check_complete(GLuint fbo) {
  const GLenum status = glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw GlError("framebuffer incomplete (status " + std::to_string(status) + ")");
  }
}

}  // namespace

Framebuffer::Framebuffer(int width, int height, int samples)
    : width_(width), height_(height), samples_(samples) {
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (width <= 0 || height <= 0 || width > max_size || height > max_size) {
    throw GlError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                  " is outside 1.." + std::to_string(max_size) + " for this GL driver");
  }
  glCreateFramebuffers(1, &draw_fbo_);
  color_ = make_renderbuffer(GL_RGBA8, width, height, samples);
  depth_ = make_renderbuffer(GL_DEPTH_COMPONENT32F, width, height, samples);
  glNamedFramebufferRenderbuffer(draw_fbo_, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  glNamedFramebufferRenderbuffer(draw_fbo_, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  check_complete(draw_fbo_);
  if (samples > 1) {
    glCreateFramebuffers(1, &resolve_fbo_);
    resolve_color_ = make_renderbuffer(GL_RGBA8, width, height, 1);
    glNamedFramebufferRenderbuffer(resolve_fbo_, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                   resolve_color_);
    check_complete(resolve_fbo_);
  }
}

Framebuffer::~Framebuffer() {
  const GLuint framebuffers[] = {draw_fbo_, resolve_fbo_};
  const GLuint renderbuffers[] = {color_, depth_, resolve_color_};
  glDeleteFramebuffers(2, framebuffers);
  glDeleteRenderbuffers(3, renderbuffers);
}

void Framebuffer::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
  glViewport(0, 0, width_, height_);
}

void Framebuffer::blit_to_window() const {
  glBlitNamedFramebuffer(draw_fbo_, 0, 0, 0, width_, height_, 0, 0, width_, height_,
                         GL_COLOR_BUFFER_BIT, GL_NEAREST);
}

std::vector<std::uint8_t> Framebuffer::read_rgba() const {
  GLuint source = draw_fbo_;
  if (samples_ > 1) {
    glBlitNamedFramebuffer(draw_fbo_, resolve_fbo_, 0, 0, width_, height_, 0, 0, width_, height_,
                           GL_COLOR_BUFFER_BIT, GL_NEAREST);
    source = resolve_fbo_;
  }
  const std::size_t row = static_cast<std::size_t>(width_) * 4;
  std::vector<std::uint8_t> bottom_up(row * height_);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, source);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  std::vector<std::uint8_t> top_down(bottom_up.size());
  for (int y = 0; y < height_; ++y) {
    std::memcpy(&top_down[y * row], &bottom_up[(height_ - 1 - y) * row], row);
  }
  return top_down;
}

}  // namespace rad::gl
