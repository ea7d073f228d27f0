// libFuzzer harness for the way in from a file: arbitrary bytes through load_gltf, and whatever
// loads through mesh_scene. A refusal (InputError) is the answer bad bytes should get; any other
// exception, a crash, a sanitizer report or a broken invariant of the result is a finding.
//
// The loader reads files, not memory, so each input is written to a work folder of its own
// (one per process: libFuzzer's -jobs and -fork run several), beside copies of the buffers and
// images the seeds reference, so that mutated seeds get past "missing buffer" into the parsing.

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "radiosity/common/errors.h"
#include "radiosity/mesh/element_mesh.h"
#include "radiosity/scene/gltf/gltf_loader.h"

namespace {

namespace fs = std::filesystem;

// Far below the defaults, so that one input costs milliseconds and megabytes whatever its
// header claims; the seeds (a 160 x 160 picture, a few KB of buffers) fit well inside.
rad::LoadOptions fuzz_load_options() {
  rad::LoadOptions options;
  options.max_json_depth = 32;
  options.max_image_pixels = 512 * 512;
  options.max_accessor_bytes = std::uint64_t{4} << 20;
  return options;
}

// mesh_scene's own cap follows the machine's memory, far too many for a fuzzer's iterations. With
// the default max edge (1/16 of the bounding box's diagonal) a triangle makes at most a few hundred
// elements, so bounding the triangles bounds the mesh; larger scenes are loaded but not meshed.
constexpr std::size_t kMaxMeshedTriangles = 512;

// The programs' meshing (app/cli/cli_parsing.cpp's meshing_options without flags): two levels,
// patches twice the element bound, small triangles gathered, so that patch gathering is fuzzed.
rad::MeshingOptions fuzz_meshing_options() {
  rad::MeshingOptions options;
  options.patch_edge_ratio = 2.0;
  options.gather_patches = true;
  return options;
}

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "fuzz_load_gltf: %s\n", what);
  std::abort();
}

// The folder every input is written to, removed at exit (after a crash it is left in $TMPDIR,
// which the CTest run points into the build tree).
class WorkFolder {
 public:
  WorkFolder()
      : path_(fs::temp_directory_path() / ("radiosity-fuzz-" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
    std::error_code error;
    for (const fs::directory_entry& entry :
         fs::directory_iterator(RADIOSITY_FUZZ_SIDE_FILES_DIR, error)) {
      fs::copy_file(entry.path(), path_ / entry.path().filename());
    }
  }
  ~WorkFolder() {
    std::error_code error;
    fs::remove_all(path_, error);
  }
  WorkFolder(const WorkFolder&) = delete;
  WorkFolder& operator=(const WorkFolder&) = delete;

  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

const fs::path& work_folder() {
  static const WorkFolder folder;
  return folder.path();
}

// What load_gltf promises of every Scene it returns, checked so that a silent inconsistency is
// reported here rather than as a crash somewhere downstream.
void check_scene(const rad::Scene& scene) {
  const std::size_t corners = scene.corner_position.size();
  if (corners != 3 * scene.triangle_count()) finding("corners are not 3 per triangle");
  for (const std::uint32_t material : scene.triangle_material) {
    if (material >= scene.materials.size()) finding("triangle material out of range");
  }
  for (const glm::dvec3& position : scene.corner_position) {
    if (!std::isfinite(position.x) || !std::isfinite(position.y) || !std::isfinite(position.z)) {
      finding("a corner position is not finite");
    }
  }
  const auto per_corner_or_empty = [corners](std::size_t size) {
    return size == 0 || size == corners;
  };
  if (!per_corner_or_empty(scene.corner_base_color_uv.size()) ||
      !per_corner_or_empty(scene.corner_emissive_uv.size()) ||
      !per_corner_or_empty(scene.corner_transmission_uv.size()) ||
      !per_corner_or_empty(scene.corner_color.size()) ||
      !per_corner_or_empty(scene.corner_alpha.size())) {
    finding("a per-corner array is neither empty nor one per corner");
  }
  for (const rad::Material& material : scene.materials) {
    for (const int texture :
         {material.base_color_texture, material.emissive_texture, material.transmission_texture}) {
      if (texture < -1 || texture >= static_cast<int>(scene.textures.size())) {
        finding("material texture out of range");
      }
    }
  }
  for (const rad::Texture& texture : scene.textures) {
    if (texture.width <= 0 || texture.height <= 0 ||
        texture.texels.size() !=
            static_cast<std::size_t>(texture.width) * static_cast<std::size_t>(texture.height)) {
      finding("texture size does not match its texels");
    }
  }
}

// The ElementMesh's own invariants (element_mesh.h): every element has a positive finite area
// and corners among the welded vertices; the patches partition the elements.
void check_mesh(const rad::ElementMesh& mesh) {
  const std::size_t elements = mesh.element_count();
  if (mesh.element_vertices.size() != elements || mesh.normal.size() != elements ||
      mesh.element_patch.size() != elements) {
    finding("per-element arrays differ in size");
  }
  for (std::size_t e = 0; e < elements; ++e) {
    if (!(mesh.area[e] > 0.0) || !std::isfinite(mesh.area[e])) finding("element area");
    for (const std::uint32_t vertex : mesh.element_vertices[e]) {
      if (vertex >= mesh.vertex_count()) finding("element vertex out of range");
    }
  }
  if (mesh.patch_first_element.size() != mesh.patch_count() + 1 ||
      mesh.patch_first_element.front() != 0 || mesh.patch_first_element.back() != elements) {
    finding("patches do not partition the elements");
  }
  for (std::size_t p = 0; p < mesh.patch_count(); ++p) {
    const std::uint32_t first = mesh.patch_first_element[p];
    const std::uint32_t end = mesh.patch_first_element[p + 1];
    if (first > end) finding("a patch's elements run backwards");
    for (std::uint32_t e = first; e < end; ++e) {
      if (mesh.element_patch[e] != p) finding("an element's patch is not the run it lies in");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The loader decides between JSON and GLB by the bytes, not the name; the name only differs
  // in messages, and both are exercised: GLB's magic starts with 'g', JSON with '{' or blanks.
  const bool glb = size > 0 && data[0] == 'g';
  const fs::path path = work_folder() / (glb ? "input.glb" : "input.gltf");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) finding("cannot write the input to the work folder");
  }

  rad::Scene scene;
  try {
    scene = rad::load_gltf(path, fuzz_load_options());
  } catch (const rad::InputError&) {
    return 0;
  }
  check_scene(scene);
  if (scene.triangle_count() > kMaxMeshedTriangles) return 0;

  try {
    check_mesh(rad::mesh_scene(scene, fuzz_meshing_options()));
  } catch (const rad::InputError&) {
    // Degenerate or precision-starved geometry is refused by name: the expected outcome.
  }
  return 0;
}
