#include "shaderlamps/geometry/mesh_io.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <assimp/BaseImporter.h>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <pugixml.hpp>

#include "shaderlamps/core/atomic_file.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/core/json.h"
#include "shaderlamps/core/logging.h"
#include "shaderlamps/geometry/assimp_words.h"
#include "shaderlamps/geometry/fbx_check.h"
#include "shaderlamps/geometry/isolated_read.h"

namespace shaderlamps {
namespace {

std::string Extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// Merges vertices whose position, normal and UV are bit-identical. Assimp's own joining
// step uses a tolerance, which changes the topology of real files (it welds near-duplicate
// corners); the exact version keeps the file's topology as its author wrote it.
void WeldIdenticalVertices(TriangleMesh* mesh) {
  struct Key {
    std::array<float, 8> values;
    bool operator==(const Key& other) const { return values == other.values; }
  };
  struct KeyHash {
    size_t operator()(const Key& key) const {
      size_t h = 1469598103934665603ull;
      for (float v : key.values) {
        uint32_t bits;
        v += 0.0f;
        std::memcpy(&bits, &v, sizeof(bits));
        h = (h ^ bits) * 1099511628211ull;
      }
      return h;
    }
  };
  std::unordered_map<Key, int, KeyHash> index_of;
  std::vector<int> remap(mesh->positions.size());
  TriangleMesh welded;
  for (size_t i = 0; i < mesh->positions.size(); ++i) {
    Key key{};
    for (int k = 0; k < 3; ++k) key.values[k] = mesh->positions[i][k];
    if (mesh->has_normals()) for (int k = 0; k < 3; ++k) key.values[3 + k] = mesh->normals[i][k];
    if (mesh->has_uvs()) for (int k = 0; k < 2; ++k) key.values[6 + k] = mesh->uvs[i][k];
    auto [it, inserted] = index_of.emplace(key, static_cast<int>(welded.positions.size()));
    if (inserted) {
      welded.positions.push_back(mesh->positions[i]);
      if (mesh->has_normals()) welded.normals.push_back(mesh->normals[i]);
      if (mesh->has_uvs()) welded.uvs.push_back(mesh->uvs[i]);
    }
    remap[i] = it->second;
  }
  for (Vec3i& t : mesh->triangles) t = Vec3i(remap[t[0]], remap[t[1]], remap[t[2]]);
  mesh->positions = std::move(welded.positions);
  mesh->normals = std::move(welded.normals);
  mesh->uvs = std::move(welded.uvs);
}

// Whether `token` is a run of decimal digits (a count or an index as Assimp's strtoul10 reads
// one, with nothing else in the token).
bool IsDigits(std::string_view token) {
  return !token.empty() && std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The words of `line`, split at spaces and tabs, as Assimp's parsers split a line, into
// `words` (its storage kept from line to line).
void SplitAtBlanks(std::string_view line, std::vector<std::string_view>* words) {
  words->clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words->push_back(line.substr(start, i - start));
  }
}
std::vector<std::string_view> SplitAtBlanks(std::string_view line) {
  std::vector<std::string_view> words;
  SplitAtBlanks(line, &words);
  return words;
}

// Found by fuzzing: Assimp trusts PLY and OFF headers. It allocates what they declare before
// reading any data (a few bytes claiming 4e9 vertices exhaust memory), hangs on a PLY header
// without end_header, and reads past the end of a binary PLY whose lists run out. So the
// header is checked first, and a binary PLY's whole layout is walked (every element, every
// list count) to make sure the file holds it.
int PlyScalarSize(const std::string& type) {
  static const std::pair<const char*, int> kSizes[] = {
      {"char", 1}, {"uchar", 1}, {"int8", 1}, {"uint8", 1}, {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2}, {"int", 4}, {"uint", 4}, {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  for (const auto& [name, size] : kSizes) {
    if (type == name) return size;
  }
  return 0;
}

// A face whose vertex index list is empty stops the process inside Assimp (an assertion in
// its triangulation, kept in Debian's build), so it is refused here.
void CheckFaceNotEmpty(const std::string& path, const std::string& element, const std::string& property,
                       uint64_t index) {
  if (element == "face" && (property == "vertex_indices" || property == "vertex_index")) {
    throw FileError(path, fmt::format("PLY face {} has no vertex indices", index));
  }
}

void CheckPly(const std::string& path, const std::string& text) {
  if (text.rfind("ply", 0) != 0 && text.rfind("PLY", 0) != 0) throw FileError(path, "not a PLY file (wrong magic)");
  struct Property {
    int size = 0;        // scalar size, or the item size of a list
    int count_size = 0;  // > 0 for a list: the size of its count
  };
  struct Element {
    std::string name;
    int line = 0;  // its header line
    double count = 0;
    std::vector<Property> properties;
    std::vector<std::string> property_names;
  };
  std::vector<Element> elements;
  std::string format, version;
  // The header line by line, as the PLY specification has it (Assimp's parser is lenient
  // and crashed on headers with stray lines or an "end_header" run into other text): the
  // magic line, then format, comment, obj_info, element and property lines up to a line
  // that is exactly end_header. `offset` ends at the data's first byte.
  constexpr size_t kMaxHeader = 64 * 1024;
  size_t offset = 0;
  int data_line = 0;  // the number of the data's first line
  bool ended = false;
  for (int number = 1; !ended; ++number) {
    const size_t newline = text.find('\n', offset);
    if (newline == std::string::npos || newline >= kMaxHeader) {
      throw FileError(path, "PLY header has no end_header line in its first 64 KiB");
    }
    std::string line = text.substr(offset, newline - offset);
    offset = newline + 1;
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    // Header text only: Assimp's parser reads a NUL as the end of a word and found an
    // element count of 11 billion in a name that held one.
    for (char c : line) {
      const auto byte = static_cast<unsigned char>(c);
      if ((byte < 0x20 && c != '\t') || byte == 0x7f) {
        throw FileError(path, fmt::format("PLY header line {}: control character 0x{:02x}, expected text", number, byte));
      }
    }
    if (number == 1) {
      if (line != "ply" && line != "PLY") throw FileError(path, "not a PLY file (its first line is not 'ply')");
      continue;
    }
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") {
      std::string rest;
      if (words >> rest) throw FileError(path, fmt::format("PLY header line {}: text after end_header", number));
      ended = true;
      data_line = number + 1;
      continue;
    }
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword != "format" && keyword != "element" && keyword != "property") {
      std::string shown;
      for (char c : keyword.substr(0, 32)) shown += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
      throw FileError(path, fmt::format("PLY header line {}: '{}' is not a header keyword (expected format, "
                                        "element, property, comment, obj_info or end_header)",
                                        number, shown));
    }
    // Each line holds its keyword's words and nothing more.
    const auto check_ends = [&](const char* what) {
      std::string rest;
      if (words >> rest) {
        throw FileError(path, fmt::format("PLY header line {}: text after the {} ('{}')", number, what, ForMessage(rest)));
      }
    };
    if (keyword == "format") {
      words >> format >> version;
      check_ends("format's version");
    } else if (keyword == "element") {
      // Found by fuzzing: a count that was no number read as 0, and an element name given
      // twice (two vertex elements, of 3 and then 4 vertices) made Assimp write the second's
      // vertices past the array it had made for the first.
      Element element;
      element.line = number;
      std::string count;
      words >> element.name >> count;
      if (element.name.empty()) throw FileError(path, fmt::format("PLY header line {}: element without a name", number));
      if (!IsDigits(count)) {
        throw FileError(path, fmt::format("PLY header line {}: element '{}' has the count '{}', expected a whole number",
                                          number, ForMessage(element.name), ForMessage(count)));
      }
      element.count = std::strtod(count.c_str(), nullptr);
      check_ends("element's count");
      for (const Element& earlier : elements) {
        if (earlier.name == element.name) {
          throw FileError(path, fmt::format("PLY header line {}: a second element '{}' (Assimp's PLY reader does not "
                                            "take an element twice)",
                                            number, ForMessage(element.name)));
        }
      }
      elements.push_back(element);
    } else if (keyword == "property") {
      if (elements.empty()) throw FileError(path, fmt::format("PLY header line {}: property before any element", number));
      std::string type;
      words >> type;
      Property property;
      std::string name;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> name;
        property.count_size = PlyScalarSize(count_type);
        property.size = PlyScalarSize(item_type);
        if (property.count_size == 0 || property.size == 0) throw FileError(path, fmt::format("PLY header line {}: list property with an unknown type", number));
      } else {
        words >> name;
        property.size = PlyScalarSize(type);
        if (property.size == 0) throw FileError(path, fmt::format("PLY header line {}: property of unknown type '{}'", number, type));
      }
      if (name.empty()) throw FileError(path, fmt::format("PLY header line {}: property without a name", number));
      check_ends("property's name");
      const std::vector<std::string>& names = elements.back().property_names;
      if (std::find(names.begin(), names.end(), name) != names.end()) {
        throw FileError(path, fmt::format("PLY header line {}: a second property '{}' in element '{}'", number,
                                          ForMessage(name), ForMessage(elements.back().name)));
      }
      elements.back().properties.push_back(property);
      elements.back().property_names.push_back(name);
    }
  }
  if (version != "1.0") throw FileError(path, fmt::format("PLY format version '{}', expected 1.0", version));
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
    throw FileError(path, fmt::format("PLY format '{}', expected ascii, binary_little_endian or binary_big_endian", format));
  }
  // Found by fuzzing: Assimp 5.2's PLY reader misreads every element after one whose name it
  // does not know (exactly vertex, face, tristrips, edge or material): such an element before
  // the faces made its faces degenerate triangles, one before the vertices aborted it (an
  // assertion in its triangulation). After the elements it reads, one is harmless.
  const Element* unknown = nullptr;
  for (const Element& e : elements) {
    if (unknown != nullptr) {
      throw FileError(path, fmt::format("PLY header line {}: element '{}' follows element '{}' (line {}), which "
                                        "Assimp's PLY reader does not know and misreads what comes after; expected "
                                        "'{}' after the vertex, face, tristrips, edge and material elements",
                                        e.line, ForMessage(e.name), ForMessage(unknown->name), unknown->line,
                                        ForMessage(unknown->name)));
    }
    static const char* const kKnown[] = {"vertex", "face", "tristrips", "edge", "material"};
    const bool known = std::any_of(std::begin(kKnown), std::end(kKnown), [&](const char* k) { return e.name == k; });
    if (!known && e.count > 0) unknown = &e;
  }
  bool has_vertices = false;
  for (const Element& e : elements) {
    if (e.count > 0 && e.properties.empty()) {
      throw FileError(path, fmt::format("PLY element '{}' has {:.0f} entries but no properties", e.name, e.count));
    }
    if (e.name != "vertex") continue;
    for (const char* axis : {"x", "y", "z"}) {
      if (std::find(e.property_names.begin(), e.property_names.end(), axis) == e.property_names.end()) {
        throw FileError(path, fmt::format("PLY vertex element has no property '{}'", axis));
      }
    }
    has_vertices = has_vertices || e.count > 0;
  }
  if (!has_vertices) throw FileError(path, "PLY file declares no vertices");
  if (format == "ascii") {
    // Walk the data as Assimp's parser reads it, one line per element instance (a face's
    // list that ran on into the next line left Assimp an empty face on that line, which
    // aborted it): every scalar one number, every list a count and that many numbers, and
    // nothing more on the line.
    size_t at = offset;
    int line_number = data_line - 1;
    const auto next_line = [&](const std::string& element, uint64_t index) {
      if (at >= text.size()) {
        throw FileError(path, fmt::format("ASCII PLY ends inside element '{}' {} (truncated)", element, index));
      }
      const size_t newline = std::min(text.find('\n', at), text.size());
      std::string line = text.substr(at, newline - at);
      at = newline + 1;
      ++line_number;
      return line;
    };
    for (const Element& e : elements) {
      if (e.count > double(text.size() - offset)) {
        throw FileError(path, fmt::format("its header declares {:.0f} '{}' elements but only {} bytes follow", e.count,
                                          e.name, text.size() - offset));
      }
      for (uint64_t i = 0; i < static_cast<uint64_t>(e.count); ++i) {
        std::istringstream numbers(next_line(e.name, i));
        std::string token;
        const auto next_number = [&] {
          if (!(numbers >> token)) {
            throw FileError(path, fmt::format("ASCII PLY line {}: element '{}' {} has fewer numbers than its "
                                              "properties (one element per line)", line_number, e.name, i));
          }
          char* end = nullptr;
          const double value = std::strtod(token.c_str(), &end);
          if (end != token.c_str() + token.size()) {
            throw FileError(path, fmt::format("ASCII PLY line {}: element '{}' {}: '{}' is not a number", line_number,
                                              e.name, i, token));
          }
          return value;
        };
        for (size_t k = 0; k < e.properties.size(); ++k) {
          const Property& p = e.properties[k];
          if (p.count_size == 0) {
            next_number();
            continue;
          }
          const double n = next_number();
          if (!(n >= 0 && n <= 1e6)) throw FileError(path, fmt::format("ASCII PLY list of {} entries in '{}' {}", n, e.name, i));
          if (n == 0) CheckFaceNotEmpty(path, e.name, e.property_names[k], i);
          for (int j = 0; j < static_cast<int>(n); ++j) next_number();
        }
        if (numbers >> token) {
          throw FileError(path, fmt::format("ASCII PLY line {}: element '{}' {} has more numbers than its properties "
                                            "(one element per line)", line_number, e.name, i));
        }
      }
    }
    return;
  }
  const bool big_endian = format == "binary_big_endian";
  auto read_count = [&](int size) -> uint64_t {
    uint64_t value = 0;
    for (int b = 0; b < size; ++b) {
      const uint8_t byte = static_cast<uint8_t>(text[offset + b]);
      value |= uint64_t(byte) << (8 * (big_endian ? size - 1 - b : b));
    }
    return value;
  };
  for (const Element& e : elements) {
    double fixed = 0;
    bool has_list = false;
    for (const Property& p : e.properties) {
      if (p.count_size > 0) has_list = true;
      else fixed += p.size;
    }
    if (!has_list) {
      const double bytes = e.count * fixed;
      if (bytes > double(text.size() - offset)) {
        throw FileError(path, fmt::format("binary PLY element '{}' needs {:.0f} bytes, {} remain (truncated or absurd count)",
                                          e.name, bytes, text.size() - offset));
      }
      offset += static_cast<size_t>(bytes);
      continue;
    }
    for (uint64_t i = 0; i < static_cast<uint64_t>(e.count); ++i) {
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        const size_t need = p.count_size > 0 ? p.count_size : p.size;
        if (offset + need > text.size()) {
          throw FileError(path, fmt::format("binary PLY ends inside element '{}' {} (truncated)", e.name, i));
        }
        if (p.count_size == 0) {
          offset += p.size;
          continue;
        }
        const uint64_t n = read_count(p.count_size);
        offset += p.count_size;
        if (n == 0) CheckFaceNotEmpty(path, e.name, e.property_names[k], i);
        if (double(n) * p.size > double(text.size() - offset)) {
          throw FileError(path, fmt::format("binary PLY list in element '{}' {} runs past the end of the file", e.name, i));
        }
        offset += static_cast<size_t>(n * p.size);
      }
    }
  }
}

