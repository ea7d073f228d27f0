#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "radiosity/scene/gltf/gltf_reading.h"

namespace rad::gltf {

namespace {

// Where an accessor's elements lie once every range is checked. `first` is null for an accessor
// without a buffer view, whose elements glTF defines as all zeros.
struct CheckedAccessor {
  const tinygltf::Accessor* accessor = nullptr;
  const unsigned char* first = nullptr;
  std::size_t stride = 0;
  int components = 0;
};

std::string describe_accessor(int index, const std::string& role) {
  return "accessor " + std::to_string(index) + " (" + role + ")";
}

std::string component_name(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return "signed byte";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return "unsigned byte";
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return "signed short";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return "unsigned short";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return "unsigned int";
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return "float";
    default:
      return "component type " + std::to_string(component_type);
  }
}

std::string layout_name(const tinygltf::Accessor& accessor) {
  const int components =
      tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type));
  const std::string kind = components == 1 ? "SCALAR" : "VEC" + std::to_string(components);
  return (accessor.normalized ? "normalized " : "") + component_name(accessor.componentType) + " " +
         kind;
}

// Checks that `count` elements of `element_size` bytes, `stride` apart from `offset`, lie inside
// buffer view `view`; returns the first. `user` names the reader for messages.
const unsigned char* checked_elements(const GltfFile& file, int view, std::size_t offset,
                                      std::size_t stride, std::size_t element_size,
                                      std::size_t count, const std::string& user) {
  const std::span<const unsigned char> bytes = checked_buffer_view(file, view, user);
  // In double, the end cannot wrap around the way a size_t product can for a forged count.
  const double end = static_cast<double>(offset) +
                     static_cast<double>(stride) * (static_cast<double>(count) - 1.0) +
                     static_cast<double>(element_size);
  if (end > static_cast<double>(bytes.size())) {
    std::ostringstream text;
    text << user << " reads bytes " << offset << ".."
         << (end < 1e19 ? std::to_string(static_cast<std::uint64_t>(end)) : std::string("2^64+"))
         << " but its bufferView " << view << " holds only " << bytes.size()
         << " bytes; re-export the file";
    file.refuse(text.str());
  }
  return bytes.data() + offset;
}

CheckedAccessor check_accessor(const GltfFile& file, int index, const std::string& role) {
  const auto& accessors = file.model.accessors;
  if (index < 0 || static_cast<std::size_t>(index) >= accessors.size()) {
    file.refuse(describe_accessor(index, role) + " does not exist (the file has " +
                std::to_string(accessors.size()) + " accessors); re-export the file");
  }
  const tinygltf::Accessor& accessor = accessors[static_cast<std::size_t>(index)];
  const int component_size =
      tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(accessor.componentType));
  const int components =
      tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type));
  if (component_size <= 0 || components <= 0) {
    file.refuse(describe_accessor(index, role) + " has an unknown componentType or type; " +
                "re-export the file");
  }
  CheckedAccessor checked{&accessor, nullptr, 0, components};
  // Without a buffer view nothing bounds the count, and a forged one would exhaust memory.
  constexpr std::size_t kMostZeroElements = std::size_t{1} << 24;
  if (accessor.bufferView < 0 && accessor.count > kMostZeroElements) {
    file.refuse(describe_accessor(index, role) + " has no bufferView but claims " +
                std::to_string(accessor.count) + " elements; re-export the file");
  }
  if (accessor.bufferView < 0 || accessor.count == 0) return checked;

  const std::string user = describe_accessor(index, role);
  const std::size_t element_size = static_cast<std::size_t>(component_size) * components;
  // Interleaved attributes share one view; byteStride says how far apart one vertex's are.
  const std::size_t declared_stride =
      accessor.bufferView < static_cast<int>(file.model.bufferViews.size())
          ? file.model.bufferViews[static_cast<std::size_t>(accessor.bufferView)].byteStride
          : 0;
  checked.stride = declared_stride != 0 ? declared_stride : element_size;
  if (checked.stride < element_size) {
    file.refuse(user + " has elements of " + std::to_string(element_size) +
                " bytes but its bufferView " + std::to_string(accessor.bufferView) +
                " has byteStride " + std::to_string(checked.stride) + "; re-export the file");
  }
  checked.first = checked_elements(file, accessor.bufferView, accessor.byteOffset, checked.stride,
                                   element_size, accessor.count, user);
  return checked;
}

