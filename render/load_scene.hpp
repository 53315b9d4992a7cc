// Force-chain scenes from a run's VTK output (docs/rendering.md):
//   DIR            -> DIR/contacts.pvd
//   X.pvd          -> the contacts collection itself
//   contacts_K.vtu -> that file
// Particles come from the sibling particles_K.vtu, the cell from the BoxLength / BoxOffset
// field data (else the sibling box_K.vtu, else the contacts' bounds), the title line from
// DIR/summary.json when present. Errors are densa::InputError naming the file.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "render/scene.hpp"

namespace densa::render {

// Which frame of a collection: by position (0-based) or nearest strain; neither: the last.
struct FrameSelection {
  std::optional<std::size_t> index;
  std::optional<double> strain;
};

// One frame of a contacts collection.
struct SceneFrame {
  double strain = 0.0;
  std::filesystem::path contacts_file;
};

// The frames a DIR, .pvd or .vtu holds (a .vtu is one frame), in collection order.
std::vector<SceneFrame> list_scene_frames(const std::filesystem::path& path);

// Picks one frame; throws densa::InputError when the selection matches none.
SceneFrame select_frame(const std::vector<SceneFrame>& frames, const FrameSelection& selection,
                        const std::string& source);

// Reads one contacts .vtu (and, if `with_particles`, its particles sibling).
ForceChainScene load_scene_file(const std::filesystem::path& contacts_vtu, bool with_particles);

// list_scene_frames + select_frame + load_scene_file.
ForceChainScene load_scene(const std::filesystem::path& path, const FrameSelection& selection = {},
                           bool with_particles = true);

// parameter_label() of a summary.json's `config` (system.phi, active.fraction, active.force,
// active.persistence, contact.friction); "" when the file is missing or unreadable.
std::string summary_label(const std::filesystem::path& summary_json);

}  // namespace densa::render