// The extensions an importer lists ("gltf glb"), lower case, without dots.
std::vector<std::string> ListedExtensions(const aiImporterDesc* info) {
  std::istringstream list(info != nullptr && info->mFileExtensions != nullptr ? info->mFileExtensions : "");
  std::vector<std::string> extensions;
  for (std::string e; list >> e;) {
    for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    extensions.push_back(e);
  }
  return extensions;
}

bool ListsExtension(const aiImporterDesc* info, const std::string& ext) {
  const std::vector<std::string> listed = ListedExtensions(info);
  return std::find(listed.begin(), listed.end(), ext) != listed.end();
}

// `path`'s file name in lower case, as Assimp compares it with the extensions importers list.
std::string LowerCaseFileName(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

// Whether `info` lists an extension the lower-case file `name` ends with after a dot
// (".mesh.xml" as well as ".xml").
bool ListsExtensionOf(const aiImporterDesc* info, const std::string& name) {
  for (const std::string& e : ListedExtensions(info)) {
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0 &&
        name[name.size() - e.size() - 1] == '.') {
      return true;
    }
  }
  return false;
}

// The importer Importer::ReadFile will hand `path` to, chosen as Assimp 5.2 chooses it: the
// one importer listing an extension the file's name ends with (".mesh.xml" as well as
// ".xml"); of several, the first whose look at the content accepts the file; if none does, or
// none lists the extension, the first importer of all whose look at the content accepts it
// (null: none). mesh_io_test.cc checks this against the importer Assimp records using.
const Assimp::BaseImporter* ImporterReadFileUses(const Assimp::Importer& importer, const std::string& path) {
  const std::string name = LowerCaseFileName(path);
  std::vector<size_t> listing;
  for (size_t i = 0; i < importer.GetImporterCount(); ++i) {
    if (ListsExtensionOf(importer.GetImporterInfo(i), name)) listing.push_back(i);
  }
  if (listing.size() == 1) return importer.GetImporter(listing[0]);
  for (size_t i : listing) {
    if (importer.GetImporter(i)->CanRead(path, importer.GetIOHandler(), true)) return importer.GetImporter(i);
  }
  for (size_t i = 0; i < importer.GetImporterCount(); ++i) {
    if (importer.GetImporter(i)->CanRead(path, importer.GetIOHandler(), true)) return importer.GetImporter(i);
  }
  return nullptr;
}

// Found by fuzzing: where a file's extension names no importer, or several that all refuse its
// content (.gltf and .glb have two, glTF 1 and 2), Assimp offers the file to every importer by
// content, and a file named .gltf whose text held "indexarray" went to its OpenGEX reader,
// which read past its buffer. So for such a file the importers are narrowed, before anything
// asks Assimp, to those of the extension and those whose formats ImportMesh checks or the
// fuzzer has covered (PLY, OFF, OBJ, Collada, STL, glTF/GLB, FBX); a file whose extension names
// exactly one importer goes to that one, as before, whatever it holds. The importers taken out are
// returned (Assimp hands their ownership back).
std::vector<std::unique_ptr<Assimp::BaseImporter>> NarrowContentDetection(Assimp::Importer* importer,
                                                                          const std::string& path) {
  const std::string name = LowerCaseFileName(path);
  size_t listing = 0;
  for (size_t i = 0; i < importer->GetImporterCount(); ++i) listing += ListsExtensionOf(importer->GetImporterInfo(i), name);
  std::vector<std::unique_ptr<Assimp::BaseImporter>> removed;
  if (listing == 1) return removed;
  static const char* const kChecked[] = {"ply", "off", "obj", "dae", "stl", "gltf", "glb", "fbx"};
  for (size_t i = importer->GetImporterCount(); i-- > 0;) {
    const aiImporterDesc* info = importer->GetImporterInfo(i);
    const bool checked = std::any_of(std::begin(kChecked), std::end(kChecked),
                                     [&](const char* ext) { return ListsExtension(info, ext); });
    if (checked || ListsExtensionOf(info, name)) continue;
    Assimp::BaseImporter* other = importer->GetImporter(i);
    if (importer->UnregisterLoader(other) == aiReturn_SUCCESS) removed.emplace_back(other);
  }
  return removed;
}

