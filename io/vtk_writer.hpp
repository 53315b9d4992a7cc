// VTK output for ParaView (README, "Open it in ParaView"; docs/paraview.md): one .vtu writer
// per kind of output and the series facade the run loop uses.
//
//   particles_NNNNNN.vtu  one VTK_VERTEX per particle, point arrays (docs/paraview.md)
//   contacts_NNNNNN.vtu   one VTK_LINE per io::contact_segments segment (a pair across a
//                         periodic / Lees–Edwards boundary is two half-segments), cell arrays
//   box_NNNNNN.vtu        one VTK_HEXAHEDRON: the sheared cell, top face (y = L) shifted by +offset
//   particles.pvd, contacts.pvd, box.pvd   collections with timestep = strain
//
// Every .vtu carries field data TimeValue (= strain), Time, Strain, BoxLength, BoxOffset; is
// appended raw binary, zlib-compressed, UInt64 headers; and is written to NAME.tmp then renamed.
#pragma once

#include <filesystem>
#include <string>

#include "io/frames.hpp"
#include "io/pvd_collection.hpp"

namespace densa::io {

// Each throws std::invalid_argument when the frame's arrays disagree in length and
// std::runtime_error when the file cannot be written.
void write_particles_vtu(const Frame& frame, const std::filesystem::path& file);
void write_contacts_vtu(const Frame& frame, const std::filesystem::path& file,
                        bool include_lubrication_pairs);
void write_box_vtu(const Frame& frame, const std::filesystem::path& file);

// The three series in one output directory, numbered by a running frame counter.
class VtkSeriesWriter {
 public:
  // Creates `dir` if needed. Nothing is read or written until open_for_resume() or write();
  // a fresh run's first write() starts new .pvd files.
  VtkSeriesWriter(std::filesystem::path dir, bool include_lubrication_pairs);

  // For `densa resume`: reads the existing .pvd files (a missing one counts as empty; a
  // malformed one throws densa::InputError), drops the entries with timestep > `strain`
  // (written after the checkpoint, so stale) and deletes their .vtu files, rewrites the
  // collections, and continues numbering after the last kept entry.
  void open_for_resume(double strain);

  // Writes the three .vtu files for `frame` and appends them to the collections.
  void write(const Frame& frame);

  // Frames in the series so far (kept on resume + written since); the next file's NNNNNN.
  int frames_written() const { return next_index_; }

  const std::filesystem::path& directory() const { return dir_; }

  // "particles_000042.vtu" for kind "particles" and index 42.
  static std::string file_name(const std::string& kind, int index);

 private:
  std::filesystem::path dir_;
  bool include_lubrication_pairs_;
  PvdCollection particles_;
  PvdCollection contacts_;
  PvdCollection box_;
  int next_index_ = 0;
};

}  // namespace densa::io