template <typename T>
double load(const unsigned char* bytes) {
  T value;
  std::memcpy(&value, bytes, sizeof value);  // glTF data need not be aligned for this machine
  return static_cast<double>(value);
}

// One component stored at `bytes`, scaled to [0, 1] or [-1, 1] when `normalized`.
double decode(const unsigned char* bytes, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return load<float>(bytes);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? load<std::uint8_t>(bytes) / 255.0 : load<std::uint8_t>(bytes);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return normalized ? load<std::uint16_t>(bytes) / 65535.0 : load<std::uint16_t>(bytes);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return load<std::uint32_t>(bytes);
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return normalized ? std::max(load<std::int8_t>(bytes) / 127.0, -1.0)
                        : load<std::int8_t>(bytes);
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return normalized ? std::max(load<std::int16_t>(bytes) / 32767.0, -1.0)
                        : load<std::int16_t>(bytes);
    default:
      return 0.0;
  }
}

// Replaces the elements a sparse accessor names by its substitutes, in `values` (count x
// components, already holding the base: the buffer view's elements or zeros).
void apply_sparse(const GltfFile& file, const CheckedAccessor& checked, const std::string& user,
                  std::vector<double>& values) {
  const tinygltf::Accessor& accessor = *checked.accessor;
  const auto& sparse = accessor.sparse;
  if (sparse.count <= 0 || static_cast<std::size_t>(sparse.count) > accessor.count) {
    file.refuse(user + " is sparse with " + std::to_string(sparse.count) + " substitutions for " +
                std::to_string(accessor.count) + " elements; re-export the file");
  }
  const auto count = static_cast<std::size_t>(sparse.count);
  const int index_type = sparse.indices.componentType;
  if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
      index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
    file.refuse(user + " has sparse indices of " + component_name(index_type) +
                ", but they must be unsigned byte, short or int; re-export the file");
  }
  const auto index_size = static_cast<std::size_t>(
      tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(index_type)));
  const unsigned char* indices = checked_elements(
      file, sparse.indices.bufferView, static_cast<std::size_t>(sparse.indices.byteOffset),
      index_size, index_size, count, user + " sparse indices");
  const auto component_size = static_cast<std::size_t>(
      tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(accessor.componentType)));
  const std::size_t element_size = component_size * static_cast<std::size_t>(checked.components);
  const unsigned char* substitutes = checked_elements(
      file, sparse.values.bufferView, static_cast<std::size_t>(sparse.values.byteOffset),
      element_size, element_size, count, user + " sparse values");
  double previous = -1.0;
  for (std::size_t s = 0; s < count; ++s) {
    const double target = decode(indices + s * index_size, index_type, false);
    // glTF requires strictly increasing indices; a repeat or a step back means a damaged file.
    if (target >= static_cast<double>(accessor.count) || target <= previous) {
      file.refuse(user + " has sparse index " + std::to_string(static_cast<std::uint64_t>(target)) +
                  " at position " + std::to_string(s) + ", not increasing or not below its " +
                  std::to_string(accessor.count) + " elements; re-export the file");
    }
    previous = target;
    const auto element = static_cast<std::size_t>(target);
    for (int c = 0; c < checked.components; ++c) {
      values[element * checked.components + c] =
          decode(substitutes + s * element_size + c * component_size, accessor.componentType,
                 accessor.normalized);
    }
  }
}

