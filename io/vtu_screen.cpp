#include "io/vtu_screen.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "engine/errors.hpp"

namespace densa::io {

namespace {

// The types vtkXMLDataElement accepts (VTK 9.1's own list in its error message).
constexpr std::array<std::string_view, 12> kTypes = {"Int8",    "Int16",   "Int32",  "Int64",
                                                     "UInt8",   "UInt16",  "UInt32", "UInt64",
                                                     "Float32", "Float64", "String", "Bit"};
constexpr double kMaxCount = 268435456.0;  // 2^28 points, cells, tuples or components
constexpr std::uint64_t kMaxBlock = 1ULL << 30;

// The most a compressed byte can expand to: deflate codes a 258-byte match in at least 2 bits
// (zlib's FAQ: 1032:1); an LZ4 sequence adds at most 255 bytes of match per extra byte.
// LZMA has no such bound (0: not checked).
std::uint64_t max_expansion(std::string_view compressor) {
  if (compressor == "vtkZLibDataCompressor") return 1032;
  if (compressor == "vtkLZ4DataCompressor") return 256;
  return 0;
}

struct Attribute {
  std::size_t element;  // position of the element's '<'
  std::string_view tag, name, value;
};

// The name="value" attributes of the XML part (before <AppendedData>), in order, with the name
// of the element they belong to.
std::vector<Attribute> attributes(std::string_view xml) {
  std::vector<Attribute> out;
  for (std::size_t at = 0; (at = xml.find('=', at)) != std::string_view::npos; ++at) {
    std::size_t end = at;
    while (end > 0 && (xml[end - 1] == ' ' || xml[end - 1] == '\t')) --end;
    std::size_t begin = end;
    while (begin > 0 && xml[begin - 1] != ' ' && xml[begin - 1] != '\t' && xml[begin - 1] != '\n' &&
           xml[begin - 1] != '\r' && xml[begin - 1] != '<')
      --begin;
    std::size_t q = at + 1;
    while (q < xml.size() && (xml[q] == ' ' || xml[q] == '\t')) ++q;
    if (q >= xml.size() || (xml[q] != '"' && xml[q] != '\'')) continue;
    const std::size_t close = xml.find(xml[q], q + 1);
    if (close == std::string_view::npos) break;
    const std::size_t open = xml.rfind('<', begin);
    std::string_view tag;
    if (open != std::string_view::npos) {
      tag = xml.substr(open + 1);
      tag = tag.substr(0, tag.find_first_of(" \t\r\n/>"));
    }
    out.push_back({open, tag, xml.substr(begin, end - begin), xml.substr(q + 1, close - q - 1)});
    at = close;
  }
  return out;
}

double number(std::string_view v) {
  const std::string s(v.substr(0, 64));
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  return end == s.c_str() ? 0.0 : x;
}

[[noreturn]] void refuse(const std::string& source, const std::string& why) {
  throw InputError(fmt::format("cannot read {}: {}", source, why));
}

// What the attributes of the XML part say about the appended data, once each is checked.
struct DeclaredArrays {
  std::vector<double> offsets;  // each array's offset into the appended data
  bool wide = false;            // header_type="UInt64"
  bool compressed = false;
  std::string_view compressor;
  std::vector<std::size_t> typed;  // the elements (their '<') of the arrays with a type
};

// What the attributes declare, once each array's type is one VTK knows and each count one VTK
// can allocate.
DeclaredArrays check_attributes(const std::vector<Attribute>& attrs, const std::string& source) {
  DeclaredArrays d;
  for (const auto& [element, tag, name, value] : attrs) {
    if ((tag == "DataArray" || tag == "Array") && name == "type") {
      if (std::find(kTypes.begin(), kTypes.end(), value) == kTypes.end())
        refuse(source, fmt::format("unknown array type \"{}\"", value));
      d.typed.push_back(element);
    }
    if (name.substr(0, 8) == "NumberOf" && !(std::abs(number(value)) <= kMaxCount))
      refuse(source, fmt::format("{}=\"{}\" is out of range", name, value));
    if (name == "offset") d.offsets.push_back(number(value));
    if (name == "header_type") d.wide = value == "UInt64";
    if (name == "compressor") {
      d.compressed = !value.empty();
      d.compressor = value;
    }
  }
  return d;
}

// Every element is a known structural one or a typed array: VTK takes any child of
// FieldData/PointData/CellData as an array and dereferences a null one if it has no type.
// Two arrays of one name in a section: VTK 9.1 creates the first and dereferences a null
// pointer for the second (vtkXMLUnstructuredGridReader::ReadArrayForCells).
void check_elements(std::string_view xml, const std::vector<Attribute>& attrs,
                    const std::vector<std::size_t>& typed, const std::string& source) {
  constexpr std::array<std::string_view, 12> kStructure = {
      "VTKFile", "UnstructuredGrid", "FieldData",      "Piece", "PointData", "CellData", "Points",
      "Cells",   "Collection",       "InformationKey", "Value", "DataSet"};
  std::vector<std::string_view> section_names;
  for (std::size_t at = 0; (at = xml.find('<', at)) != std::string_view::npos; ++at) {
    if (at + 1 >= xml.size() || xml[at + 1] == '/' || xml[at + 1] == '?' || xml[at + 1] == '!')
      continue;
    std::string_view name = xml.substr(at + 1);
    name = name.substr(0, name.find_first_of(" \t\r\n/>"));
    if (std::find(kStructure.begin(), kStructure.end(), name) != kStructure.end()) {
      section_names.clear();
      continue;
    }
    if (name != "DataArray" && name != "Array")
      refuse(source, fmt::format("unexpected element <{}>", name.substr(0, 40)));
    if (std::find(typed.begin(), typed.end(), at) == typed.end())
      refuse(source, "an array has no type");
    for (const auto& a : attrs) {
      if (a.element != at || a.name != "Name") continue;
      if (std::find(section_names.begin(), section_names.end(), a.value) != section_names.end())
        refuse(source,
               fmt::format("two arrays named \"{}\" in one section", a.value.substr(0, 40)));
      section_names.push_back(a.value);
    }
  }
}

// The raw appended data after its '_': words of the header type read from it.
struct AppendedData {
  std::string_view file;
  std::size_t data;     // the first byte after the '_'
  std::uint64_t bytes;  // from there to the end of the file
  std::size_t word;     // 4 or 8 (header_type)
  bool read_word(std::uint64_t at, std::uint64_t& v) const {
    if (at > bytes || word > bytes - at) return false;
    v = 0;
    std::memcpy(&v, file.data() + data + at, word);
    return true;
  }
};

// A compressed array's header at `at`, [blocks, block size, last block size, compressed size of
// each block], of `first` blocks.
void check_compressed_array(const AppendedData& a, std::uint64_t at, std::uint64_t first,
                            std::string_view compressor, const std::string& source) {
  const std::uint64_t bytes = a.bytes, word = a.word;
  std::uint64_t block = 0, last = 0;
  if (first > bytes || !a.read_word(at + word, block) || !a.read_word(at + 2 * word, last)) {
    refuse(source, "an appended array header is truncated or declares too many blocks");
  }
  if (block > kMaxBlock || last > kMaxBlock)
    refuse(source, "an appended array declares a block larger than 1 GiB");
  if (first > 0 && block == 0) refuse(source, "an appended array declares blocks of 0 bytes");
  // An empty array is [0, block size, 0]; no blocks but a last block of data makes VTK read
  // a block table that is not there (SIGSEGV in vtkXMLDataParser::ReadBlock).
  if (first == 0 && last != 0) refuse(source, "an appended array declares data but no blocks");
  // The blocks follow the table: together they fit in the file, and none inflates to more
  // than its compressor can produce. VTK allocates and clears each block's declared size
  // before it inflates it: a 671 MB block from 16 compressed bytes takes 15 s under ASan (a
  // fuzzer timeout: crash-04c3cd80 in fuzz/corpus/vtu, docs/reliability.md #8g).
  const std::uint64_t expansion = max_expansion(compressor);
  std::uint64_t packed = (3 + first) * word;  // the header, then the compressed blocks
  for (std::uint64_t b = 0; b < first; ++b) {
    std::uint64_t size = 0;
    if (!a.read_word(at + (3 + b) * word, size) || size > bytes)
      refuse(source, "an appended array declares a compressed block larger than the file");
    packed += size;
    if (packed > bytes - at)
      refuse(source, "an appended array's compressed blocks run past the end of the file");
    const std::uint64_t inflated = b + 1 == first && last != 0 ? last : block;
    if (expansion != 0 && inflated > expansion * size)
      refuse(source,
             fmt::format("an appended array declares a block of {} bytes from {} compressed "
                         "bytes, more than {} can inflate to",
                         inflated, size, compressor));
  }
}

// The raw appended data from the tag at `appended`: each array's header fits in the file.
void check_appended_data(std::string_view file, std::size_t appended, const DeclaredArrays& d,
                         const std::string& source) {
  // Where VTK's parser puts the data (vtkXMLDataParser::FindAppendedDataPosition): after the
  // tag's '>', past any white space, and past one more byte, whatever it is. densa and
  // ParaView write '_' there. Any other byte means the offsets below are not the ones VTK
  // will read from: a stray "0 " before the '_' shifted every header by two bytes, past this
  // screen, and VTK then took over 10 s on a 4.5 kB file (crash-fb23b9b2, a fuzzer's timeout).
  const std::size_t gt = file.find('>', appended);
  if (gt == std::string_view::npos) return;
  const std::size_t mark = file.find_first_not_of(" \t\n\r\f\v", gt + 1);
  if (mark == std::string_view::npos) return;
  // Only raw appended data is screened (densa and ParaView write raw); base64 is decoded by VTK.
  const std::string_view tag = file.substr(appended, gt - appended);
  if (tag.find("encoding=\"raw\"") == std::string_view::npos &&
      tag.find("encoding='raw'") == std::string_view::npos)
    return;
  if (file[mark] != '_') refuse(source, "the appended data does not start with '_'");
  const AppendedData a{file, mark + 1, file.size() - (mark + 1), d.wide ? 8u : 4u};
  for (double offset : d.offsets) {
    if (!(offset >= 0.0 && offset < static_cast<double>(a.bytes))) continue;  // VTK refuses
    const auto at = static_cast<std::uint64_t>(offset);
    std::uint64_t first = 0;
    if (!a.read_word(at, first)) continue;
    if (!d.compressed) {
      if (first > a.bytes) refuse(source, "an appended array is larger than the file");
      continue;
    }
    check_compressed_array(a, at, first, d.compressor, source);
  }
}

}  // namespace

void screen_vtu(std::string_view file, const std::string& source) {
  const std::size_t appended = file.find("<AppendedData");
  const std::string_view xml = file.substr(0, appended);
  const auto attrs = attributes(xml);
  const DeclaredArrays declared = check_attributes(attrs, source);
  check_elements(xml, attrs, declared.typed, source);
  if (appended == std::string_view::npos) return;
  check_appended_data(file, appended, declared, source);
}

}  // namespace densa::io
