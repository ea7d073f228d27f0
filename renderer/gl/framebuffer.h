#pragma once
// An off-screen colour + depth target: the display pass draws here (optionally multisampled) and
// the pixels are read back for PNG snapshots. Headless contexts have no default framebuffer.

#include <cstdint>
#include <vector>

#include "renderer/gl/gl.h"

namespace rad::gl {

class Framebuffer {
 public:
  // samples > 1 renders multisampled and resolves on read_rgba().
  Framebuffer(int width, int height, int samples = 1);
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  void bind() const;  // binds for drawing and sets the viewport
  int width() const { return width_; }
  int height() const { return height_; }
  // RGBA8 pixels, top row first (as image files store them).
  std::vector<std::uint8_t> read_rgba() const;
  // Copies (resolving samples) the colour into the window's framebuffer, same size.
  void blit_to_window() const;

 private:
  int width_;
  int height_;
  int samples_;
  GLuint draw_fbo_ = 0;
  GLuint color_ = 0;
  GLuint depth_ = 0;
  GLuint resolve_fbo_ = 0;  // only when multisampled
  GLuint resolve_color_ = 0;
};

}  // namespace rad::gl