// The format whose content CheckFileForAssimp checks: ".ply", ".off", ".obj", ".dae", ".stl",
// ".gltf" or ".fbx" when `chosen` (ImporterReadFileUses) is Assimp's PLY, OFF, OBJ, Collada,
// STL, glTF or FBX parser, whatever the file's name. Assimp reads a file by its content when
// the importers of its extension refuse it, and its PLY parser takes any file with "ply" in
// its first 200 bytes: a broken PLY named .glb made it hang, one named .gltf whose first line
// was "ply\x02ply" made it crash (fuzzer finds).
std::string FormatToCheck(const Assimp::BaseImporter* chosen) {
  if (chosen == nullptr) return "";
  if (ListsExtension(chosen->GetInfo(), "ply")) return ".ply";
  if (ListsExtension(chosen->GetInfo(), "off")) return ".off";
  if (ListsExtension(chosen->GetInfo(), "obj")) return ".obj";
  if (ListsExtension(chosen->GetInfo(), "dae")) return ".dae";
  if (ListsExtension(chosen->GetInfo(), "stl")) return ".stl";
  if (ListsExtension(chosen->GetInfo(), "gltf")) return ".gltf";  // glTF 1 or 2, text or binary
  if (ListsExtension(chosen->GetInfo(), "fbx")) return ".fbx";    // binary or ASCII
  return "";
}

// What an OFF header declares, read as Assimp's OFF parser reads it (the counts it allocates
// for): after blank and '#' comment lines, the optional keyword ([ST][C][N][4][n]OFF, which
// the first count may follow with nothing between, as in "OFF8 12 0"), the dimension where
// the keyword has n, then the vertex and face counts, each after any blanks, line ends and
// comment lines, each a run of digits taken modulo 2^32 as Assimp's strtoul10 does. Without
// the keyword the counts come first. `ends_in_header`: `text` ended before the face count
// did (a file's first bytes may hold only part of its header).
struct OffCounts {
  uint32_t vertices = 0, faces = 0;
  bool ends_in_header = false;
  // What the keyword's prefixes make Assimp read from each vertex line, in its order:
  // `dimensions` coordinates, w (4), a normal (N), colour components (C: it reads on to the
  // fourth unless a '#' comes right after a number, and refuses a line that ends before),
  // texture coordinates (ST).
  uint32_t dimensions = 3;
  bool homogeneous = false, normals = false, colors = false, texture_coords = false;
  size_t body = 0;  // where the vertex lines start: past the edge count, blanks and comment lines
};
OffCounts ReadOffCounts(std::string_view text) {
  size_t at = 0;
  const auto skip_blanks = [&] {  // Assimp's NextToken
    for (;;) {
      while (at < text.size() && (text[at] == ' ' || text[at] == '\t' || text[at] == '\r' || text[at] == '\n')) ++at;
      if (at >= text.size() || text[at] != '#') return;
      while (at < text.size() && text[at] != '\n') ++at;
    }
  };
  const auto number = [&] {
    uint32_t value = 0;
    while (at < text.size() && text[at] >= '0' && text[at] <= '9') value = value * 10u + uint32_t(text[at++] - '0');
    return value;
  };
  const auto starts = [&](std::string_view prefix) { return text.substr(at, prefix.size()) == prefix; };
  OffCounts counts;
  skip_blanks();
  if (starts("ST")) {
    counts.texture_coords = true;
    at += 2;
  }
  if (starts("C")) {
    counts.colors = true;
    ++at;
  }
  if (starts("N")) {
    counts.normals = true;
    ++at;
  }
  if (starts("4")) {
    counts.homogeneous = true;
    ++at;
  }
  bool has_dimension = false;
  if (starts("n")) {
    has_dimension = true;
    ++at;
  }
  if (starts("OFF")) {
    at += 3;
    skip_blanks();
    if (has_dimension) counts.dimensions = number();
  } else {
    counts.homogeneous = false;  // as Assimp, where the keyword is missing
  }
  skip_blanks();
  counts.vertices = number();
  skip_blanks();
  counts.faces = number();
  counts.ends_in_header = at >= text.size();
  skip_blanks();
  number();  // the edge count
  skip_blanks();
  counts.body = at;
  return counts;
}

// Found by fuzzing: Assimp's OFF parser takes the lines after the header as they come. A face
// line whose count is 0 or over 9 is dropped, and a fuzzer's file of face lines without
// indices and lines of no face left Assimp 5.2.5 a face count above its face array (its
// post-processing read past the array, valgrind says). Missing or non-numeric values
// are read as 0 and out-of-range indices clamped without a word, and lines over 4095
// characters are cut where its line buffer ends. So the lines are walked as its GetNextLine
// splits them (at \r, \n and \f, blank lines skipped, the text ending at a NUL), and each of
// the header's vertex and face lines must hold what Assimp reads from it. What follows them
// (Assimp ignores it) is not looked at.
void CheckOffBody(const std::string& path, std::string_view text, const OffCounts& counts) {
  text = text.substr(0, text.find('\0'));
  const auto is_line_end = [](char c) { return c == '\r' || c == '\n' || c == '\f'; };
  size_t at = std::min(counts.body, text.size());
  int line_number = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  const auto next_line = [&](std::string_view* line) {
    while (at < text.size() && is_line_end(text[at])) line_number += text[at++] == '\n';
    if (at >= text.size()) return false;
    const size_t start = at;
    while (at < text.size() && !is_line_end(text[at])) ++at;
    *line = text.substr(start, at - start);
    return true;
  };
  const auto is_number = [](std::string_view token) {
    if (!token.empty() && token[0] == '+') token.remove_prefix(1);
    double value = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    return error == std::errc() && end == token.data() + token.size();
  };
  const auto value_of = [](std::string_view digits) {  // UINT64_MAX past it
    uint64_t value = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    return error == std::errc() ? value : UINT64_MAX;
  };
  const auto check_length = [&](std::string_view line) {
    if (line.size() > 4095) {
      throw LineError(path, line_number,
                      fmt::format("OFF line of {} characters, more than the 4095 Assimp's OFF reader takes", line.size()));
    }
  };
  const size_t numbers_per_vertex = counts.dimensions + (counts.homogeneous ? 1 : 0) + (counts.normals ? 3 : 0) +
                                    (counts.colors ? 4 : 0) + (counts.texture_coords ? 2 : 0);
  std::string_view line;
  for (uint32_t v = 0; v < counts.vertices; ++v) {
    if (!next_line(&line)) {
      throw FileError(path, fmt::format("its header declares {} vertices and {} faces, but the file ends after {} "
                                        "vertex lines",
                                        counts.vertices, counts.faces, v));
    }
    check_length(line);
    const std::vector<std::string_view> tokens = SplitAtBlanks(line);
    for (size_t k = 0; k < numbers_per_vertex; ++k) {
      if (k >= tokens.size()) {
        // A header without its edge count gives its first vertex's first number to Assimp as one.
        const bool edge_count_missing = v == 0 && tokens.size() + 1 == numbers_per_vertex;
        throw LineError(path, line_number,
                        fmt::format("OFF vertex {} has {} numbers, expected {}{}", v, tokens.size(), numbers_per_vertex,
                                    edge_count_missing ? " (if the header has no edge count, Assimp took this "
                                                         "vertex's first number for it: add one, \"V F 0\")"
                                                       : ""));
      }
      if (!is_number(tokens[k])) {
        throw LineError(path, line_number, fmt::format("OFF vertex {}: '{}' is not a number", v, ForMessage(tokens[k])));
      }
    }
  }
  for (uint32_t f = 0; f < counts.faces; ++f) {
    if (!next_line(&line)) {
      throw FileError(path, fmt::format("its header declares {} faces, but the file ends after {} face lines",
                                        counts.faces, f));
    }
    check_length(line);
    const std::vector<std::string_view> tokens = SplitAtBlanks(line);
    if (tokens.empty() || !IsDigits(tokens[0])) {
      throw LineError(path, line_number, fmt::format("OFF face {}: expected its number of vertices, found '{}'", f,
                                                     ForMessage(tokens.empty() ? std::string_view() : tokens[0])));
    }
    const uint64_t size = value_of(tokens[0]);
    if (size < 1 || size > 9) {
      throw LineError(path, line_number,
                      fmt::format("OFF face {} has {} vertices; Assimp's OFF reader takes faces of 1 to 9", f,
                                  ForMessage(tokens[0])));
    }
    for (size_t k = 1; k <= size; ++k) {
      if (k >= tokens.size()) {
        throw LineError(path, line_number,
                        fmt::format("OFF face {} lists {} of its {} vertex indices", f, tokens.size() - 1, size));
      }
      if (!IsDigits(tokens[k])) {
        throw LineError(path, line_number, fmt::format("OFF face {}: '{}' is not a vertex index", f, ForMessage(tokens[k])));
      }
      if (value_of(tokens[k]) >= counts.vertices) {
        throw LineError(path, line_number, fmt::format("OFF face {}: vertex index {} is out of range ({} vertices)", f,
                                                       ForMessage(tokens[k]), counts.vertices));
      }
    }
  }
}

