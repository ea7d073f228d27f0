#include "renderer/hemicube/item_buffer.h"

#include <algorithm>
#include <string>

#include "renderer/gl/gl_context.h"

namespace rad::gl {

ItemVertices item_vertices(std::span<const glm::vec3> welded,
                           std::span<const std::array<std::uint32_t, 3>> elements) {
  ItemVertices vertices;
  vertices.positions.assign(welded.begin(), welded.end());
  vertices.items.assign(welded.size(), 0);
  vertices.corners.resize(elements.size());
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const std::array<std::uint32_t, 3>& corners = elements[e];
    int own = 0;
    while (own < 3 && vertices.items[corners[own]] != 0) ++own;
    std::uint32_t vertex = 0;
    if (own < 3) {
      vertex = corners[own];
    } else {
      own = 0;
      vertex = static_cast<std::uint32_t>(vertices.positions.size());
      vertices.positions.push_back(welded[corners[0]]);
      vertices.items.push_back(0);
    }
    vertices.items[vertex] = static_cast<std::uint32_t>(e + 1);
    vertices.corners[e] = {corners[(own + 1) % 3], corners[(own + 2) % 3], vertex};
  }
  return vertices;
}

ItemGeometry::ItemGeometry(const ItemVertices& vertices, std::span<const std::uint32_t> indices) {
  const std::size_t count = std::max<std::size_t>(1, vertices.positions.size());
  glCreateBuffers(1, &positions_);
  glNamedBufferStorage(positions_, count * sizeof(glm::vec3), vertices.positions.data(), 0);
  glCreateBuffers(1, &items_);
  glNamedBufferStorage(items_, count * sizeof(std::uint32_t), vertices.items.data(), 0);
  glCreateBuffers(1, &indices_);
  if (!indices.empty()) {
    glNamedBufferStorage(indices_, indices.size() * sizeof(std::uint32_t), indices.data(), 0);
  }
  glCreateVertexArrays(1, &vertex_array_);
  glVertexArrayVertexBuffer(vertex_array_, 0, positions_, 0, sizeof(glm::vec3));
  glVertexArrayElementBuffer(vertex_array_, indices_);
  glEnableVertexArrayAttrib(vertex_array_, 0);
  glVertexArrayAttribFormat(vertex_array_, 0, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vertex_array_, 0, 0);
  glVertexArrayVertexBuffer(vertex_array_, 1, items_, 0, sizeof(std::uint32_t));
  glEnableVertexArrayAttrib(vertex_array_, 1);
  glVertexArrayAttribIFormat(vertex_array_, 1, 1, GL_UNSIGNED_INT, 0);
  glVertexArrayAttribBinding(vertex_array_, 1, 1);
}

ItemGeometry::~ItemGeometry() {
  glDeleteVertexArrays(1, &vertex_array_);
  const GLuint buffers[] = {positions_, items_, indices_};
  glDeleteBuffers(3, buffers);
}

ItemBuffer::ItemBuffer(int width, int height, std::string_view user)
    : width_(width), height_(height) {
  glCreateTextures(GL_TEXTURE_2D, 1, &items_);
  glTextureStorage2D(items_, 1, GL_R32UI, width, height);
  glCreateTextures(GL_TEXTURE_2D, 1, &depth_);
  glTextureStorage2D(depth_, 1, GL_DEPTH_COMPONENT32F, width, height);
  glTextureParameteri(depth_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(depth_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glCreateFramebuffers(1, &framebuffer_);
  glNamedFramebufferTexture(framebuffer_, GL_COLOR_ATTACHMENT0, items_, 0);
  glNamedFramebufferTexture(framebuffer_, GL_DEPTH_ATTACHMENT, depth_, 0);
  if (glCheckNamedFramebufferStatus(framebuffer_, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    glDeleteFramebuffers(1, &framebuffer_);
    const GLuint textures[] = {items_, depth_};
    glDeleteTextures(2, textures);
    throw GlError(std::string(user) +
                  ": the R32UI item buffer with a float depth buffer is not supported by this GL "
                  "driver");
  }
}

void ItemBuffer::bind_and_clear() const {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glDisable(GL_SCISSOR_TEST);
  const GLuint no_item = 0;
  const GLfloat farthest = 0.0f;
  glClearBufferuiv(GL_COLOR, 0, &no_item);
  glClearBufferfv(GL_DEPTH, 0, &farthest);
}

ItemBuffer::~ItemBuffer() {
  glDeleteFramebuffers(1, &framebuffer_);
  const GLuint textures[] = {items_, depth_};
  glDeleteTextures(2, textures);
}

}  // namespace rad::gl
