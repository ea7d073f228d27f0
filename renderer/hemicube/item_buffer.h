#pragma once
// What every item-buffer pass (the hemicube, the lights' cube and parallel views) draws with:
// the elements' vertices in one vertex array, and a render target of element ids (R32UI,
// id + 1 where an element shows, 0 where none does) with a float depth buffer. Both own their
// GL objects; the context must be current when they are made and destroyed.

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "renderer/gl/gl.h"

namespace rad::gl {

// The bit set in the item a surface's back writes (shaders/hemicube.frag): the item is otherwise
// the front's. A back blocks what lies behind it; it receives only where its element is
// two-sided (element_mesh.h).
constexpr std::uint32_t kBackFaceBit = 0x80000000u;

// The vertices an item pass draws. The item shaders write the id that the triangle's provoking
// vertex (GL's default: its last) carries as a flat attribute, not one counted from
// gl_PrimitiveID: on llvmpipe a fragment shader that reads gl_PrimitiveID puts every draw on a
// slower path (a third of a hemicube's time on a million triangles; BENCHMARKS.md). So every
// element needs a vertex of its own to end its corners with. The welded vertices come first,
// unchanged, so that the mesh's own corner indices still draw depths alone; each element takes
// one of its corners that no element before it took, and where all three are taken, a copy of
// its first corner appended after them. A closed mesh has about half as many vertices as
// triangles, so about half of its elements get a copy.
struct ItemVertices {
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> items;  // element + 1 at the vertex an element took, 0 elsewhere
  // Per element: its corners, the taken one last, turned but not reflected (the same front).
  std::vector<std::array<std::uint32_t, 3>> corners;
};

// `welded` relative to an origin near the scene; `elements` index it (counter-clockwise from the
// front, as ElementMesh::element_vertices).
ItemVertices item_vertices(std::span<const glm::vec3> welded,
                           std::span<const std::array<std::uint32_t, 3>> elements);

class ItemGeometry {
 public:
  // Positions at location 0, items at location 1 (shaders/hemicube.vert). With `indices` empty
  // the index buffer is left for the caller to specify before each draw (glNamedBufferData on
  // index_buffer()).
  ItemGeometry(const ItemVertices& vertices, std::span<const std::uint32_t> indices);
  ~ItemGeometry();
  ItemGeometry(const ItemGeometry&) = delete;
  ItemGeometry& operator=(const ItemGeometry&) = delete;

  GLuint vertex_array() const { return vertex_array_; }
  GLuint index_buffer() const { return indices_; }

 private:
  GLuint vertex_array_ = 0;
  GLuint positions_ = 0;
  GLuint items_ = 0;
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
