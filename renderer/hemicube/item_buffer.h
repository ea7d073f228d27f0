#pragma once
// What every item-buffer pass (the hemicube, the lights' cube and parallel views) draws with:
// the elements' welded vertices in one vertex array, and a render target of element ids (R32UI,
// id + 1 where an element shows, 0 where none does) with a float depth buffer. Both own their
// GL objects; the context must be current when they are made and destroyed.

#include <cstdint>
#include <span>
#include <string_view>

#include <glm/glm.hpp>

#include "renderer/gl/gl.h"

namespace rad::gl {

// The bit set in the item a surface's back writes (shaders/hemicube.frag): the item is otherwise
// the front's. A back blocks what lies behind it; it receives only where its element is
// two-sided (element_mesh.h).
constexpr std::uint32_t kBackFaceBit = 0x80000000u;

class ItemGeometry {
 public:
  // `positions` relative to an origin near the scene. With `indices` empty the index buffer is
  // left for the caller to specify before each draw (glNamedBufferData on index_buffer()).
  ItemGeometry(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices);
  ~ItemGeometry();
  ItemGeometry(const ItemGeometry&) = delete;
  ItemGeometry& operator=(const ItemGeometry&) = delete;

  GLuint vertex_array() const { return vertex_array_; }
  GLuint index_buffer() const { return indices_; }

 private:
  GLuint vertex_array_ = 0;
  GLuint positions_ = 0;
  GLuint indices_ = 0;
};

class ItemBuffer {
 public:
  // Throws GlError, naming `user`, when the driver cannot render to R32UI with float depth.
  ItemBuffer(int width, int height, std::string_view user);
  ~ItemBuffer();
  ItemBuffer(const ItemBuffer&) = delete;
  ItemBuffer& operator=(const ItemBuffer&) = delete;

  GLuint framebuffer() const { return framebuffer_; }
  // For passes that read what an earlier one drew (texelFetch; its filters are NEAREST).
  GLuint depth_texture() const { return depth_; }
  // Binds it as the draw framebuffer, scissor off, and clears it to no item and the farthest
  // depth (0: item passes use reversed Z). It stays bound.
  void bind_and_clear() const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_ = 0, height_ = 0;
  GLuint framebuffer_ = 0;
  GLuint items_ = 0;
  GLuint depth_ = 0;
};

}  // namespace rad::gl