// Every component of every element, in order (count x components values), sparse
// substitutions applied.
std::vector<double> dense_values(const GltfFile& file, const CheckedAccessor& checked,
                                 const std::string& user) {
  const tinygltf::Accessor& accessor = *checked.accessor;
  const auto components = static_cast<std::size_t>(checked.components);
  std::vector<double> values(accessor.count * components, 0.0);
  if (checked.first != nullptr) {
    const auto component_size = static_cast<std::size_t>(
        tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(accessor.componentType)));
    for (std::size_t i = 0; i < accessor.count; ++i) {
      for (std::size_t c = 0; c < components; ++c) {
        values[i * components + c] = decode(checked.first + i * checked.stride + c * component_size,
                                            accessor.componentType, accessor.normalized);
      }
    }
  }
  if (accessor.sparse.isSparse) apply_sparse(file, checked, user, values);
  return values;
}

bool is_small_integer(int component_type) {
  return component_type == TINYGLTF_COMPONENT_TYPE_BYTE ||
         component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
         component_type == TINYGLTF_COMPONENT_TYPE_SHORT ||
         component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
}

}  // namespace

std::span<const unsigned char> checked_buffer_view(const GltfFile& file, int view,
                                                   const std::string& user) {
  const auto& views = file.model.bufferViews;
  if (view < 0 || static_cast<std::size_t>(view) >= views.size()) {
    file.refuse(user + " refers to bufferView " + std::to_string(view) +
                ", which does not exist; re-export the file");
  }
  const tinygltf::BufferView& buffer_view = views[static_cast<std::size_t>(view)];
  const auto& buffers = file.model.buffers;
  if (buffer_view.buffer < 0 || static_cast<std::size_t>(buffer_view.buffer) >= buffers.size()) {
    file.refuse("bufferView " + std::to_string(view) + " (used by " + user + ") refers to buffer " +
                std::to_string(buffer_view.buffer) + ", which does not exist; re-export the file");
  }
  const std::vector<unsigned char>& data =
      buffers[static_cast<std::size_t>(buffer_view.buffer)].data;
  if (buffer_view.byteOffset > data.size() ||
      buffer_view.byteLength > data.size() - buffer_view.byteOffset) {
    file.refuse("bufferView " + std::to_string(view) + " (used by " + user + ") spans bytes " +
                std::to_string(buffer_view.byteOffset) + ".." +
                std::to_string(buffer_view.byteOffset + buffer_view.byteLength) + " but buffer " +
                std::to_string(buffer_view.buffer) + " holds only " + std::to_string(data.size()) +
                " bytes; re-export the file");
  }
  return {data.data() + buffer_view.byteOffset, buffer_view.byteLength};
}

std::vector<glm::dvec3> read_positions(const GltfFile& file, int accessor,
                                       const std::string& role) {
  const CheckedAccessor checked = check_accessor(file, accessor, role);
  const std::string user = describe_accessor(accessor, role);
  // KHR_mesh_quantization allows (normalized or not) byte and short positions: the node's
  // transform then scales them back, which the loader applies anyway.
  const int type = checked.accessor->componentType;
  if (!(type == TINYGLTF_COMPONENT_TYPE_FLOAT && !checked.accessor->normalized) &&
      !is_small_integer(type)) {
    file.refuse(user + " holds " + layout_name(*checked.accessor) +
                " but positions must be float, or byte or short (KHR_mesh_quantization); "
                "re-export the file");
  }
  if (checked.components != 3) {
    file.refuse(user + " holds " + layout_name(*checked.accessor) +
                " but positions must be VEC3; re-export the file");
  }
  const std::vector<double> values = dense_values(file, checked, user);
  std::vector<glm::dvec3> positions(checked.accessor->count);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    positions[i] = {values[3 * i], values[3 * i + 1], values[3 * i + 2]};
    if (!std::isfinite(positions[i].x + positions[i].y + positions[i].z)) {
      const bool nan =
          std::isnan(positions[i].x) || std::isnan(positions[i].y) || std::isnan(positions[i].z);
      file.refuse(user + " holds " + (nan ? "a NaN" : "an infinite") + " coordinate at vertex " +
                  std::to_string(i) + "; fix the mesh in the modelling tool and re-export");
    }
  }
  return positions;
}

