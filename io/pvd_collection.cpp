#include "io/pvd_collection.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include <fmt/format.h>

#include "engine/errors.hpp"

namespace densa::io {

namespace {

bool is_space(char ch) { return std::isspace(static_cast<unsigned char>(ch)) != 0; }

std::string decode_entities(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s[k] != '&') {
      out += s[k];
      continue;
    }
    static constexpr std::pair<std::string_view, char> entities[] = {
        {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
    bool matched = false;
    for (const auto& [name, ch] : entities) {
      if (s.substr(k, name.size()) == name) {
        out += ch;
        k += name.size() - 1;
        matched = true;
        break;
      }
    }
    if (!matched) out += '&';
  }
  return out;
}

std::string encode_entities(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

// `text` without <!-- ... --> comments.
std::string strip_comments(std::string_view text) {
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t open = text.find("<!--", pos);
    if (open == std::string_view::npos) break;
    out.append(text.substr(pos, open - pos));
    const std::size_t close = text.find("-->", open + 4);
    if (close == std::string_view::npos) return out;
    pos = close + 3;
  }
  out.append(text.substr(pos));
  return out;
}

// The attribute `name` of the tag body `tag` (the text between "<DataSet" and ">").
std::optional<std::string> attribute(std::string_view tag, std::string_view name) {
  std::size_t k = 0;
  while (k < tag.size()) {
    while (k < tag.size() && (is_space(tag[k]) || tag[k] == '/')) ++k;
    const std::size_t name_begin = k;
    while (k < tag.size() && tag[k] != '=' && !is_space(tag[k])) ++k;
    const std::string_view key = tag.substr(name_begin, k - name_begin);
    while (k < tag.size() && is_space(tag[k])) ++k;
    if (k >= tag.size() || tag[k] != '=') return std::nullopt;  // malformed
    ++k;
    while (k < tag.size() && is_space(tag[k])) ++k;
    if (k >= tag.size() || (tag[k] != '"' && tag[k] != '\'')) return std::nullopt;
    const char quote = tag[k++];
    const std::size_t value_end = tag.find(quote, k);
    if (value_end == std::string_view::npos) return std::nullopt;
    if (key == name) return decode_entities(tag.substr(k, value_end - k));
    k = value_end + 1;
  }
  return std::nullopt;
}

std::optional<double> parse_double(const std::string& s) {
  const char* begin = s.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (end == begin || errno == ERANGE || !std::isfinite(value)) return std::nullopt;
  while (*end != '\0' && is_space(*end)) ++end;
  if (*end != '\0') return std::nullopt;
  return value;
}

void write_text_atomically(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    const std::string reason = ec.message();
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + path.string() + ": " +
                             reason);
  }
}

}  // namespace

std::vector<PvdEntry> parse_pvd(std::string_view raw, const std::string& source) {
  const std::string text = strip_comments(raw);
  if (text.find("<Collection") == std::string::npos) {
    throw InputError(source + ": not a ParaView collection (no <Collection> element)");
  }
  std::vector<PvdEntry> entries;
  std::size_t pos = 0;
  while ((pos = text.find("<DataSet", pos)) != std::string::npos) {
    const std::size_t begin = pos + 8;
    if (begin < text.size() && !is_space(text[begin]) && text[begin] != '/' && text[begin] != '>') {
      pos = begin;  // some other element whose name starts with DataSet
      continue;
    }
    const std::size_t end = text.find('>', begin);
    if (end == std::string::npos) throw InputError(source + ": unterminated <DataSet");
    const std::string_view tag = std::string_view(text).substr(begin, end - begin);
    // Line number for the message: count newlines before the tag.
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n');
    const auto where = source + ":" + std::to_string(line);
    const std::optional<std::string> timestep = attribute(tag, "timestep");
    const std::optional<std::string> file = attribute(tag, "file");
    if (!timestep || !file || file->empty()) {
      throw InputError(where + ": <DataSet> needs timestep and file attributes");
    }
    const std::optional<double> value = parse_double(*timestep);
    if (!value) throw InputError(where + ": timestep \"" + *timestep + "\" is not a number");
    entries.push_back({*value, *file});
    pos = end + 1;
  }
  return entries;
}

std::string format_pvd(const std::vector<PvdEntry>& entries) {
  const char* byte_order = std::endian::native == std::endian::big ? "BigEndian" : "LittleEndian";
  std::string out = fmt::format(
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"{}\">\n"
      "  <Collection>\n",
      byte_order);
  for (const PvdEntry& e : entries) {
    out += fmt::format("    <DataSet timestep=\"{:.12g}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                       e.timestep, encode_entities(e.file));
  }
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

PvdCollection::PvdCollection(std::filesystem::path path) : path_(std::move(path)) {}

PvdCollection PvdCollection::load(const std::filesystem::path& path) {
  PvdCollection collection(path);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return collection;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError("cannot read " + path.string());
  collection.entries_ = parse_pvd(text.str(), path.string());
  return collection;
}

std::vector<PvdEntry> PvdCollection::drop_after(double strain) {
  const double limit = strain + 1e-9 * std::max(1.0, std::abs(strain));
  std::vector<PvdEntry> kept, dropped;
  for (PvdEntry& e : entries_) (e.timestep > limit ? dropped : kept).push_back(std::move(e));
  entries_ = std::move(kept);
  return dropped;
}

void PvdCollection::append(double timestep, std::string file) {
  entries_.push_back({timestep, std::move(file)});
  try {
    save();
  } catch (...) {
    entries_.pop_back();  // keep memory and disk in step
    throw;
  }
}

void PvdCollection::save() const { write_text_atomically(path_, format_pvd(entries_)); }

}  // namespace densa::io