// Found by fuzzing: for a binary glTF (a file starting with the magic "glTF", whatever its
// name) Assimp allocates the length its header declares for the JSON content before reading
// it, and does so each time an importer's probe or the read opens the file: a 1 KB file
// declaring a 2 GB chunk took 9 s and 2 GB of memory to refuse. So the declared content must
// lie within the file: glTF 2's first chunk (its length after the 12-byte header and the
// chunk's 8-byte head), glTF 1's content (after its 20-byte header).
void CheckGlbHeader(const std::string& path, uintmax_t file_size) {
  std::ifstream in(path, std::ios::binary);
  char bytes[20] = {};
  in.read(bytes, sizeof(bytes));
  const auto got = static_cast<size_t>(in.gcount());
  const std::string_view head(bytes, got);
  if (head.substr(0, 4) != "glTF") return;
  const auto word = [&](size_t at) { return LittleEndian<uint32_t>(head, at); };
  if (got < 20) throw FileError(path, fmt::format("binary glTF of {} bytes, shorter than its 20-byte header", got));
  const uint32_t version = word(4);
  if (version != 1 && version != 2) return;  // Assimp names the version it does not read
  const uint64_t content = word(12);  // glTF 2: the first chunk's length; glTF 1: the content's length
  if (20 + content > file_size) {
    throw FileError(path, fmt::format("binary glTF {} header declares {} bytes of JSON content, but the file has {} "
                                      "bytes (truncated or absurd length)",
                                      version, content, file_size));
  }
}

