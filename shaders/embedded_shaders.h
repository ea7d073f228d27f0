#pragma once
// The GLSL sources from shaders/, compiled into the binary by scripts/embed_shaders.cmake.

#include <optional>
#include <string_view>

namespace rad::gl {

// The source of the shader file `name` (for example "display.frag"), or nullopt if none.
std::optional<std::string_view> embedded_shader(std::string_view name);

}  // namespace rad::gl
