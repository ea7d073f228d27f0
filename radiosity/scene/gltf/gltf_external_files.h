#pragma once
// The files a glTF file names (buffers and images by URI) are read through these callbacks, not
// tinygltf's own: only regular files inside the scene's folder, found relative to the scene file
// alone. tinygltf's defaults also search the current directory, expand `~` and environment
// variables in the path, follow `..` and absolute paths anywhere, and open FIFOs (which block)
// and folders.

#include <filesystem>
#include <optional>
#include <string>

#include <tiny_gltf.h>

namespace rad::gltf {

class ExternalFiles {
 public:
  // `scene_file` is the glTF file whose URIs are read; `anywhere` lifts the folder bound (the
  // other checks stay).
  ExternalFiles(const std::filesystem::path& scene_file, bool anywhere);
  ExternalFiles(const ExternalFiles&) = delete;
  ExternalFiles& operator=(const ExternalFiles&) = delete;

  // For tinygltf::TinyGLTF::SetFsCallbacks; valid while this object lives.
  tinygltf::FsCallbacks callbacks();
  // Why a URI was turned away, for the message when tinygltf then reports it missing; empty if
  // none was.
  const std::string& refusal() const { return refusal_; }

 private:
  static bool exists(const std::string& path, void* self);
  static std::string expand(const std::string& path, void* self);
  static bool read(std::vector<unsigned char>* out, std::string* error, const std::string& path,
                   void* self);
  static bool write(std::string* error, const std::string& path,
                    const std::vector<unsigned char>& bytes, void* self);
  // The file `path` names, resolved (links followed, `..` taken out), if it may be read.
  std::optional<std::filesystem::path> allowed(const std::string& path);

  std::filesystem::path folder_;  // the scene file's, canonical
  bool anywhere_;
  std::string refusal_;
};

}  // namespace rad::gltf