// Found by trying hand-edited files: Assimp 5.2's glTF 2 reader takes a bufferView's
// byteStride below the size of its accessors' elements (reading the elements overlapping) and
// a primitive whose attributes have different counts (reading the shorter ones past their
// end, into the buffer's other data), both without an error. So where the JSON (a .gltf file,
// or a GLB's JSON chunk) parses and is glTF 2.0, each accessor's elements fit the byteStride
// of its bufferView and each primitive's attributes have one count. JSON that does not parse,
// indices out of range and the rest are left to Assimp, which names them.
void CheckGltfJson(const std::string& path, std::string_view json_text) {
  const nlohmann::json document = nlohmann::json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (document.is_discarded() || !document.is_object()) return;
  const auto member = [](const nlohmann::json& object, const char* key) -> const nlohmann::json* {
    if (!object.is_object()) return nullptr;
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  };
  const nlohmann::json* asset = member(document, "asset");
  const nlohmann::json* version = asset != nullptr ? member(*asset, "version") : nullptr;
  if (version == nullptr || !version->is_string() || version->get<std::string>().rfind("2", 0) != 0) return;
  const JsonReader root(document, path);
  const nlohmann::json* accessors = member(document, "accessors");
  const nlohmann::json* views = member(document, "bufferViews");
  // Accessor i's JSON, or nullptr for an index that is not one (Assimp names those).
  const auto accessor_at = [&](const nlohmann::json& index) -> const nlohmann::json* {
    if (accessors == nullptr || !accessors->is_array() || !index.is_number_unsigned()) return nullptr;
    const uint64_t i = index.get<uint64_t>();
    return i < accessors->size() && (*accessors)[i].is_object() ? &(*accessors)[i] : nullptr;
  };
  const auto whole = [](const nlohmann::json* value) -> std::optional<uint64_t> {
    if (value == nullptr || !value->is_number_unsigned()) return std::nullopt;
    return value->get<uint64_t>();
  };
  if (accessors != nullptr && accessors->is_array() && views != nullptr && views->is_array()) {
    for (size_t a = 0; a < accessors->size(); ++a) {
      const nlohmann::json& accessor = (*accessors)[a];
      const std::optional<uint64_t> view_index = whole(member(accessor, "bufferView"));
      if (!view_index || *view_index >= views->size()) continue;
      const std::optional<uint64_t> stride = whole(member((*views)[*view_index], "byteStride"));
      const nlohmann::json* type = member(accessor, "type");
      const std::optional<uint64_t> component = whole(member(accessor, "componentType"));
      if (!stride || type == nullptr || !type->is_string() || !component) continue;
      static const std::pair<const char*, uint64_t> kComponents[] = {
          {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT2", 4}, {"MAT3", 9}, {"MAT4", 16}};
      uint64_t components = 0;
      for (const auto& [name, count] : kComponents) components = *type == name ? count : components;
      const uint64_t bytes = *component == 5120 || *component == 5121   ? 1
                             : *component == 5122 || *component == 5123 ? 2
                             : *component == 5125 || *component == 5126 ? 4
                                                                        : 0;
      if (components * bytes > *stride) {
        root.Child("bufferViews").At(*view_index).Child("byteStride").Fail(fmt::format(
            "byteStride {} is less than the {} bytes of accessor {}'s elements ({} of component type {}); Assimp's "
            "glTF reader would read them overlapping",
            *stride, components * bytes, a, type->get<std::string>(), *component));
      }
    }
  }
  const nlohmann::json* meshes = member(document, "meshes");
  if (meshes == nullptr || !meshes->is_array()) return;
  for (size_t m = 0; m < meshes->size(); ++m) {
    const nlohmann::json* primitives = member((*meshes)[m], "primitives");
    if (primitives == nullptr || !primitives->is_array()) continue;
    for (size_t p = 0; p < primitives->size(); ++p) {
      const nlohmann::json* attributes = member((*primitives)[p], "attributes");
      if (attributes == nullptr || !attributes->is_object()) continue;
      const nlohmann::json* position = member(*attributes, "POSITION");
      const nlohmann::json* position_accessor = position != nullptr ? accessor_at(*position) : nullptr;
      const std::optional<uint64_t> vertices =
          position_accessor != nullptr ? whole(member(*position_accessor, "count")) : std::nullopt;
      if (!vertices) continue;
      for (const auto& [name, index] : attributes->items()) {
        const nlohmann::json* accessor = accessor_at(index);
        const std::optional<uint64_t> count = accessor != nullptr ? whole(member(*accessor, "count")) : std::nullopt;
        if (!count || *count == *vertices) continue;
        root.Child("meshes").At(m).Child("primitives").At(p).Child("attributes").Child(name).Fail(fmt::format(
            "its accessor {} has {} elements, POSITION's accessor {} has {}: a primitive's attributes have one "
            "element per vertex (Assimp's glTF reader would read past the shorter one)",
            index.get<uint64_t>(), *count, position->get<uint64_t>(), *vertices));
      }
    }
  }
}

// Assimp 5.2's OBJ reader drops a vertex line without a word unless it holds 3, 4 or 6
// numbers as it counts them (words beginning with a digit, a sign, "nan" or "inf"): "v .5 0 0"
// or a fifth number lost that vertex and gave every face after it the wrong vertices. It
// skips an indented line, so an indented vertex was lost the same way (and a first line after
// a UTF-8 byte order mark); it takes an out-of-range texture coordinate index silently, a
// face of two vertices ends in a validation message about lines, and its face errors name no
// line. So its lines are walked
// as its stream buffer splits them (at \n, \r, \f and NUL, a backslash before a line end
// joining the next line) and each vertex and face line must hold what Assimp reads from it.
// Vertex colours, texture coordinates and normals of any count, and every other line (groups,
// materials, lines and points, free-form geometry) are left to Assimp.
void CheckObj(const std::string& path, std::string_view text) {
  // Calls visit(line, number of its first physical line) for each line that is not empty.
  const auto for_each_line = [&](const auto& visit) {
    const auto is_line_end = [](char c) { return c == '\n' || c == '\r' || c == '\f' || c == '\0'; };
    std::string joined;
    size_t at = 0;
    int number = 1;
    while (at < text.size()) {
      const int first = number;
      size_t start = at;
      bool joining = false;
      joined.clear();
      while (at < text.size() && !is_line_end(text[at])) {
        if (text[at] == '\\' && at + 1 < text.size() && is_line_end(text[at + 1])) {
          joined.append(text.substr(start, at - start));  // joined to the next line
          joining = true;
          while (at < text.size() && text[at] != '\n') ++at;
          if (at < text.size()) ++at, ++number;
          start = at;
          continue;
        }
        ++at;
      }
      std::string_view line = text.substr(start, at - start);
      if (joining) line = joined.append(line);
      if (at < text.size()) number += text[at++] == '\n';
      if (!line.empty()) visit(line, first);
    }
  };
  std::vector<std::string_view> words;  // of the line at hand
  const auto starts_with_blank = [](std::string_view line, size_t at) {
    return line.size() > at && (line[at] == ' ' || line[at] == '\t');
  };
  // 0 for a vertex line, 1 for a texture coordinate's, 2 for a normal's, -1 for any other.
  const auto kind_of = [&](std::string_view line) {
    if (line[0] != 'v') return -1;
    if (starts_with_blank(line, 1)) return 0;
    if (line.size() > 1 && line[1] == 't' && starts_with_blank(line, 2)) return 1;
    if (line.size() > 1 && line[1] == 'n' && starts_with_blank(line, 2)) return 2;
    return -1;
  };
  const auto assimp_counts = [](std::string_view word) {
    const auto starts = [&](const char* prefix) {
      return word.size() >= 3 && std::tolower(static_cast<unsigned char>(word[0])) == prefix[0] &&
             std::tolower(static_cast<unsigned char>(word[1])) == prefix[1] &&
             std::tolower(static_cast<unsigned char>(word[2])) == prefix[2];
    };
    return (word[0] >= '0' && word[0] <= '9') || word[0] == '-' || word[0] == '+' || starts("nan") || starts("inf");
  };
  // Pass 1: the vertices, and how many of each kind the file holds (a face may refer ahead).
  uint64_t totals[3] = {0, 0, 0};  // vertices, texture coordinates, normals
  constexpr std::string_view kByteOrderMark = "\xef\xbb\xbf";  // UTF-8's
  for_each_line([&](std::string_view l, int number) {
    const bool marked = number == 1 && l.substr(0, kByteOrderMark.size()) == kByteOrderMark;
    if (l[0] == ' ' || l[0] == '\t' || marked) {
      SplitAtBlanks(marked ? l.substr(kByteOrderMark.size()) : l, &words);
      static const char* const kKeywords[] = {"v", "vt", "vn", "f"};
      if (!words.empty() && std::any_of(std::begin(kKeywords), std::end(kKeywords),
                                        [&](const char* k) { return words[0] == k; })) {
        throw LineError(path, number,
                        fmt::format("OBJ '{}' line {}; Assimp's OBJ reader skips a line that does not begin "
                                    "with its keyword (expected '{}' first on the line{})",
                                    words[0], marked ? "after a UTF-8 byte order mark" : "indented", words[0],
                                    marked ? ": save the file without the mark" : ""));
      }
      return;
    }
    const int kind = kind_of(l);
    if (kind < 0) return;
    ++totals[kind];
    if (kind > 0) return;
    SplitAtBlanks(l.substr(1), &words);
    const size_t counted = static_cast<size_t>(std::count_if(words.begin(), words.end(), assimp_counts));
    if (counted != 3 && counted != 4 && counted != 6) {
      std::string hint;  // for too few: the first word that did not count
      const auto uncounted = std::find_if_not(words.begin(), words.end(), assimp_counts);
      if (counted < 3 && uncounted != words.end()) {
        hint = (*uncounted)[0] == '.' && IsAssimpNumber(std::string("0") + std::string(*uncounted))
                   ? fmt::format(" ('{}' does not count: write 0{})", ForMessage(*uncounted), ForMessage(*uncounted))
                   : fmt::format(" ('{}' is not a number)", ForMessage(*uncounted));
      }
      throw LineError(path, number,
                      fmt::format("OBJ vertex of {} numbers as Assimp's OBJ reader counts them (words beginning "
                                  "with a digit or a sign); it reads 3 (x y z), 4 (x y z w) or 6 (x y z r g b) and "
                                  "drops any other vertex, which shifts the later ones{}",
                                  counted, hint));
    }
    for (size_t k = 0; k < counted; ++k) {
      if (!IsAssimpNumber(words[k])) {
        throw LineError(path, number,
                        fmt::format("OBJ vertex: '{}' is not a number (expected {} numbers, the vertex's {})",
                                    ForMessage(words[k]), counted,
                                    counted == 3 ? "x y z" : counted == 4 ? "x y z w" : "x y z r g b"));
      }
    }
  });
  // Pass 2: the faces, a negative index counting back from the last vertex before its line.
  uint64_t befores[3] = {0, 0, 0};
  for_each_line([&](std::string_view l, int number) {
    if (const int kind = kind_of(l); kind >= 0) ++befores[kind];
    if (l[0] != 'f') return;
    SplitAtBlanks(l, &words);  // the first is the keyword
    if (words.size() < 4) {
      throw LineError(path, number,
                      fmt::format("OBJ face of {} vertices, expected 3 or more", words.size() - 1));
    }
    for (size_t k = 1; k < words.size(); ++k) {
      const std::string_view word = words[k];
      const auto bad = [&](const std::string& why) {
        return LineError(path, number, fmt::format("OBJ face vertex '{}': {}", ForMessage(word), why));
      };
      // v, v/vt, v//vn or v/vt/vn; each index a run of digits, after a '-' for one counting back.
      std::string_view parts[3];
      size_t num_parts = 0;
      for (size_t start = 0; num_parts <= 3;) {
        const size_t slash = word.find('/', start);
        if (num_parts < 3) parts[num_parts] = word.substr(start, slash == std::string_view::npos ? slash : slash - start);
        ++num_parts;
        if (slash == std::string_view::npos) break;
        start = slash + 1;
      }
      if (num_parts > 3 || parts[0].empty() || (num_parts == 2 && parts[1].empty()) ||
          (num_parts == 3 && parts[2].empty())) {
        throw bad("expected v, v/vt, v//vn or v/vt/vn (vertex, texture coordinate and normal indices; Assimp's OBJ "
                  "reader takes no comment on a face line)");
      }
      static const char* const kKinds[] = {"vertex", "texture coordinate", "normal"};
      for (size_t i = 0; i < num_parts; ++i) {
        std::string_view index = parts[i];
        if (index.empty()) continue;  // v//vn
        if (index[0] == '#') throw bad("a comment on a face line, which Assimp's OBJ reader refuses (expected it on a line of its own)");
        const bool back = index[0] == '-';
        if (back) index.remove_prefix(1);
        if (!IsDigits(index)) throw bad(fmt::format("the {} index is not a whole number", kKinds[i]));
        uint64_t value = 0;
        const auto [end, error] = std::from_chars(index.data(), index.data() + index.size(), value);
        if (error != std::errc() || value == 0) throw bad(fmt::format("{} index 0 or past 2^64; OBJ counts from 1", kKinds[i]));
        // Assimp ignores the texture coordinate and normal indices of a file that has none.
        if (i > 0 && totals[i] == 0) continue;
        if (back ? value > befores[i] : value > totals[i]) {
          throw bad(back ? fmt::format("{} index -{} counts back past the first {} ({} before this line)", kKinds[i],
                                       value, kKinds[i], befores[i])
                         : fmt::format("{} index {} is out of range (the file has {})", kKinds[i], value, totals[i]));
        }
      }
    }
  });
}

// Whether Assimp reads an STL file of `file_size` bytes, `head` its first 84 or more, as
// binary: where its size is 84 + 50 x the facet count at byte 80 (in Assimp's 32-bit
// arithmetic), whatever its header says.
bool AssimpReadsStlAsBinary(std::string_view head, uintmax_t file_size) {
  if (file_size < 84 || head.size() < 84) return false;
  return uint32_t{84} + uint32_t{50} * LittleEndian<uint32_t>(head, 80) == file_size;
}

// Found by trying what exporters write: Assimp 5.2's STL reader takes the first three vertices
// of a facet and drops the rest with a log line, lets a facet of fewer shift every later
// vertex into the wrong triangle, drops a vertex outside a facet, skips a coordinate it cannot
// place and stops at a NUL byte, all without an error. So an ASCII STL file (as Assimp tells
// one: it begins with "solid" after blanks and its size is not that of a binary file with the
// facet count at byte 80) is walked word by word as that reader walks it: each facet
// ("facet", up to "endfacet", the next facet or the end of the solid) has "normal" and three
// numbers on its line and exactly three vertices, each "vertex" and three numbers on its line
// and no fourth; after an "endsolid" line only another solid may follow. Other words
// ("outer loop", the solid's name) are Assimp's to skip.
void CheckAsciiStl(const std::string& path, std::string_view text) {
  if (AssimpReadsStlAsBinary(text, text.size())) return;
  const size_t first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos || text.substr(first, 5) != "solid") return;  // Assimp refuses it
  if (const size_t nul = text.find('\0'); nul != std::string_view::npos) {
    const int nul_line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + nul, '\n'));
    throw LineError(path, nul_line,
                    "a NUL byte in what Assimp reads as an ASCII STL file (it begins with \"solid\", and its size "
                    "is not that of a binary STL with the facet count at byte 80); Assimp's STL reader stops there. "
                    "A binary STL whose header begins with \"solid\", cut short or padded?");
  }
  // The next word and its line, or an empty word at the end; `same_line`: only a word on the
  // current line (empty if the line ends first).
  size_t at = first;
  int line = 1, word_line = 1;
  const auto is_blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; };
  const auto next_word = [&](bool same_line) -> std::string_view {
    for (; at < text.size(); ++at) {
      const char c = text[at];
      if (c == '\n') {
        if (same_line) return {};
        ++line;
      } else if (!is_blank(c)) {
        break;
      }
    }
    const size_t start = at;
    while (at < text.size() && text[at] != '\n' && !is_blank(text[at])) ++at;
    word_line = line;
    return text.substr(start, at - start);
  };
  const auto numbers_on_the_line = [&](const char* what, int what_line) {
    for (int k = 0; k < 3; ++k) {
      const std::string_view word = next_word(/*same_line=*/true);
      if (word.empty()) {
        throw LineError(path, what_line, fmt::format("STL {} has {} number{} on its line, expected 3", what, k,
                                                     k == 1 ? "" : "s"));
      }
      if (!IsAssimpNumber(word)) {
        throw LineError(path, what_line, fmt::format("STL {}: '{}' is not a number", what, ForMessage(word)));
      }
    }
  };
  int facet_line = 0;  // the open facet's, 0 for none
  int vertices = 0;    // in the open facet
  const auto close_facet = [&] {
    if (facet_line != 0 && vertices != 3) {
      throw LineError(path, facet_line,
                      fmt::format("STL facet of {} vertices, expected 3 (a facet is a triangle: Assimp's STL reader "
                                  "would take the later file's vertices into the wrong triangles)",
                                  vertices));
    }
    facet_line = 0;
  };
  std::string_view word = next_word(false);
  for (;;) {  // one solid: `word` begins with "solid" (Assimp skips those 5 letters)
    if (word == "solid") next_word(/*same_line=*/true);  // its name, if any
    bool ended = false;
    for (word = next_word(false); !word.empty(); word = next_word(false)) {
      if (word == "facet") {
        close_facet();
        facet_line = word_line;
        vertices = 0;
        if (next_word(/*same_line=*/true) != "normal") {
          throw LineError(path, facet_line, "STL facet without 'normal' and its three numbers after it");
        }
        numbers_on_the_line("facet normal", facet_line);
      } else if (word == "vertex") {
        const int vertex_line = word_line;
        if (facet_line == 0) {
          throw LineError(path, vertex_line,
                          "STL vertex outside a facet (expected it between 'facet' and 'endfacet'; Assimp's STL "
                          "reader would drop it)");
        }
        if (++vertices > 3) {
          throw LineError(path, vertex_line,
                          fmt::format("STL vertex {} of the facet of line {}; a facet is a triangle (3 vertices), and "
                                      "Assimp's STL reader would drop this one and those after it",
                                      vertices, facet_line));
        }
        numbers_on_the_line("vertex", vertex_line);
        const size_t after = at;
        const int after_line = line;
        if (IsAssimpNumber(next_word(false))) {
          throw LineError(path, vertex_line, "STL vertex of more than 3 numbers (Assimp's STL reader would skip the "
                                             "rest)");
        }
        at = after, line = after_line;
      } else if (word == "endfacet") {
        close_facet();
      } else if (word.substr(0, 8) == "endsolid") {
        close_facet();
        while (!next_word(/*same_line=*/true).empty()) {  // its name
        }
        ended = true;
        break;
      }
    }
    close_facet();
    if (!ended) return;  // the file ended without "endsolid", which Assimp takes
    word = next_word(false);
    if (word.empty()) return;
    if (word.substr(0, 5) != "solid") {
      throw LineError(path, word_line,
                      fmt::format("'{}' after 'endsolid', expected the end of the file or another 'solid' "
                                  "(Assimp's STL reader ignores the rest of the file)",
                                  ForMessage(word)));
    }
  }
}

