#pragma once
// The files a glTF file names (buffers and images by URI) are read through these callbacks, not
// tinygltf's own: only regular files inside the scene's folder, found relative to the scene file
// alone. tinygltf's defaults also search the current directory, expand `~` and environment
// variables in the path, follow `..` and absolute paths anywhere, and open FIFOs (which block)
// and folders.

#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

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

  // The image files at `paths` (as tinygltf names them: the scene's folder joined with the
  // percent-decoded URI) are not opened while tinygltf parses: exists() answers yes without
  // looking and read() hands back a one-byte placeholder, so that only the images a material of
  // the scene uses are ever opened, by read_now(), when they are decoded.
  void defer(std::set<std::string> paths) { deferred_ = std::move(paths); }
  // The path the last read() stood in for with a placeholder, once; empty when it read a file.
  std::string take_deferred() { return std::exchange(last_deferred_, {}); }
  // Reads `path` with the checks read() applies; false (and refusal() says why, where the file
  // exists but may not be read) when it is not read.
  bool read_now(const std::string& path, std::vector<unsigned char>& out);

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
  std::string uri_prefix_;        // what tinygltf puts before each URI: joined(its folder, "")
  bool anywhere_;
  std::string refusal_;
  std::set<std::string> deferred_;
  std::string last_deferred_;
};

}  // namespace rad::gltf
