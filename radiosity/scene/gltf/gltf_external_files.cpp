#include "radiosity/scene/gltf/gltf_external_files.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <system_error>

#include "radiosity/scene/gltf/gltf_reading.h"

namespace rad::gltf {

namespace {

// Whether `path` (canonical) lies in `folder` (canonical) or below it.
bool inside(const std::filesystem::path& path, const std::filesystem::path& folder) {
  auto p = path.begin();
  for (auto f = folder.begin(); f != folder.end(); ++f, ++p) {
    if (p == path.end() || *p != *f) return false;
  }
  return true;
}

}  // namespace

ExternalFiles::ExternalFiles(const std::filesystem::path& scene_file, bool anywhere)
    : anywhere_(anywhere) {
  std::error_code error;
  const std::filesystem::path parent = scene_file.parent_path();
  folder_ = std::filesystem::weakly_canonical(parent.empty() ? "." : parent, error);
  uri_prefix_ = joined(parent.string(), "");
}

tinygltf::FsCallbacks ExternalFiles::callbacks() {
  return tinygltf::FsCallbacks{&ExternalFiles::exists, &ExternalFiles::expand, &ExternalFiles::read,
                               &ExternalFiles::write, this};
}

std::optional<std::filesystem::path> ExternalFiles::allowed(const std::string& path) {
  // tinygltf tries the scene's folder joined with the (percent-decoded) URI, then the current
  // directory: only the first is the scene's.
  std::filesystem::path candidate(path);
  std::string_view uri = path;
  if (uri.starts_with(uri_prefix_)) uri.remove_prefix(uri_prefix_.size());
  if (uri.starts_with("file:")) {
    // file:///an/absolute/path (file:/path, file://localhost/path): a path anywhere, which
    // glTF's relative URIs are not; read only when allowed.
    if (!anywhere_) {
      if (refusal_.empty()) {
        refusal_ = "names the file URI " + std::string(uri) +
                   ", which is not read (glTF's URIs are relative to the file; "
                   "--allow-outside-files reads it anyway)";
      }
      return std::nullopt;
    }
    std::string_view local = uri.substr(5);
    if (local.starts_with("//")) {
      local.remove_prefix(2);
      local.remove_prefix(std::min(local.find('/'), local.size()));  // the host, if any
    }
    candidate = std::filesystem::path(std::string(local));
  }
  std::error_code error;
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(candidate, error);
  if (error) return std::nullopt;
  if (!anywhere_ && !inside(resolved, folder_)) {
    if (refusal_.empty() && std::filesystem::exists(resolved, error)) {
      refusal_ = "names the file " + resolved.string() +
                 ", which is outside the scene's folder and is not read (a URI is relative to "
                 "the glTF file; --allow-outside-files reads it anyway)";
    }
    return std::nullopt;
  }
  const std::filesystem::file_status status = std::filesystem::status(resolved, error);
  if (error || !std::filesystem::exists(status)) return std::nullopt;
  if (!std::filesystem::is_regular_file(status)) {
    if (refusal_.empty()) {
      refusal_ = "names " + resolved.string() +
                 ", which is not a regular file (a folder, a FIFO or a device) and is not read";
    }
    return std::nullopt;
  }
  return resolved;
}

bool ExternalFiles::exists(const std::string& path, void* self) {
  auto* files = static_cast<ExternalFiles*>(self);
  return files->deferred_.count(path) != 0 || files->allowed(path).has_value();
}

std::string ExternalFiles::expand(const std::string& path, void*) {
  return path;  // no `~`, no environment variables: a URI is a path relative to the file
}

bool ExternalFiles::read(std::vector<unsigned char>* out, std::string* error,
                         const std::string& path, void* self) {
  auto* files = static_cast<ExternalFiles*>(self);
  if (files->deferred_.count(path) != 0) {
    // tinygltf refuses an empty image; the placeholder only has to reach the image callback.
    out->assign(1, 0);
    files->last_deferred_ = path;
    return true;
  }
  if (files->read_now(path, *out)) return true;
  if (error) *error = "not read";
  return false;
}

bool ExternalFiles::read_now(const std::string& path, std::vector<unsigned char>& out) {
  // Checked again here: the callbacks may be called in another order by a later tinygltf.
  const std::optional<std::filesystem::path> file = allowed(path);
  if (!file) return false;
  std::ifstream stream(*file, std::ios::binary);
  if (!stream) return false;
  out.assign(std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>());
  return !stream.bad();
}

bool ExternalFiles::write(std::string* error, const std::string&, const std::vector<unsigned char>&,
                          void*) {
  if (error) *error = "loading writes no file";
  return false;
}

}  // namespace rad::gltf
