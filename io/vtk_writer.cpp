// VtkSeriesWriter: the three .vtu series of one run directory and their .pvd collections.
#include "io/vtk_writer.hpp"

#include <algorithm>
#include <charconv>
#include <system_error>

#include <fmt/format.h>

namespace densa::io {

namespace {

// NNNNNN of "KIND_NNNNNN.vtu", or -1 if `file` is not named that way.
int file_index(const std::string& file, const std::string& kind) {
  const std::string prefix = kind + "_";
  const std::string suffix = ".vtu";
  if (file.size() <= prefix.size() + suffix.size() || file.rfind(prefix, 0) != 0 ||
      file.compare(file.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return -1;
  }
  const char* begin = file.data() + prefix.size();
  const char* end = file.data() + file.size() - suffix.size();
  int index = -1;
  const auto [ptr, ec] = std::from_chars(begin, end, index);
  if (ec != std::errc() || ptr != end || index < 0) return -1;
  return index;
}

// Opens the collection `kind`.pvd in `dir`, drops the entries after `strain`, deletes their
// files (only plain names inside `dir`), rewrites it, and returns the next free index.
int resume_collection(PvdCollection& collection, const std::filesystem::path& dir,
                      const std::string& kind, double strain) {
  collection = PvdCollection::load(dir / (kind + ".pvd"));
  for (const PvdEntry& stale : collection.drop_after(strain)) {
    const std::filesystem::path name(stale.file);
    if (name.has_filename() && name == name.filename()) {
      std::error_code ec;
      std::filesystem::remove(dir / name, ec);  // best effort: it is overwritten or orphaned
    }
  }
  collection.save();
  int next = static_cast<int>(collection.entries().size());
  for (const PvdEntry& e : collection.entries())
    next = std::max(next, file_index(e.file, kind) + 1);
  return next;
}

}  // namespace

VtkSeriesWriter::VtkSeriesWriter(std::filesystem::path dir, bool include_lubrication_pairs)
    : dir_(std::move(dir)),
      include_lubrication_pairs_(include_lubrication_pairs),
      particles_(dir_ / "particles.pvd"),
      contacts_(dir_ / "contacts.pvd"),
      box_(dir_ / "box.pvd") {
  std::filesystem::create_directories(dir_);
}

void VtkSeriesWriter::open_for_resume(double strain) {
  // The three series advance together; if a kill fell between the .pvd updates they can
  // differ by one entry, so continue after the furthest one.
  next_index_ = std::max({resume_collection(particles_, dir_, "particles", strain),
                          resume_collection(contacts_, dir_, "contacts", strain),
                          resume_collection(box_, dir_, "box", strain)});
}

std::string VtkSeriesWriter::file_name(const std::string& kind, int index) {
  return fmt::format("{}_{:06d}.vtu", kind, index);
}

void VtkSeriesWriter::write(const Frame& frame) {
  const std::string particles = file_name("particles", next_index_);
  const std::string contacts = file_name("contacts", next_index_);
  const std::string box = file_name("box", next_index_);
  // All three files first, then the collections: a failure leaves the .pvd files unchanged.
  write_particles_vtu(frame, dir_ / particles);
  write_contacts_vtu(frame, dir_ / contacts, include_lubrication_pairs_);
  write_box_vtu(frame, dir_ / box);
  particles_.append(frame.strain, particles);
  contacts_.append(frame.strain, contacts);
  box_.append(frame.strain, box);
  ++next_index_;
}

}  // namespace densa::io
