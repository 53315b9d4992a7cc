#include "render/render_command.hpp"

#include <unistd.h>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include "engine/errors.hpp"
#include "render/load_scene.hpp"
#include "render/offscreen_renderer.hpp"
#include "render/render_options.hpp"
#include "render/slab.hpp"

namespace fs = std::filesystem;

namespace densa::render {
namespace {

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

RenderOptions options_from(const RenderCommandArgs& args) {
  RenderOptions o;
  const auto size = parse_size(args.size);
  if (!size)
    throw BadInput(fmt::format(
        "--size '{}': expected WxH, W and H whole numbers of pixels from {} to {}, e.g. 1600x1200",
        args.size, min_image_side, max_image_side));
  std::tie(o.width, o.height) = *size;
  const auto view = parse_view(args.view);
  if (!view) throw BadInput("--view '" + args.view + "': expected xy or iso");
  o.view = *view;
  if (!std::isfinite(args.cap) || args.cap <= 0.0) {
    throw BadInput(fmt::format("--cap {}: must be a positive number", args.cap));
  }
  o.cap = args.cap;
  if (!std::isfinite(args.slab) || args.slab < 0.0) {
    throw BadInput(fmt::format("--slab {}: must be >= 0", args.slab));
  }
  o.slab = args.slab;
  o.particles = args.particles;
  o.scale_width = args.scale_width;
  o.title = args.title;
  return o;
}

// --out names a file (with --movie the stem of the files) in a directory that exists and this
// process may write.
void check_output(const std::string& out, bool movie) {
  if (out.empty()) throw BadInput("--out is required");
  const fs::path path(out);
  std::error_code ec;
  if (fs::is_directory(path, ec) || !path.has_filename()) {
    throw BadInput(fmt::format("--out {}: a directory; give a file name, e.g. {}", out,
                               (path / (movie ? "chains" : "chains.png")).string()));
  }
  const fs::path parent = path.parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    throw BadInput("--out " + out + ": no directory " + parent.string());
  }
  if (::access(parent.empty() ? "." : parent.c_str(), W_OK) != 0) {
    throw BadInput(fmt::format("--out {}: cannot write into {}", out,
                               parent.empty() ? "the current directory" : parent.string()));
  }
}

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string_view rest = path;
  while (!rest.empty()) {
    const auto colon = rest.find(':');
    const std::string dir(rest.substr(0, colon));
    std::error_code ec;
    if (!dir.empty() && fs::is_regular_file(fs::path(dir) / program, ec)) return true;
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  return false;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int render_movie(const RenderCommandArgs& args, const RenderOptions& options) {
  const auto frames = list_scene_frames(args.input);
  std::vector<SceneFrame> chosen;
  for (const SceneFrame& f : frames) {
    const double tol = 1e-9 * (1.0 + std::abs(f.strain));
    if (args.from && f.strain < *args.from - tol) continue;
    if (args.to && f.strain > *args.to + tol) continue;
    chosen.push_back(f);
  }
  if (chosen.empty()) {
    throw InputError(fmt::format("{}: no frames in the strain range {}..{}", args.input,
                                 args.from ? fmt::format("{}", *args.from) : "",
                                 args.to ? fmt::format("{}", *args.to) : ""));
  }
  fs::path stem = args.out;
  if (stem.extension() == ".png") stem.replace_extension();
  OffscreenRenderer renderer(options.width, options.height);
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    const ForceChainScene scene = load_scene_file(chosen[k].contacts_file, options.particles);
    const std::string png = fmt::format("{}_{:04d}.png", stem.string(), k);
    renderer.render_png(scene, options, png);
  }
  fmt::print("wrote {} frames {}_0000.png .. {}_{:04d}.png\n", chosen.size(), stem.string(),
             stem.string(), chosen.size() - 1);
  if (on_path("ffmpeg")) {
    const std::string mp4 = stem.string() + ".mp4";
    const std::string command =
        "ffmpeg -y -loglevel error -framerate 10 -i " + shell_quote(stem.string() + "_%04d.png") +
        " -vf 'scale=trunc(iw/2)*2:trunc(ih/2)*2' -pix_fmt yuv420p " + shell_quote(mp4);
    if (std::system(command.c_str()) == 0) {
      fmt::print("wrote {}\n", mp4);
    } else {
      fmt::print(stderr, "densa render: warning: ffmpeg failed, no {} (the PNGs are kept)\n", mp4);
    }
  } else {
    fmt::print(stderr, "densa render: ffmpeg not on PATH, no MP4 (the PNG frames are written)\n");
  }
  return 0;
}

}  // namespace