// Found by fuzzing: Assimp 5.2's Collada reader trusts each array's count. A float_array
// without one made it dereference a null pointer; one whose count read as less than the
// values it holds ("3?" for 36) made the accessors read past the array, and the mesh came
// out with coordinates such as 4.6e27 taken from other memory (valgrind). So each array
// element (float_array, int_array, ...) must have a whole-number count equal to the number
// of values it holds, and each accessor must lie within the array it reads, with a stride of
// at least its params (found by trying: a stride of 0 gave every vertex the first one's
// position). A primitive element (triangles, polylist, ...) with indices must have an input
// of semantic VERTEX:
// without one Assimp takes the index before each vertex's as its vertex, the first of them
// read 8 bytes before the index list (valgrind on a fuzzer's file), and its error named an
// index out of range ("Invalid data index (113/12)") instead of the missing input. A mesh's
// vertices must have an input of semantic POSITION (without one Assimp's error was
// "vector::_M_fill_insert"), and a primitive's p and vcount only whole numbers (on a word
// Assimp looped without end, and it took -1 as 0).
void CheckCollada(const std::string& path, const std::string& text) {
  if (text.rfind("PK\x03\x04", 0) == 0) return;  // a zipped Collada file (.zae): Assimp unpacks it
  const auto line_of = [&](ptrdiff_t offset) {
    const auto end = text.begin() + std::clamp<ptrdiff_t>(offset, 0, static_cast<ptrdiff_t>(text.size()));
    return 1 + static_cast<int>(std::count(text.begin(), end, '\n'));
  };
  pugi::xml_document document;
  const pugi::xml_parse_result parsed = document.load_buffer(text.data(), text.size());
  if (!parsed) {
    throw LineError(path, line_of(parsed.offset), fmt::format("Collada: {}, expected XML", parsed.description()));
  }
  std::unordered_map<std::string, uint64_t> values_of;  // array id -> its number of values
  std::vector<pugi::xml_node> accessors;
  const auto is_primitive = [](std::string_view element) {
    static const char* const kPrimitives[] = {"lines",    "linestrips", "polygons", "polylist",
                                              "triangles", "trifans",    "tristrips"};
    return std::any_of(std::begin(kPrimitives), std::end(kPrimitives), [&](const char* p) { return element == p; });
  };
  // Calls visit(word) for each word of `text`, the words separated by any XML white space (an
  // exporter may break an array's lines).
  const auto for_each_word = [](std::string_view text, const auto& visit) {
    const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
    for (size_t at = 0; at < text.size();) {
      if (blank(text[at])) {
        ++at;
        continue;
      }
      const size_t start = at;
      while (at < text.size() && !blank(text[at])) ++at;
      visit(text.substr(start, at - start));
    }
  };
  std::vector<pugi::xml_node> pending{document.document_element()};
  while (!pending.empty()) {
    const pugi::xml_node node = pending.back();
    pending.pop_back();
    for (pugi::xml_node child = node.first_child(); child; child = child.next_sibling()) {
      if (child.type() == pugi::node_element) pending.push_back(child);
    }
    const std::string_view name = node.name(), parent = node.parent().name();
    if (name == "accessor") accessors.push_back(node);
    if (is_primitive(name) && parent == "mesh" && !std::string_view(node.child_value("p")).empty() &&
        !node.find_child_by_attribute("input", "semantic", "VERTEX")) {
      throw LineError(path, line_of(node.offset_debug()),
                      fmt::format("Collada <{}> without an input of semantic VERTEX (expected <input "
                                  "semantic=\"VERTEX\" source=\"#...\" offset=\"...\"/>, the mesh's vertices; "
                                  "without it Assimp's Collada reader reads outside the file's indices)",
                                  name));
    }
    if ((name == "p" || name == "vcount") && is_primitive(parent)) {
      // Whole numbers, as Assimp's strtol10 reads them: at a word it cannot read it stays put
      // and loops, adding a 0 each time, without end; a negative index it takes as 0.
      for_each_word(node.child_value(), [&](std::string_view word) {
        if (IsDigits(word)) return;
        throw LineError(path, line_of(node.offset_debug()),
                        fmt::format("Collada <{}> of <{}> holds '{}', expected whole numbers (indices from 0){}",
                                    name, parent, ForMessage(word),
                                    word[0] == '-' ? "; Assimp's Collada reader takes a negative index as 0"
                                                   : "; Assimp's Collada reader loops without end on it"));
      });
    }
    if (name == "vertices" && parent == "mesh" &&
        !node.find_child_by_attribute("input", "semantic", "POSITION")) {
      throw LineError(path, line_of(node.offset_debug()),
                      "Collada <vertices> without an input of semantic POSITION (expected <input "
                      "semantic=\"POSITION\" source=\"#...\"/>, the positions' source; without it Assimp's "
                      "Collada reader fails with \"vector::_M_fill_insert\")");
    }
    static const char* const kArrays[] = {"float_array", "int_array",   "bool_array", "Name_array",
                                          "IDREF_array", "SIDREF_array", "token_array"};
    if (std::none_of(std::begin(kArrays), std::end(kArrays), [&](const char* a) { return name == a; })) continue;
    const pugi::xml_attribute count = node.attribute("count");
    if (!count) {
      throw LineError(path, line_of(node.offset_debug()), fmt::format("Collada {} without its count (expected count=\"N\", its number "
                                              "of values)",
                                              name));
    }
    uint64_t values = 0;
    for_each_word(node.child_value(), [&](std::string_view) { ++values; });
    const std::string declared = count.value();
    if (!IsDigits(declared) || std::strtoull(declared.c_str(), nullptr, 10) != values) {
      throw LineError(path, line_of(node.offset_debug()), fmt::format("Collada {} with count \"{}\" holds {} values (expected its count "
                                              "to be the number of its values)",
                                              name, ForMessage(declared), values));
    }
    if (node.attribute("id")) values_of[node.attribute("id").value()] = values;
  }
  for (const pugi::xml_node& accessor : accessors) {
    const std::string source = accessor.attribute("source").value();
    if (source.empty() || source[0] != '#') continue;  // an array in another file: Assimp reports it
    const auto array = values_of.find(source.substr(1));
    if (array == values_of.end()) continue;
    const auto number = [&](const char* attribute, const char* fallback) {
      const std::string value = accessor.attribute(attribute).as_string(fallback);
      if (!IsDigits(value)) {
        throw LineError(path, line_of(accessor.offset_debug()),
                        fmt::format("Collada accessor's {} \"{}\", expected a whole number", attribute,
                                    ForMessage(value)));
      }
      return std::strtoull(value.c_str(), nullptr, 10);
    };
    const uint64_t count = number("count", ""), stride = number("stride", "1"), offset = number("offset", "0");
    // Each entry takes at least one value per param (a stride of 0 gave every vertex the first
    // one's position, silently).
    uint64_t params = 0;
    for (pugi::xml_node param = accessor.child("param"); param; param = param.next_sibling("param")) ++params;
    if (stride == 0 || stride < params) {
      throw LineError(path, line_of(accessor.offset_debug()),
                      fmt::format("Collada accessor's stride {} is below its {} param{}, expected at least one value "
                                  "per param in each entry",
                                  stride, params, params == 1 ? "" : "s"));
    }
    const double needed = count == 0 ? 0.0 : double(offset) + double(count) * double(stride);
    if (needed > double(array->second)) {
      throw LineError(path, line_of(accessor.offset_debug()),
                      fmt::format("Collada accessor of {} entries of {} from value {} reads past its source '{}', "
                                  "which holds {} values",
                                  count, stride, offset, ForMessage(source.substr(1), 80), array->second));
    }
  }
}

// At least "0 0 0\n" per vertex and "3 0 1 2\n" per face: counts Assimp would allocate for
// that the file cannot hold are refused before it allocates.
void CheckOffCountsFitTheFile(const std::string& path, const OffCounts& counts, uintmax_t file_size) {
  const double minimum_bytes = 6.0 * counts.vertices + 8.0 * counts.faces;
  if (minimum_bytes > double(file_size)) {
    throw FileError(path, fmt::format("its header declares {} vertices and {} faces, needing at least {:.0f} bytes, "
                                      "but the file has {} bytes (truncated or absurd counts)",
                                      counts.vertices, counts.faces, minimum_bytes, file_size));
  }
}