std::vector<glm::dvec2> read_texcoords(const GltfFile& file, int accessor,
                                       const std::string& role) {
  const CheckedAccessor checked = check_accessor(file, accessor, role);
  const std::string user = describe_accessor(accessor, role);
  const int type = checked.accessor->componentType;
  const bool allowed = (type == TINYGLTF_COMPONENT_TYPE_FLOAT && !checked.accessor->normalized) ||
                       is_small_integer(type);
  if (!allowed || checked.components != 2) {
    file.refuse(user + " holds " + layout_name(*checked.accessor) +
                " but texture coordinates must be float, byte or short VEC2; re-export the file");
  }
  const std::vector<double> values = dense_values(file, checked, user);
  std::vector<glm::dvec2> uvs(checked.accessor->count);
  for (std::size_t i = 0; i < uvs.size(); ++i) {
    uvs[i] = {values[2 * i], values[2 * i + 1]};
    if (!std::isfinite(uvs[i].x + uvs[i].y)) {
      file.refuse(user + " holds a NaN or infinite value at vertex " + std::to_string(i) +
                  "; fix the UVs in the modelling tool and re-export");
    }
  }
  return uvs;
}

std::vector<glm::dvec4> read_colors(const GltfFile& file, int accessor, const std::string& role) {
  const CheckedAccessor checked = check_accessor(file, accessor, role);
  const std::string user = describe_accessor(accessor, role);
  const int type = checked.accessor->componentType;
  const bool allowed =
      (type == TINYGLTF_COMPONENT_TYPE_FLOAT && !checked.accessor->normalized) ||
      (checked.accessor->normalized && (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                        type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT));
  if (!allowed || (checked.components != 3 && checked.components != 4)) {
    file.refuse(user + " holds " + layout_name(*checked.accessor) +
                " but vertex colours must be float or normalized unsigned byte/short VEC3 or "
                "VEC4; re-export the file");
  }
  const std::vector<double> values = dense_values(file, checked, user);
  const auto components = static_cast<std::size_t>(checked.components);
  std::vector<glm::dvec4> colors(checked.accessor->count);
  for (std::size_t i = 0; i < colors.size(); ++i) {
    const double* v = &values[i * components];
    colors[i] = {v[0], v[1], v[2], components == 4 ? v[3] : 1.0};
    // A colour outside [0, 1] would make a reflectance that adds energy; glTF forbids it.
    for (int c = 0; c < 4; ++c) {
      if (!(colors[i][c] >= 0.0 && colors[i][c] <= 1.0 + 1e-6)) {
        file.refuse(user + " holds " + std::to_string(colors[i][c]) + " at vertex " +
                    std::to_string(i) + ", outside [0, 1]; fix the vertex colours and re-export");
      }
    }
    colors[i] = glm::clamp(colors[i], 0.0, 1.0);
  }
  return colors;
}

std::vector<std::uint32_t> read_indices(const GltfFile& file, int accessor, const std::string& role,
                                        std::size_t vertex_count) {
  const CheckedAccessor checked = check_accessor(file, accessor, role);
  const std::string user = describe_accessor(accessor, role);
  const int type = checked.accessor->componentType;
  if (checked.components != 1 || checked.accessor->normalized ||
      (type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
       type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
       type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
    file.refuse(user + " holds " + layout_name(*checked.accessor) +
                " but indices must be unsigned byte, short or int SCALAR; re-export the file");
  }
  const std::vector<double> values = dense_values(file, checked, user);
  std::vector<std::uint32_t> indices(values.size());
  for (std::size_t i = 0; i < indices.size(); ++i) {
    if (values[i] >= static_cast<double>(vertex_count)) {
      file.refuse(user + " holds index " + std::to_string(static_cast<std::uint64_t>(values[i])) +
                  " at position " + std::to_string(i) + " but the primitive has only " +
                  std::to_string(vertex_count) + " vertices; re-export the file");
    }
    indices[i] = static_cast<std::uint32_t>(values[i]);
  }
  return indices;
}

}  // namespace rad::gltf