std::optional<std::pair<int, int>> parse_size(std::string_view text) {
  const auto x = text.find_first_of("xX");
  if (x == std::string_view::npos) return std::nullopt;
  auto parse = [](std::string_view s) -> std::optional<int> {
    int v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || v < min_image_side || v > max_image_side)
      return std::nullopt;
    return v;
  };
  const auto w = parse(text.substr(0, x));
  const auto h = parse(text.substr(x + 1));
  if (!w || !h) return std::nullopt;
  return std::pair{*w, *h};
}

int run_render_command(const RenderCommandArgs& args) {
  try {
    const RenderOptions options = options_from(args);
    check_output(args.out, args.movie);
    if (args.movie) {
      if (args.frame || args.strain)
        throw BadInput("--movie takes --from/--to, not --frame/--strain");
      return render_movie(args, options);
    }
    if (args.frame && *args.frame < 0) {
      throw BadInput(fmt::format("--frame {}: must be >= 0", *args.frame));
    }
    FrameSelection selection;
    if (args.frame) selection.index = static_cast<std::size_t>(*args.frame);
    selection.strain = args.strain;
    const ForceChainScene scene = load_scene(args.input, selection, options.particles);
    OffscreenRenderer renderer(options.width, options.height);
    renderer.render_png(scene, options, args.out);
    const std::size_t drawn = segments_in_slab(scene, options.slab);
    if (options.slab > 0.0) {
      fmt::print("wrote {} ({} of {} contact segments, those in the slab of {:g}; strain {:g})\n",
                 args.out, drawn, scene.segments.size(), options.slab, scene.strain);
    } else {
      fmt::print("wrote {} ({} contact segments, strain {:g})\n", args.out, drawn, scene.strain);
    }
    return 0;
  } catch (const BadInput& e) {
    fmt::print(stderr, "densa render: {}\n", e.what());
    return 2;
  } catch (const InputError& e) {
    fmt::print(stderr, "densa render: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "densa render: {}\n", e.what());
    return 1;
  }
}

void register_render_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RenderCommandArgs>();
  auto frame = std::make_shared<long>(0);
  auto strain = std::make_shared<double>(0.0);
  auto from = std::make_shared<double>(0.0);
  auto to = std::make_shared<double>(0.0);

  CLI::App* sub =
      app.add_subcommand("render", "Draw a force-chain picture (PNG) of a run's output");
  sub->add_option("input", args->input, "Run directory, contacts .pvd or contacts_NNNNNN.vtu")
      ->required();
  auto* frame_opt =
      sub->add_option("--frame", *frame, "Frame position in contacts.pvd (0-based; default: last)");
  auto* strain_opt = sub->add_option("--strain", *strain, "Use the frame nearest this strain");
  frame_opt->excludes(strain_opt);
  sub->add_option("--out,-o", args->out, "Output PNG (with --movie: the stem of X_0000.png ...)")
      ->required();
  sub->add_option("--cap", args->cap, "Top of the |F_c| colour scale; larger forces get its colour")
      ->capture_default_str();
  sub->add_option("--view", args->view, "Camera: xy (flow-gradient plane) or iso")
      ->capture_default_str();
  sub->add_option("--slab", args->slab, "Only contacts with midpoint z within T/2 of L/2 (0: all)");
  sub->add_flag("--particles", args->particles, "Draw the particles (reduced spheres)");
  sub->add_flag("--scale-width", args->scale_width, "Chain thickness grows with the force");
  sub->add_option("--size", args->size, "Image size WxH")->capture_default_str();
  sub->add_option("--title", args->title, "Title line (default: parameters and strain)");
  auto* movie_opt = sub->add_flag(
      "--movie", args->movie,
      "Every frame in [--from, --to] as X_0000.png ..., and X.mp4 if ffmpeg is on PATH");
  auto* from_opt = sub->add_option("--from", *from, "Movie: first strain");
  auto* to_opt = sub->add_option("--to", *to, "Movie: last strain");
  movie_opt->excludes(frame_opt)->excludes(strain_opt);

  sub->callback(
      [args, frame, strain, from, to, frame_opt, strain_opt, from_opt, to_opt, &exit_code] {
        RenderCommandArgs a = *args;
        if (frame_opt->count() > 0) a.frame = *frame;
        if (strain_opt->count() > 0) a.strain = *strain;
        if (from_opt->count() > 0) a.from = *from;
        if (to_opt->count() > 0) a.to = *to;
        exit_code = run_render_command(a);
      });
}

}  // namespace densa::render