// Runs the check of `ext`, FormatToCheck's answer for the file ("" for none), on the file.
// Returns an FBX file's check: the frame it declares (FBX's default frame for one too large to
// read) and its warnings.
std::optional<FbxCheck> CheckFileForAssimp(const std::string& path, const std::string& ext, uintmax_t file_size) {
  if (ext.empty()) return std::nullopt;
  // The checked files are read in full for their checks; files in the gigabytes are not
  // (Assimp's own limits apply there).
  constexpr uintmax_t kLargestReadInFull = uintmax_t(1) << 31;
  if (ext == ".stl") {  // a binary one, the common kind, is not read for the check
    std::ifstream in(path, std::ios::binary);
    std::string head(84, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<size_t>(in.gcount()));
    if (AssimpReadsStlAsBinary(head, file_size)) return std::nullopt;
  }
  if (file_size <= kLargestReadInFull) {
    const std::string text = ReadFileToString(path);
    if (ext == ".ply") CheckPly(path, text);
    if (ext == ".obj") CheckObj(path, text);
    if (ext == ".dae") CheckCollada(path, text);
    if (ext == ".stl") CheckAsciiStl(path, text);
    if (ext == ".fbx") return CheckFbx(path, text);
    if (ext == ".gltf") {  // the JSON: the whole file, or a binary glTF 2's first chunk if it is JSON
      std::string_view json = text;
      if (text.rfind("glTF", 0) == 0) {
        constexpr uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
        if (text.size() < 20 || LittleEndian<uint32_t>(text, 4) != 2 || LittleEndian<uint32_t>(text, 16) != kJsonChunk) {
          return std::nullopt;
        }
        json = std::string_view(text).substr(20, LittleEndian<uint32_t>(text, 12));
      }
      CheckGltfJson(path, json);
    }
    if (ext == ".off") {  // its header and its lines
      const OffCounts counts = ReadOffCounts(text);
      CheckOffCountsFitTheFile(path, counts, file_size);
      CheckOffBody(path, text, counts);
    }
    return std::nullopt;
  }
  if (ext == ".fbx") return FbxCheck{};
  if (ext != ".off") return std::nullopt;
  // Of a larger OFF file only the counts are checked, from its first bytes, where they lie
  // unless comment lines come first.
  std::ifstream in(path, std::ios::binary);
  std::string head(64 * 1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  const OffCounts counts = ReadOffCounts(head);
  if (!counts.ends_in_header) CheckOffCountsFitTheFile(path, counts, file_size);
  return std::nullopt;
}

// Whether Assimp's reader of `format` (an extension) returns every file y up, whatever the file
// says: its Collada reader applies a file's <up_axis> (a SketchUp file's Z_UP included) and
// unit, its 3DS reader turns the format's z up (3ds Max's) to y up.
bool ReaderTurnsFilesYUp(const std::string& format) { return format == ".dae" || format == ".3ds"; }

// The extension of the format `chosen` (ImporterReadFileUses) reads, for the up axis: what
// FormatToCheck says, or ".3ds".
std::string ReaderFormat(const Assimp::BaseImporter* chosen) {
  const std::string checked = FormatToCheck(chosen);
  if (!checked.empty() || chosen == nullptr) return checked;
  return ListsExtension(chosen->GetInfo(), "3ds") ? ".3ds" : "";
}

// The up axis of a file that `format` (ReaderFormat's answer, or an extension) reads with
// UpAxis::kAuto: y for glTF, as its specification has it, and for the formats whose reader
// turns files y up (ReaderTurnsFilesYUp); y for FBX too, its default frame (ImportMesh reads
// the frame an FBX file declares); z for the rest.
UpAxis AutoUpAxis(const std::string& format) {
  return format == ".gltf" || format == ".glb" || format == ".fbx" || ReaderTurnsFilesYUp(format) ? UpAxis::kY
                                                                                                   : UpAxis::kZ;
}

// Assimp's read of `path` and the conversion of its scene: the meshes with triangles, their
// vertices, normals (not an STL's), first texture coordinates and material groups, unwelded.
TriangleMesh ReadWithAssimp(Assimp::Importer* importer, const std::string& path) {
  importer->SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer->ReadFile(
      path, aiProcess_Triangulate | aiProcess_SortByPType |
                aiProcess_PreTransformVertices | aiProcess_ValidateDataStructure);
  if (scene == nullptr) {
    std::string reason = importer->GetErrorString();
    if (reason.find("bad_alloc") != std::string::npos) {
      reason = "it declares more data than can be allocated (absurd element count?)";
    } else if (reason.rfind("No suitable reader found", 0) == 0) {
      // Assimp's own text repeats the path; say what was expected instead.
      reason = fmt::format("no importer reads it, by its extension '{}' or its content; expected a mesh "
                           "(.ply, .obj, .stl, .off, .gltf, .glb, .fbx, .dae, .3ds or another format "
                           "Assimp reads)",
                           Extension(path));
    }
    throw FileError(path, "cannot read mesh: " + reason);
  }
  // STL stores one facet normal per corner, which carries nothing that the faces do not and
  // is often wrong; dropping it lets the corners weld and the repair compute real normals.
  const bool keep_normals = Extension(path) != ".stl";
  TriangleMesh mesh;
  std::vector<int> material_of_ai(scene->mNumMaterials, -1);
  bool all_have_normals = true, all_have_uvs = true;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* ai = scene->mMeshes[m];
    if (ai->mNumFaces == 0 || !(ai->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    all_have_normals = all_have_normals && keep_normals && ai->HasNormals();
    all_have_uvs = all_have_uvs && ai->HasTextureCoords(0);
  }
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* ai = scene->mMeshes[m];
    if (ai->mNumFaces == 0 || !(ai->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    int material = 0;
    if (ai->mMaterialIndex < scene->mNumMaterials) {
      int& slot = material_of_ai[ai->mMaterialIndex];
      if (slot < 0) {
        aiString name;
        std::string material_name = fmt::format("material_{}", ai->mMaterialIndex);
        if (scene->mMaterials[ai->mMaterialIndex]->Get(AI_MATKEY_NAME, name) == AI_SUCCESS &&
            name.length > 0) {
          material_name = name.C_Str();
        }
        slot = mesh.MaterialIndex(material_name);
      }
      material = slot;
    } else {
      material = mesh.MaterialIndex("default");
    }
    const int offset = static_cast<int>(mesh.positions.size());
    for (unsigned v = 0; v < ai->mNumVertices; ++v) {
      const aiVector3D& p = ai->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        throw FileError(path, fmt::format("vertex {} has a non-finite coordinate", offset + v));
      }
      mesh.positions.emplace_back(p.x, p.y, p.z);
      if (all_have_normals) {
        const aiVector3D& n = ai->mNormals[v];
        Vec3f normal(n.x, n.y, n.z);
        mesh.normals.push_back(normal.allFinite() && normal.norm() > 0 ? Vec3f(normal.normalized())
                                                                      : Vec3f(0, 0, 1));
      }
      if (all_have_uvs) {
        const aiVector3D& uv = ai->mTextureCoords[0][v];
        mesh.uvs.emplace_back(std::isfinite(uv.x) ? uv.x : 0.f, std::isfinite(uv.y) ? uv.y : 0.f);
      }
    }
    for (unsigned f = 0; f < ai->mNumFaces; ++f) {
      const aiFace& face = ai->mFaces[f];
      if (face.mNumIndices != 3) continue;
      Vec3i tri;
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= ai->mNumVertices) {
          throw FileError(path, fmt::format("face {} refers to vertex {} of {}", f, face.mIndices[k],
                                            ai->mNumVertices));
        }
        tri[k] = offset + static_cast<int>(face.mIndices[k]);
      }
      mesh.triangles.push_back(tri);
      mesh.material_ids.push_back(material);
    }
  }
  return mesh;
}

// The name an importer's description gives ("Stanford Polygon Library (PLY) Importer"), or "".
std::string MeshImporterName(const Assimp::BaseImporter* importer) {
  return importer != nullptr && importer->GetInfo() != nullptr && importer->GetInfo()->mName != nullptr
             ? importer->GetInfo()->mName
             : "";
}

}  // namespace

