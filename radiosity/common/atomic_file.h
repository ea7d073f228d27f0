#pragma once
// Output files are written atomically: the bytes go to a temporary file beside the target, which
// is renamed over it only once complete, so a failure never leaves a half-written file behind.
// A set of outputs (OutputFiles) goes further: all are renamed at the end, or none.
//
// What a target path may be:
//   -                    standard output, written at the end;
//   a new or regular file   replaced atomically (a read-only one is refused);
//   a symbolic link      written through: the link stays, its target is replaced atomically in
//                        the target's own folder;
//   a device or a FIFO   written in place at the end, never replaced (`--log /dev/null` as root
//                        must leave /dev/null a device).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace rad {

// Files written together: each is checked when added, staged in a temporary of a short name
// beside its (resolved) target, and commit() renames them all; if anything fails before that,
// the destructor removes every temporary and every old file stays as it was.
class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();

  // Checks up front that `path` can be written: it resolves to a folder that exists and takes a
  // temporary file, and the target is no folder, no read-only file and no name too long. Throws
  // InputError naming the path.
  void add(const std::filesystem::path& path);
  // Stages the bytes of `path` (added before). Throws InputError naming the path.
  void write(const std::filesystem::path& path, std::string_view bytes);
  // Writes the in-place outputs (stdout, devices, FIFOs), then renames every temporary over its
  // target. Throws InputError naming the path that failed.
  void commit();

 private:
  struct Output {
    std::filesystem::path path;       // as given, for messages
    std::filesystem::path target;     // with symbolic links followed
    std::filesystem::path temporary;  // empty for in-place outputs
    bool in_place = false;            // stdout, a device or a FIFO
    bool staged = false;
    std::string bytes;  // in-place outputs keep theirs until commit()
  };
  Output& find(const std::filesystem::path& path);
  void remove_temporaries();

  std::vector<Output> outputs_;
};

// One file on its own, as an OutputFiles of one.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

// Checks up front that `path` could be written (OutputFiles::add), so a long computation does
// not end in a failed write. Throws InputError naming the path.
void check_writable(const std::filesystem::path& path);

}  // namespace rad
