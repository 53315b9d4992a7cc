// A ParaView .pvd collection: the list of (timestep, file) of one output series, rewritten
// whole (tmp + rename) after each append so it is always a complete, valid file.
//
//   <?xml version="1.0"?>
//   <VTKFile type="Collection" version="0.1" byte_order="LittleEndian">
//     <Collection>
//       <DataSet timestep="0.25" group="" part="0" file="particles_000003.vtu"/>
//     </Collection>
//   </VTKFile>
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace densa::io {

struct PvdEntry {
  double timestep = 0.0;  // the strain
  std::string file;       // relative to the .pvd's directory
};

class PvdCollection {
 public:
  // An empty collection bound to `path`; nothing is read or written.
  explicit PvdCollection(std::filesystem::path path);

  // The collection stored at `path`: empty if there is no such file; throws densa::InputError
  // naming the file if it cannot be read or is not a collection.
  static PvdCollection load(const std::filesystem::path& path);

  // Removes the entries with timestep > `strain` (with a relative tolerance of 1e-9 for the
  // printed precision) and returns them. Does not write.
  std::vector<PvdEntry> drop_after(double strain);

  // Appends an entry and rewrites the file.
  void append(double timestep, std::string file);

  // Writes the collection to path().tmp and renames it to path(). Throws std::runtime_error.
  void save() const;

  const std::vector<PvdEntry>& entries() const { return entries_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::vector<PvdEntry> entries_;
};

// The DataSet entries of a .pvd text, in file order. Attributes may come in any order, with
// single or double quotes and any white space; comments are skipped; XML entities in `file`
// are decoded. Throws densa::InputError (naming `source`) if a DataSet lacks a numeric
// timestep or a file, or if there is no <Collection>.
std::vector<PvdEntry> parse_pvd(std::string_view text, const std::string& source);

// The .pvd text for `entries` (timestep printed with 12 significant digits).
std::string format_pvd(const std::vector<PvdEntry>& entries);

}  // namespace densa::io
