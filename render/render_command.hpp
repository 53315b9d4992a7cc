// `densa render DIR|FILE.vtu|FILE.pvd --out X.png [options]`: force-chain pictures of a run's
// output (docs/rendering.md). Exit codes: 0 success; 2 bad input (unreadable file, no such
// frame, bad option value), with a message naming the file or option; 1 if rendering itself
// fails (e.g. the OpenGL binding check).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace CLI {
class App;
}

namespace densa::render {

struct RenderCommandArgs {
  std::string input;             // run directory, contacts .pvd or contacts_K.vtu
  std::optional<long> frame;     // position in the collection (0-based); default: last
  std::optional<double> strain;  // or the frame nearest this strain
  std::string out;               // X.png; with `movie`, X_0000.png, X_0001.png, ... and X.mp4
  double cap = 0.5;
  std::string view = "xy";  // xy | iso
  double slab = 0.0;        // 0: off
  bool particles = false;
  bool scale_width = false;
  std::string size = "1600x1200";  // WxH
  bool movie = false;
  std::optional<double> from;  // movie strain range (inclusive); default: everything
  std::optional<double> to;
  std::string title;  // replaces the parameter line + strain
};

// Runs the command; messages go to stderr, the files written to stdout.
int run_render_command(const RenderCommandArgs& args);

// Adds the `render` subcommand with all its options to `app`; its callback stores
// run_render_command's result in `exit_code` (which must outlive app.parse()).
void register_render_command(CLI::App& app, int& exit_code);

// The sides a picture may have, in pixels.
inline constexpr int min_image_side = 16;
inline constexpr int max_image_side = 16384;

// "1600x1200" -> {1600, 1200}; nothing unless both are integers in [min_image_side,
// max_image_side].
std::optional<std::pair<int, int>> parse_size(std::string_view text);

}  // namespace densa::render