TriangleMesh ImportMesh(const std::string& path, const MeshImportOptions& options, MeshImportReport* report) {
  if (!(std::isfinite(options.unit_scale) && options.unit_scale > 0)) {
    throw FileError(path, fmt::format("unit scale {} must be finite and > 0", options.unit_scale));
  }
  if (!(options.reader_time_limit_s >= 0)) {
    throw FileError(path, fmt::format("reader time limit {} s must be > 0, or 0 for the automatic one",
                                      options.reader_time_limit_s));
  }
  CheckRegularFile(path, "a mesh file");
  std::error_code ec;
  const uintmax_t file_size = std::filesystem::file_size(path, ec);
  if (file_size == 0) throw FileError(path, "is empty, expected a mesh");
  // Found by valgrind on a fuzz campaign's inputs: on a 1-byte file named .gltf or .glb, one of
  // Assimp's content probes reads bytes the file never gave it. No format holds a triangle in
  // fewer bytes than this (the shortest, an OBJ's three v lines and an f line, takes 31).
  constexpr uintmax_t kShortestMesh = 16;
  if (file_size < kShortestMesh) {
    throw FileError(path, fmt::format("is {} byte{}, too short to hold a mesh", file_size, file_size == 1 ? "" : "s"));
  }
  CheckGlbHeader(path, file_size);
  Assimp::Importer importer;
  const auto removed = NarrowContentDetection(&importer, path);
  const Assimp::BaseImporter* chosen = ImporterReadFileUses(importer, path);
  const std::string format = FormatToCheck(chosen);
  const std::optional<FbxCheck> fbx_check = CheckFileForAssimp(path, format, file_size);
  const std::optional<FbxFrame> fbx_frame = fbx_check ? std::optional<FbxFrame>(fbx_check->frame) : std::nullopt;

  const double time_limit_s =
      options.reader_time_limit_s > 0 ? options.reader_time_limit_s : ReaderTimeLimit(file_size);
  TriangleMesh mesh = options.isolate_reader
                          ? ReadMeshInChildProcess(path, MeshImporterName(chosen),
                                                   [&] { return ReadWithAssimp(&importer, path); }, time_limit_s)
                          : ReadWithAssimp(&importer, path);
  if (mesh.triangles.empty()) throw FileError(path, "contains no triangles");
  WeldIdenticalVertices(&mesh);

  // Convert to metres and z up: a y-up file's (x, y, z) becomes (x, -z, y); an FBX file's
  // coordinates from the frame it declares, in its unit, unless the caller says its up axis.
  using FrameFrom = MeshImportReport::FrameFrom;
  const std::string reader_format = ReaderFormat(chosen);
  MeshImportReport read;
  read.reader = MeshImporterName(chosen);
  if (fbx_check) read.warnings = fbx_check->warnings;
  for (const std::string& warning : read.warnings) LogWarning("{}", warning);
  read.unit_scale = options.unit_scale;
  read.frame_from = options.up_axis != UpAxis::kAuto   ? FrameFrom::kCaller
                    : fbx_frame                        ? FrameFrom::kFile
                    : ReaderTurnsFilesYUp(reader_format) ? FrameFrom::kReader
                                                         : FrameFrom::kFormat;
  if (read.frame_from == FrameFrom::kFile) {
    read.world_from_file = fbx_frame->world_from_file;
  } else if ((read.frame_from == FrameFrom::kCaller ? options.up_axis : AutoUpAxis(reader_format)) == UpAxis::kY) {
    read.world_from_file = Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitX()).toRotationMatrix();
  }
  if (fbx_frame) read.metres_per_unit = fbx_frame->metres_per_unit;
  const double scale = read.metres_per_unit * options.unit_scale;
  // A mirror (left-handed file axes) is the rotation -world_from_file and a negative scale.
  const bool mirror = read.world_from_file.determinant() < 0;
  mesh.Transform(Rigid3d(mirror ? Mat3d(-read.world_from_file) : read.world_from_file, Vec3d::Zero()),
                 mirror ? -scale : scale);
  for (const Vec3f& p : mesh.positions) {
    if (!p.allFinite()) throw FileError(path, "coordinates overflow after unit scaling");
  }
  mesh.Validate();
  if (report != nullptr) *report = read;
  return mesh;
}

std::string DescribeFrame(const MeshImportReport& report) {
  // The file axis (with its sign) that becomes the world's `world_axis` * `sign`.
  const auto file_axis = [&](int world_axis, double sign) {
    for (int j = 0; j < 3; ++j) {
      const double value = sign * report.world_from_file(world_axis, j);
      if (std::abs(value) > 0.5) return fmt::format("{}{}", value > 0 ? '+' : '-', "xyz"[j]);
    }
    return std::string("?");
  };
  std::string unit = fmt::format("1 unit = {:g} m", report.metres_per_unit);
  for (const auto& [metres, name] : {std::pair{1.0, "metres"}, {0.01, "centimetres"}, {0.001, "millimetres"},
                                     {0.0254, "inches"}, {0.3048, "feet"}}) {
    if (std::abs(report.metres_per_unit - metres) <= 1e-9 * metres) unit = name;
  }
  using FrameFrom = MeshImportReport::FrameFrom;
  const char* from = report.frame_from == FrameFrom::kCaller   ? "the caller's up axis"
                     : report.frame_from == FrameFrom::kFile   ? "the file's GlobalSettings"
                     : report.frame_from == FrameFrom::kReader ? "as Assimp's reader returns every file of its format"
                                                               : "the format's convention";
  return fmt::format("{} up, {} to the front, {} ({}){}{}", file_axis(2, 1), file_axis(1, -1), unit, from,
                     report.world_from_file.determinant() < 0 ? ", left-handed: mirrored" : "",
                     report.unit_scale != 1.0 ? fmt::format(", times {:g} (unit scale)", report.unit_scale) : "");
}

double ReaderTimeLimit(uintmax_t file_bytes) { return 60.0 + 2.0 * static_cast<double>(file_bytes) / 1e6; }

std::string MeshImporterFor(const std::string& path) {
  Assimp::Importer importer;
  const auto removed = NarrowContentDetection(&importer, path);
  return MeshImporterName(ImporterReadFileUses(importer, path));
}

const char* UpAxisName(UpAxis up_axis) {
  return up_axis == UpAxis::kY ? "y" : up_axis == UpAxis::kZ ? "z" : "auto";
}

std::optional<UpAxis> UpAxisFromName(const std::string& name) {
  for (const UpAxis up_axis : {UpAxis::kAuto, UpAxis::kZ, UpAxis::kY}) {
    if (name == UpAxisName(up_axis)) return up_axis;
  }
  return std::nullopt;
}

UpAxis ResolvedUpAxis(const std::string& path, UpAxis up_axis) {
  return up_axis != UpAxis::kAuto ? up_axis : AutoUpAxis(Extension(path));
}

void ExportMesh(const std::string& path, const TriangleMesh& mesh) {
  mesh.Validate();
  const std::string ext = Extension(path);
  std::string format;
  if (ext == ".ply") format = "plyb";
  else if (ext == ".obj") format = "obj";
  else if (ext == ".stl") format = "stlb";
  else if (ext == ".glb") format = "glb2";
  else throw FileError(path, "unknown mesh extension, expected .ply, .obj, .stl or .glb");
  // A z-up (x, y, z) is glTF's y-up (x, z, -y): the inverse of ImportMesh's rotation.
  const bool y_up = ResolvedUpAxis(path, UpAxis::kAuto) == UpAxis::kY;
  auto file_vector = [y_up](const Vec3f& v) {
    return y_up ? aiVector3D(v.x(), v.z(), -v.y()) : aiVector3D(v.x(), v.y(), v.z());
  };

  // Build an aiScene with one mesh per material group.
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode();
  const unsigned num_groups = static_cast<unsigned>(std::max<size_t>(mesh.material_names.size(), 1));
  scene->mNumMaterials = num_groups;
  scene->mMaterials = new aiMaterial*[num_groups];
  scene->mNumMeshes = num_groups;
  scene->mMeshes = new aiMesh*[num_groups];
  scene->mRootNode->mNumMeshes = num_groups;
  scene->mRootNode->mMeshes = new unsigned[num_groups];
  for (unsigned g = 0; g < num_groups; ++g) {
    scene->mMaterials[g] = new aiMaterial();
    const aiString name(g < mesh.material_names.size() ? mesh.material_names[g] : "default");
    scene->mMaterials[g]->AddProperty(&name, AI_MATKEY_NAME);
    scene->mRootNode->mMeshes[g] = g;
    std::vector<size_t> faces;
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      if (static_cast<unsigned>(mesh.material_ids[t]) == g) faces.push_back(t);
    }
    aiMesh* ai = new aiMesh();
    scene->mMeshes[g] = ai;
    ai->mMaterialIndex = g;
    ai->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    // Corners are unshared per group to keep the exporter simple; importers re-join them.
    ai->mNumVertices = static_cast<unsigned>(faces.size() * 3);
    ai->mVertices = new aiVector3D[ai->mNumVertices];
    if (mesh.has_normals()) ai->mNormals = new aiVector3D[ai->mNumVertices];
    if (mesh.has_uvs()) {
      ai->mTextureCoords[0] = new aiVector3D[ai->mNumVertices];
      ai->mNumUVComponents[0] = 2;
    }
    ai->mNumFaces = static_cast<unsigned>(faces.size());
    ai->mFaces = new aiFace[faces.size()];
    for (size_t f = 0; f < faces.size(); ++f) {
      aiFace& face = ai->mFaces[f];
      face.mNumIndices = 3;
      face.mIndices = new unsigned[3];
      for (int k = 0; k < 3; ++k) {
        const unsigned corner = static_cast<unsigned>(f * 3 + k);
        const int v = mesh.triangles[faces[f]][k];
        face.mIndices[k] = corner;
        ai->mVertices[corner] = file_vector(mesh.positions[v]);
        if (mesh.has_normals()) ai->mNormals[corner] = file_vector(mesh.normals[v]);
        if (mesh.has_uvs()) ai->mTextureCoords[0][corner] = aiVector3D(mesh.uvs[v].x(), mesh.uvs[v].y(), 0);
      }
    }
  }
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), format);
  if (blob == nullptr) {
    throw FileError(path, fmt::format("cannot export mesh: {}", exporter.GetErrorString()));
  }
  // The first blob is the file itself; OBJ adds a material library named after the file.
  const std::filesystem::path target(path);
  for (const aiExportDataBlob* b = blob; b != nullptr; b = b->next) {
    std::string out_path = path;
    if (b != blob) {
      out_path = (target.parent_path() / (target.stem().string() + "." + b->name.C_Str())).string();
    }
    WriteFileAtomically(out_path, std::string_view(static_cast<const char*>(b->data), b->size));
  }
}

}  // namespace shaderlamps
