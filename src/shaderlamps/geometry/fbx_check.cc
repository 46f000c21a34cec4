#include "shaderlamps/geometry/fbx_check.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "shaderlamps/core/error.h"
#include "shaderlamps/geometry/assimp_words.h"

namespace shaderlamps {
namespace {

// Deeper than any FBX file nests (its schema goes some six levels down). Assimp's tokenizers
// and parser recurse once per level, so a few hundred thousand levels overflow its stack.
constexpr int kMaxNesting = 64;

// Assimp's ParseTokenAsFloat copies an ASCII number into a buffer of 31 characters; it read a
// longer one as 0.
constexpr size_t kLongestAsciiNumber = 31;

// The oldest FBX version Assimp reads (FBX 2011); it refuses older files by name.
constexpr int64_t kOldestReadVersion = 7100;

// zlib's deflate expands at most about 1032-fold, so a compressed array declaring more
// elements than that is broken (and would have Assimp allocate what it declares).
constexpr uint64_t kLargestInflation = 1032;

// A node of the file's tree: a key, its values and the nodes of its scope.
struct Node {
  std::string_view name;
  size_t at = 0;             // ASCII: its line; binary: its record's byte offset
  std::string_view values;   // ASCII: the text from its first value to its last; binary: its property records
  size_t values_at = 0;      // ASCII: the line that text begins on; binary: the records' byte offset
  uint64_t value_count = 0;  // binary: the number of property records
  std::vector<Node> children;

  const Node* Child(std::string_view child_name) const {
    for (const Node& child : children) {
      if (child.name == child_name) return &child;
    }
    return nullptr;
  }
};

// One value of a node. ASCII: a word or a string; binary: a property record.
struct Value {
  char type = 0;          // ASCII: 'w' a word, 's' a string; binary: the record's type code
  std::string_view data;  // a word, a string's text (no quotes or length), a scalar's or an array's bytes
  size_t at = 0;          // its line or byte offset
};

// An ASCII FBX's tokens, as Assimp's Tokenize splits the text: blanks and line ends separate,
// ';' starts a comment to the line's end, a string runs between double quotes (across lines),
// '{', '}' and ',' stand alone, and a word directly followed by ':' is a key.
class AsciiLexer {
 public:
  struct Token {
    enum Kind { kEnd, kKey, kWord, kString, kOpen, kClose, kComma } kind = kEnd;
    std::string_view text;  // a string's without the quotes
    std::string_view raw;   // as it stands in the file
    size_t line = 0;
  };

  // `fail(line, message)` throws.
  template <typename Fail>
  AsciiLexer(std::string_view text, size_t first_line, const Fail& fail)
      : text_(text), line_(first_line), fail_(fail) {}

  Token Next() {
    SkipBlanksAndComments();
    Token token;
    token.line = line_;
    if (at_ == text_.size()) return token;
    const size_t start = at_;
    const char c = text_[at_];
    const auto single = [&](Token::Kind kind) {
      ++at_;
      token.kind = kind;
      token.text = token.raw = text_.substr(start, 1);
      return token;
    };
    if (c == '{') return single(Token::kOpen);
    if (c == '}') return single(Token::kClose);
    if (c == ',') return single(Token::kComma);
    if (c == ':') fail_(line_, "a ':' after no key (expected a name right before it)");
    if (c == '"') {
      const size_t close = text_.find('"', start + 1);
      if (close == std::string_view::npos) fail_(line_, "a string that is never closed (no second '\"')");
      for (size_t i = start; i < close; ++i) line_ += text_[i] == '\n';
      at_ = close + 1;
      token.kind = Token::kString;
      token.text = text_.substr(start + 1, close - start - 1);
      token.raw = text_.substr(start, close + 1 - start);
      return token;
    }
    while (at_ < text_.size() && IsWordByte(text_[at_])) ++at_;
    token.text = token.raw = text_.substr(start, at_ - start);
    if (at_ < text_.size() && text_[at_] == '"') {
      fail_(line_, fmt::format("a '\"' inside the word '{}' (a string must stand alone)", ForMessage(token.text)));
    }
    token.kind = Token::kWord;
    if (at_ < text_.size() && text_[at_] == ':') {
      ++at_;
      token.kind = Token::kKey;
    }
    return token;
  }

 private:
  // Assimp's IsSpaceOrNewLine (NUL aside: the check refuses it first).
  static bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f'; }

  // Whether byte `c` continues a word: neither a blank nor one of ; { } , : ". A table, as the
  // lexer asks it of nearly every byte of the file.
  static bool IsWordByte(char c) {
    static const std::array<bool, 256> kTable = [] {
      std::array<bool, 256> table{};
      for (int b = 0; b < 256; ++b) {
        const char byte = static_cast<char>(b);
        table[b] = !IsBlank(byte) && std::string_view(";{},:\"").find(byte) == std::string_view::npos;
      }
      return table;
    }();
    return kTable[static_cast<unsigned char>(c)];
  }

  void SkipBlanksAndComments() {
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (c == ';') {
        while (at_ < text_.size() && text_[at_] != '\n') ++at_;
      } else if (IsBlank(c)) {
        line_ += c == '\n';
        ++at_;
      } else {
        return;
      }
    }
  }

  std::string_view text_;
  size_t at_ = 0;
  size_t line_;
  std::function<void(size_t, const std::string&)> fail_;
};

class FbxChecker {
 public:
  FbxChecker(const std::string& path, std::string_view file)
      : path_(path), file_(file), binary_(file.substr(0, 18) == "Kaydara FBX Binary") {}

  FbxCheck Run() {
    if (binary_) {
      ReadBinaryTree();
    } else {
      ReadAsciiTree();
    }
    const Node* header = Root("FBXHeaderExtension");
    const Node* version_node = header != nullptr ? header->Child("FBXVersion") : nullptr;
    const std::optional<int64_t> version = version_node != nullptr ? FirstInteger(*version_node) : std::nullopt;
    if (!version || *version < kOldestReadVersion) return {};  // Assimp refuses the file, naming why
    if (const Node* objects = Root("Objects")) {
      for (const Node& object : objects->children) {
        if (object.name != "Geometry") continue;
        const std::vector<Value> values = Values(object);
        if (values.size() >= 3 && AsString(values[2]) == "Mesh") CheckMeshGeometry(object, values);
      }
    }
    CheckModelConnections();
    return {.frame = ReadFrame(), .warnings = std::move(warnings_)};
  }

 private:
  [[noreturn]] void Fail(size_t at, const std::string& message) const {
    throw FileError(path_, fmt::format("FBX {} {}: {}", binary_ ? "byte" : "line", at, message));
  }

  void Warn(size_t at, const std::string& message) {
    warnings_.push_back(fmt::format("{}: FBX {} {}: {}", path_, binary_ ? "byte" : "line", at, message));
  }

  const Node* Root(std::string_view name) const {
    for (const Node& node : roots_) {
      if (node.name == name) return &node;
    }
    return nullptr;
  }

  // ---- the tree, binary: Assimp's TokenizeBinary and its ReadScope ----

  void ReadBinaryTree() {
    constexpr size_t kHeader = 27;  // the magic, 5 bytes, the version word
    if (file_.size() < kHeader) Fail(0, fmt::format("a binary FBX of {} bytes, shorter than its 27-byte header", file_.size()));
    is64_ = LittleEndian<uint32_t>(file_, 23) >= 7500;
    size_t cursor = kHeader;
    // The top level ends with a null record; a footer Assimp does not read follows it.
    while (cursor < file_.size()) {
      if (!ReadBinaryNode(&cursor, file_.size(), &roots_, 0)) break;
    }
  }

  // Reads the node record at `*cursor`, which with its scope must end by `end`, into `nodes`.
  // Returns false at a null record (end offset 0) of the top level.
  bool ReadBinaryNode(size_t* cursor, size_t end, std::vector<Node>* nodes, int depth) {
    const size_t at = *cursor;
    const size_t word = is64_ ? 8 : 4;
    const char* within = depth == 0 ? "the file" : "its parent's scope";
    const auto read_word = [&](const char* what) -> uint64_t {
      if (end - *cursor < word) Fail(at, fmt::format("the node record ends before its {} ({} ends at byte {})", what, within, end));
      const uint64_t value = is64_ ? LittleEndian<uint64_t>(file_, *cursor) : LittleEndian<uint32_t>(file_, *cursor);
      *cursor += word;
      return value;
    };
    const uint64_t end_offset = read_word("end offset");
    if (end_offset == 0) {
      if (depth == 0) return false;
      Fail(at, "a null record (end offset 0) inside a scope, expected a node record");
    }
    if (end_offset > end) {
      Fail(at, fmt::format("the node record's end offset {} lies past the end of {} (byte {})", end_offset, within, end));
    }
    const uint64_t count = read_word("property count");
    const uint64_t length = read_word("property list length");
    if (end_offset < *cursor + 1) Fail(at, fmt::format("the node record's end offset {} lies before its name", end_offset));
    const size_t name_length = static_cast<unsigned char>(file_[*cursor]);
    *cursor += 1;
    if (end_offset - *cursor < name_length) {
      Fail(at, fmt::format("the node record's name of {} bytes runs past its end offset {}", name_length, end_offset));
    }
    Node node;
    node.at = at;
    node.name = file_.substr(*cursor, name_length);
    *cursor += name_length;
    if (length > end_offset - *cursor) {
      Fail(at, fmt::format("{}'s property list of {} bytes runs past the record's end offset {}", ForMessage(node.name),
                           length, end_offset));
    }
    node.values = file_.substr(*cursor, length);
    node.values_at = *cursor;
    node.value_count = count;
    size_t property = 0;
    for (uint64_t i = 0; i < count; ++i) property = SkipProperty(node, property);
    if (property != length) {
      Fail(at, fmt::format("{}'s {} properties take {} bytes, not the {} its record declares", ForMessage(node.name),
                           count, property, length));
    }
    *cursor += length;
    const size_t sentinel = 3 * word + 1;  // the null record closing a scope
    if (*cursor < end_offset) {
      if (end_offset - *cursor < sentinel) {
        Fail(at, fmt::format("{}'s scope of {} bytes is too short for the {}-byte null record that closes it",
                             ForMessage(node.name), end_offset - *cursor, sentinel));
      }
      if (depth + 1 > kMaxNesting) Fail(at, fmt::format("nodes nested more than {} deep", kMaxNesting));
      const size_t scope_end = end_offset - sentinel;
      while (*cursor < scope_end) ReadBinaryNode(cursor, scope_end, &node.children, depth + 1);
      if (file_.substr(scope_end, sentinel).find_first_not_of('\0') != std::string_view::npos) {
        Fail(scope_end, fmt::format("the null record closing {}'s scope holds bytes that are not 0", ForMessage(node.name)));
      }
      *cursor = end_offset;
    }
    nodes->push_back(std::move(node));
    return true;
  }

  // The offset within node.values past the property record at `at`, as Assimp's ReadData
  // reads its type code and size.
  size_t SkipProperty(const Node& node, size_t at) const {
    const std::string_view records = node.values;
    const size_t where = node.values_at + at;
    const auto need = [&](size_t bytes) {
      if (records.size() - at < bytes) {
        Fail(where, fmt::format("{}'s property record runs past its property list", ForMessage(node.name)));
      }
    };
    need(1);
    const char type = records[at];
    at += 1;
    switch (type) {
      case 'C': need(1); return at + 1;
      case 'Y': need(2); return at + 2;
      case 'I': case 'F': need(4); return at + 4;
      case 'D': case 'L': need(8); return at + 8;
      case 'S': case 'R': {
        need(4);
        const uint32_t length = LittleEndian<uint32_t>(records, at);
        need(4 + size_t(length));
        return at + 4 + length;
      }
      case 'f': case 'd': case 'l': case 'i': case 'b': {
        need(12);
        const uint64_t count = LittleEndian<uint32_t>(records, at);
        const uint32_t encoding = LittleEndian<uint32_t>(records, at + 4);
        const uint32_t stored = LittleEndian<uint32_t>(records, at + 8);
        need(12 + size_t(stored));
        if (encoding == 0 && count * ArrayStride(type) != stored) {
          Fail(where, fmt::format("{}'s array of {} elements of {} bytes is stored in {} bytes", ForMessage(node.name),
                                  count, ArrayStride(type), stored));
        }
        return at + 12 + stored;
      }
      default:
        Fail(where, fmt::format("{}'s property has the unknown type code 0x{:02x} (expected one of C Y I F D L S R f d "
                                "l i b)", ForMessage(node.name), static_cast<unsigned char>(type)));
    }
  }

  static size_t ArrayStride(char type) { return type == 'd' || type == 'l' ? 8 : type == 'b' ? 1 : 4; }

  // ---- the tree, ASCII: Assimp's Tokenize, then its Parser's scopes and elements ----

  void ReadAsciiTree() {
    // Assimp reads the text up to its first NUL byte: NUL bytes may pad the end, no more.
    std::string_view text = file_;
    if (const size_t nul = text.find('\0'); nul != std::string_view::npos) {
      if (text.find_first_not_of('\0', nul) != std::string_view::npos) {
        Fail(LineOf(nul), "a NUL byte before more text (Assimp's reader stops at it and drops the rest)");
      }
      text = text.substr(0, nul);
    }
    AsciiLexer lexer(text, 1, [this](size_t line, const std::string& message) { Fail(line, message); });
    AsciiLexer::Token next = lexer.Next();
    ReadAsciiScope(&lexer, &next, &roots_, 0, 0);
  }

  size_t LineOf(size_t offset) const {
    return 1 + static_cast<size_t>(std::count(file_.begin(), file_.begin() + static_cast<ptrdiff_t>(offset), '\n'));
  }

  // Reads the nodes of a scope (the top level, depth 0) from `*token` on, up to and with its
  // closing '}', into `nodes`; `*token` is then the token after it.
  void ReadAsciiScope(AsciiLexer* lexer, AsciiLexer::Token* token, std::vector<Node>* nodes, int depth,
                      size_t open_line) {
    using Token = AsciiLexer::Token;
    for (;;) {
      if (token->kind == Token::kEnd) {
        if (depth == 0) return;
        Fail(open_line, "the '{' on this line is never closed");
      }
      if (token->kind == Token::kClose) {
        const size_t line = token->line;
        *token = lexer->Next();
        if (depth == 0 && token->kind != Token::kEnd) {
          Fail(line, "a '}' that closes no '{' before more text (Assimp's reader stops there and drops the rest)");
        }
        return;
      }
      if (token->kind != Token::kKey) {
        Fail(token->line, fmt::format("expected a key (a name and ':'), found '{}'", ForMessage(token->raw)));
      }
      Node node;
      node.name = token->text;
      node.at = token->line;
      const char* first = nullptr;
      const char* last = nullptr;
      for (*token = lexer->Next();; *token = lexer->Next()) {
        if (token->kind == Token::kWord || token->kind == Token::kString) {
          if (first == nullptr) {
            first = token->raw.data();
            node.values_at = token->line;
          }
          last = token->raw.data() + token->raw.size();
        } else if (token->kind != Token::kComma) {
          break;
        }
      }
      if (first != nullptr) node.values = std::string_view(first, static_cast<size_t>(last - first));
      if (token->kind == Token::kOpen) {
        if (depth + 1 > kMaxNesting) Fail(token->line, fmt::format("scopes nested more than {} deep", kMaxNesting));
        const size_t line = token->line;
        *token = lexer->Next();
        ReadAsciiScope(lexer, token, &node.children, depth + 1, line);
      }
      nodes->push_back(std::move(node));
    }
  }

  // ---- values ----

  std::vector<Value> Values(const Node& node) const {
    std::vector<Value> values;
    if (binary_) {
      size_t at = 0;
      for (uint64_t i = 0; i < node.value_count; ++i) {
        const size_t next = SkipProperty(node, at);
        Value value{node.values[at], node.values.substr(at + 1, next - at - 1), node.values_at + at};
        if (value.type == 'S' || value.type == 'R') value.data.remove_prefix(4);
        values.push_back(value);
        at = next;
      }
      return values;
    }
    ForEachAsciiValue(node, [&](const Value& value) { values.push_back(value); });
    return values;
  }

  template <typename Visit>
  void ForEachAsciiValue(const Node& node, const Visit& visit) const {
    AsciiLexer lexer(node.values, node.values_at, [this](size_t line, const std::string& message) { Fail(line, message); });
    for (AsciiLexer::Token token = lexer.Next(); token.kind != AsciiLexer::Token::kEnd; token = lexer.Next()) {
      if (token.kind == AsciiLexer::Token::kWord) visit(Value{'w', token.text, token.line});
      if (token.kind == AsciiLexer::Token::kString) visit(Value{'s', token.text, token.line});
    }
  }

  static std::optional<std::string_view> AsString(const Value& value) {
    if (value.type == 's' || value.type == 'S') return value.data;
    return std::nullopt;
  }

  // An int as Assimp's ParseTokenAsInt takes one: an ASCII word of an optional sign and
  // digits within 32 bits (it wraps a larger one), a binary I record.
  static std::optional<int64_t> AsInt(const Value& value) {
    if (value.type == 'I') return LittleEndian<int32_t>(value.data, 0);
    if (value.type != 'w') return std::nullopt;
    return ParseAsciiInt(value.data);
  }

  static std::optional<int64_t> ParseAsciiInt(std::string_view word) {
    if (!word.empty() && word[0] == '+') word.remove_prefix(1);
    int64_t parsed = 0;
    const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), parsed);
    if (word.empty() || error != std::errc() || end != word.data() + word.size() ||
        parsed < std::numeric_limits<int32_t>::min() || parsed > std::numeric_limits<int32_t>::max()) {
      return std::nullopt;
    }
    return parsed;
  }

  // An object's id as Assimp's ParseTokenAsID takes one: an ASCII word of digits, a binary L.
  static std::optional<uint64_t> AsId(const Value& value) {
    if (value.type == 'L') return LittleEndian<uint64_t>(value.data, 0);
    if (value.type != 'w' || value.data.empty()) return std::nullopt;
    uint64_t parsed = 0;
    const auto [end, error] = std::from_chars(value.data.data(), value.data.data() + value.data.size(), parsed);
    if (error != std::errc() || end != value.data.data() + value.data.size()) return std::nullopt;
    return parsed;
  }

  std::optional<int64_t> FirstInteger(const Node& node) const {
    const std::vector<Value> values = Values(node);
    return values.empty() ? std::nullopt : AsInt(values[0]);
  }

  // ---- arrays ----

  // The number of values of array node `node` (Vertices, UV, PolygonVertexIndex, ...), checked
  // as Assimp's ParseVectorDataArray reads it: binary, one array record of a type it takes
  // (`types`), whose compressed data inflates to what it declares; ASCII, "*N" and a scope
  // whose "a" holds the N values. `visit_word(value)` sees each ASCII value; a binary array's
  // elements, inflated, go to `elements` where it is given.
  template <typename VisitWord>
  size_t ReadArray(const Node& node, const std::string& owner, std::string_view types, std::string* elements,
                   const VisitWord& visit_word) const {
    if (binary_) {
      const std::vector<Value> values = Values(node);
      if (values.empty() || types.find(values[0].type) == std::string_view::npos) {
        Fail(node.at, fmt::format("{}'s {} must be an array of {}, found {}", owner, ForMessage(node.name),
                                  types == "i" ? "ints (type i)" : "floats or doubles (type f or d)",
                                  values.empty() ? "no value" : fmt::format("type '{}'", values[0].type)));
      }
      const Value& array = values[0];
      const uint64_t count = LittleEndian<uint32_t>(array.data, 0);
      const uint32_t encoding = LittleEndian<uint32_t>(array.data, 4);
      const std::string_view stored = array.data.substr(12);
      const uint64_t bytes = count * ArrayStride(array.type);
      if (encoding == 0) {
        if (elements != nullptr) elements->assign(stored);
        return count;
      }
      if (encoding != 1) {
        Fail(array.at, fmt::format("{}'s {} has the array encoding {}, expected 0 (raw) or 1 (zlib)", owner,
                                   ForMessage(node.name), encoding));
      }
      if (bytes > kLargestInflation * stored.size() + 64) {
        Fail(array.at, fmt::format("{}'s {} declares {} elements, more than its {} compressed bytes can hold", owner,
                                   ForMessage(node.name), count, stored.size()));
      }
      Inflate(array, bytes, owner + "'s " + ForMessage(node.name), elements);
      return count;
    }
    const std::vector<Value> values = Values(node);
    const std::optional<uint64_t> declared =
        !values.empty() && values[0].type == 'w' && values[0].data.size() > 1 && values[0].data[0] == '*'
            ? AsId(Value{'w', values[0].data.substr(1), values[0].at})
            : std::nullopt;
    const Node* a = node.Child("a");
    if (!declared || values.size() != 1 || a == nullptr) {
      Fail(node.at, fmt::format("{}'s {} must be written '{}: *N {{ a: ... }}' with its N values in a", owner,
                                ForMessage(node.name), ForMessage(node.name)));
    }
    size_t count = 0;
    ForEachAsciiValue(*a, [&](const Value& value) {
      if (value.type != 'w') Fail(value.at, fmt::format("{}'s {} holds a string, expected numbers", owner, ForMessage(node.name)));
      visit_word(value);
      ++count;
    });
    if (count != *declared) {
      Fail(node.at, fmt::format("{}'s {} declares {} values (*{}) and holds {}", owner, ForMessage(node.name),
                                *declared, *declared, count));
    }
    return count;
  }

  // Inflates binary array `array`'s zlib data, which must come to exactly `bytes` bytes, into
  // `out` (or only counts them).
  void Inflate(const Value& array, uint64_t bytes, const std::string& what, std::string* out) const {
    const std::string_view stored = array.data.substr(12);
    z_stream stream{};
    if (inflateInit(&stream) != Z_OK) Fail(array.at, "zlib could not start");
    stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(stored.data()));
    stream.avail_in = static_cast<uInt>(stored.size());
    std::array<char, 1 << 16> chunk;
    if (out != nullptr) out->clear();
    int result = Z_OK;
    for (;;) {
      stream.next_out = reinterpret_cast<Bytef*>(chunk.data());
      stream.avail_out = static_cast<uInt>(chunk.size());
      result = inflate(&stream, Z_NO_FLUSH);
      if (stream.total_out > bytes) break;
      if (out != nullptr) out->append(chunk.data(), chunk.size() - stream.avail_out);
      if (result != Z_OK) break;  // the stream's end, broken data, or data ending before the stream (Z_BUF_ERROR)
    }
    const uint64_t total = stream.total_out;
    inflateEnd(&stream);
    if (total > bytes) {
      Fail(array.at, fmt::format("{}'s compressed data inflates to more than the {} bytes its elements take", what, bytes));
    }
    if (result != Z_STREAM_END) {
      Fail(array.at, fmt::format("{}'s compressed data is {}", what,
                                 result == Z_BUF_ERROR ? "cut short (zlib: the stream does not end)"
                                                       : "not a zlib stream"));
    }
    if (total != bytes) {
      Fail(array.at, fmt::format("{}'s compressed data inflates to {} bytes, not the {} its elements take", what,
                                 total, bytes));
    }
  }

  // A float array: how many numbers it holds, a multiple of `dims` (Assimp reads it as vectors).
  size_t FloatArray(const Node& node, const std::string& owner, size_t dims) const {
    const size_t count = ReadArray(node, owner, "fd", nullptr, [&](const Value& word) {
      if (!IsAssimpNumber(word.data)) {
        Fail(word.at, fmt::format("{}'s {} holds '{}', expected a number", owner, ForMessage(node.name),
                                  ForMessage(word.data)));
      }
      if (word.data.size() > kLongestAsciiNumber) {
        Fail(word.at, fmt::format("{}'s {} holds the number '{}' of {} characters; Assimp's reader reads one of more "
                                  "than {} as 0", owner, ForMessage(node.name), ForMessage(word.data), word.data.size(),
                                  kLongestAsciiNumber));
      }
    });
    if (count % dims != 0) {
      Fail(node.at, fmt::format("{}'s {} holds {} numbers, not a whole number of {}-vectors", owner, ForMessage(node.name),
                                count, dims));
    }
    return count;
  }

  // An int array's values.
  std::vector<int32_t> IntArray(const Node& node, const std::string& owner) const {
    std::vector<int32_t> ints;
    std::string elements;
    const size_t count = ReadArray(node, owner, "i", binary_ ? &elements : nullptr, [&](const Value& word) {
      const std::optional<int64_t> parsed = ParseAsciiInt(word.data);
      if (!parsed) {
        Fail(word.at, fmt::format("{}'s {} holds '{}', expected a whole number within 32 bits", owner,
                                  ForMessage(node.name), ForMessage(word.data)));
      }
      ints.push_back(static_cast<int32_t>(*parsed));
    });
    if (binary_ && count > 0) {
      ints.resize(count);
      std::memcpy(ints.data(), elements.data(), count * sizeof(int32_t));
    }
    return ints;
  }

  // ---- meshes: Assimp's MeshGeometry ----

  std::string Describe(const Node& object, const std::vector<Value>& values) const {
    const std::optional<uint64_t> id = values.empty() ? std::nullopt : AsId(values[0]);
    std::string_view name = values.size() > 1 ? AsString(values[1]).value_or("") : "";
    // ASCII "Geometry::name", binary "name\0\1Geometry"
    if (const size_t colons = name.find("::"); !binary_ && colons != std::string_view::npos) name.remove_prefix(colons + 2);
    if (const size_t separator = name.find('\0'); binary_ && separator != std::string_view::npos) name = name.substr(0, separator);
    return fmt::format("{} {}{}", ForMessage(object.name), id ? std::to_string(*id) : "(no id)",
                       name.empty() ? "" : fmt::format(" ('{}')", ForMessage(name, 40)));
  }

  const Node& Required(const Node& parent, std::string_view name, const std::string& owner) const {
    const Node* child = parent.Child(name);
    if (child == nullptr) {
      Fail(parent.at, fmt::format("{} has no {} (Assimp's reader would drop the mesh without an error)", owner, name));
    }
    return *child;
  }

  std::string RequiredString(const Node& parent, std::string_view name, const std::string& owner) const {
    const Node& child = Required(parent, name, owner);
    const std::vector<Value> values = Values(child);
    if (values.empty() || !AsString(values[0])) {
      Fail(child.at, fmt::format("{}'s {} must be a string", owner, name));
    }
    return std::string(*AsString(values[0]));
  }

  int64_t RequiredInt(const Node& node, const std::string& owner) const {
    const std::optional<int64_t> value = FirstInteger(node);
    if (!value) Fail(node.at, fmt::format("{}'s {} must be a whole number within 32 bits", owner, ForMessage(node.name)));
    return *value;
  }

  void CheckMeshGeometry(const Node& geometry, const std::vector<Value>& values) {
    const std::string owner = Describe(geometry, values);
    const size_t vertices = FloatArray(Required(geometry, "Vertices", owner), owner, 3) / 3;
    if (vertices == 0) return;  // Assimp skips a mesh without vertices, with a warning
    const Node& index_node = Required(geometry, "PolygonVertexIndex", owner);
    const std::vector<int32_t> indices = IntArray(index_node, owner);
    if (indices.empty()) return;  // and one without polygons
    size_t polygons = 0;
    for (size_t i = 0; i < indices.size(); ++i) {
      const int64_t vertex = indices[i] < 0 ? -int64_t(indices[i]) - 1 : indices[i];
      if (vertex >= int64_t(vertices)) {
        Fail(index_node.at, fmt::format("{}'s PolygonVertexIndex entry {} ({}) refers to vertex {}, past its {} vertices",
                                        owner, i, indices[i], vertex, vertices));
      }
      polygons += indices[i] < 0;
    }
    if (indices.back() >= 0) {
      Fail(index_node.at, fmt::format("{}'s PolygonVertexIndex does not close its last polygon: its last entry {} is not "
                                      "negative (a polygon's last index i is written -(i + 1)); Assimp's reader would "
                                      "drop that polygon", owner, indices.back()));
    }
    // The layer elements a Layer refers to (every layer: Assimp reads all of them).
    for (const Node& layer : geometry.children) {
      if (layer.name != "Layer") continue;
      RequiredInt(layer, owner);
      for (const Node& reference : layer.children) {
        if (reference.name != "LayerElement") continue;
        const std::string type = RequiredString(reference, "Type", owner + "'s LayerElement");
        const int64_t typed_index = RequiredInt(Required(reference, "TypedIndex", owner + "'s LayerElement"), owner);
        for (const Node& element : geometry.children) {
          if (element.name != type || FirstInteger(element) != typed_index) continue;
          CheckLayerElement(element, fmt::format("{}'s {} {}", owner, type, typed_index), typed_index, vertices,
                            indices.size(), polygons);
          break;
        }
      }
    }
  }

  // A layer element, as Assimp's ReadVertexData and ResolveVertexDataArray read it; `vertices`
  // (control points), `corners` (PolygonVertexIndex's entries) and `polygons` of its mesh.
  void CheckLayerElement(const Node& element, const std::string& owner, int64_t typed_index, size_t vertices,
                         size_t corners, size_t polygons) {
    const std::string mapping = RequiredString(element, "MappingInformationType", owner);
    const std::string reference = RequiredString(element, "ReferenceInformationType", owner);
    const std::string_view type = element.name;
    if (type == "LayerElementMaterial") {
      const Node& materials = Required(element, "Materials", owner);
      const size_t count = IntArray(materials, owner).size();
      if (mapping == "AllSame" && count == 0) {
        Fail(materials.at, fmt::format("{}'s Materials is empty; AllSame needs the one material index", owner));
      }
      if (mapping == "ByPolygon" && reference == "IndexToDirect" && count != polygons) {
        Fail(materials.at, fmt::format("{}'s Materials holds {} indices, expected one per polygon ({}); Assimp's reader "
                                       "would pad or cut them silently", owner, count, polygons));
      }
      return;
    }
    constexpr size_t kMaxChannels = 8;  // Assimp's AI_MAX_NUMBER_OF_TEXTURECOORDS and _COLOR_SETS
    std::string data_name, index_name;
    size_t dims = 3;
    if (type == "LayerElementUV") {
      if (typed_index >= int64_t(kMaxChannels)) return;  // ignored, with an error in Assimp's log
      data_name = "UV", index_name = "UVIndex", dims = 2;
    } else if (type == "LayerElementNormal") {
      data_name = "Normals", index_name = "NormalsIndex";
    } else if (type == "LayerElementColor") {
      if (typed_index >= int64_t(kMaxChannels)) return;
      data_name = "Colors", index_name = "ColorIndex", dims = 4;
    } else if (type == "LayerElementTangent" || type == "LayerElementBinormal") {
      const std::string base = type == "LayerElementTangent" ? "Tangent" : "Binormal";
      const bool plural = element.Child(base + "s") != nullptr;
      data_name = plural ? base + "s" : base;
      index_name = plural ? base + "sIndex" : base + "Index";
    } else {
      return;  // Assimp reads no other kind
    }
    bool direct = reference == "Direct";
    bool index_to_direct = reference == "IndexToDirect";
    if (index_to_direct && element.Child(index_name) == nullptr) direct = true, index_to_direct = false;
    const bool by_vertex = mapping == "ByVertice";
    const bool by_corner = mapping == "ByPolygonVertex";
    if (!(by_vertex || by_corner) || !(direct || index_to_direct)) return;  // a channel Assimp ignores
    if (by_vertex && direct && element.Child(data_name) == nullptr) return;
    const size_t expected = by_vertex ? vertices : corners;
    const std::string each = by_vertex ? "vertex" : "polygon corner";
    const Node& data = Required(element, data_name, owner);
    const size_t values = FloatArray(data, owner, dims) / dims;
    if (direct) {
      if (values != expected) {
        Fail(data.at, fmt::format("{} maps {}, Direct: its {} holds {} values, expected one per {} ({})", owner, mapping,
                                  data_name, values, each, expected));
      }
      return;
    }
    const Node& index_node = *element.Child(index_name);
    const std::vector<int32_t> indices = IntArray(index_node, owner);
    if (indices.size() != expected) {
      Fail(index_node.at, fmt::format("{} maps {}, IndexToDirect: its {} holds {} indices, expected one per {} ({})",
                                      owner, mapping, index_name, indices.size(), each, expected));
    }
    for (size_t i = 0; i < indices.size(); ++i) {
      const bool none = by_corner && indices[i] == -1;  // a corner without a value
      if (!none && (indices[i] < 0 || size_t(indices[i]) >= values)) {
        Fail(index_node.at, fmt::format("{}'s {} entry {} ({}) is outside its {} values of {}", owner, index_name, i,
                                        indices[i], values, data_name));
      }
    }
    // Assimp's ResolveVertexDataArray wants as many indices as the mesh has polygon corners here
    // too, and else logs an error and reads on without the channel. Of the channels ImportMesh
    // keeps (the first texture coordinates and normals), that is a mesh read without them.
    const bool kept = typed_index == 0 && (type == "LayerElementUV" || type == "LayerElementNormal");
    if (by_vertex && kept && vertices != corners) {
      const bool uv = type == "LayerElementUV";
      Warn(index_node.at, fmt::format("{} maps ByVertice, IndexToDirect, which Assimp 5.2 drops (it expects one {} per "
                                      "polygon corner, {}, not per vertex, {}): the mesh is read without {}; exported "
                                      "by polygon vertex (ByPolygonVertex), they are read",
                                      owner, index_name, corners, vertices,
                                      uv ? "texture coordinates, and a texture on it is ignored"
                                         : "these normals, and gets computed ones"));
    }
  }

  // ---- the Model hierarchy: Assimp's converter recurses from a Model to the Models connected
  // to it (C: "OO" or "OP", child, parent), without end on a cycle ----

  void CheckModelConnections() {
    const Node* objects = Root("Objects");
    const Node* connections = Root("Connections");
    if (objects == nullptr || connections == nullptr) return;
    std::unordered_map<uint64_t, std::vector<std::pair<uint64_t, size_t>>> parents;  // model -> (model, at)
    for (const Node& object : objects->children) {
      if (object.name != "Model") continue;
      const std::vector<Value> values = Values(object);
      if (const std::optional<uint64_t> id = values.empty() ? std::nullopt : AsId(values[0])) parents[*id];
    }
    for (const Node& connection : connections->children) {
      if (connection.name != "C") continue;
      const std::vector<Value> values = Values(connection);
      if (values.size() < 3) continue;
      const std::optional<uint64_t> child = AsId(values[1]), parent = AsId(values[2]);
      if (!child || !parent || !parents.count(*child) || !parents.count(*parent)) continue;
      parents[*child].emplace_back(*parent, connection.at);
    }
    // Depth-first along parent links, iteratively; a link back to a model on the path closes a cycle.
    enum class State { kNew, kOnPath, kDone };
    std::unordered_map<uint64_t, State> state;
    for (const auto& [start, unused] : parents) {
      if (state[start] != State::kNew) continue;
      std::vector<std::pair<uint64_t, size_t>> path{{start, 0}};  // model, next parent link to follow
      state[start] = State::kOnPath;
      while (!path.empty()) {
        auto& [model, next] = path.back();
        const auto& links = parents[model];
        if (next == links.size()) {
          state[model] = State::kDone;
          path.pop_back();
          continue;
        }
        const auto [parent, at] = links[next++];
        if (state[parent] == State::kOnPath) {
          Fail(at, parent == model
                       ? fmt::format("Model {} is connected to itself as its parent (Assimp's reader would recurse "
                                     "without end)", model)
                       : fmt::format("Model {} is connected to Model {} as its parent, which descends from it: the "
                                     "Models' connections form a cycle (Assimp's reader would recurse without end)",
                                     model, parent));
        }
        if (state[parent] == State::kNew) {
          state[parent] = State::kOnPath;
          path.emplace_back(parent, 0);
        }
      }
    }
  }

  // ---- the frame: GlobalSettings' Properties70, P: "name", "type", "label", "flags", value ----

  FbxFrame ReadFrame() const {
    struct Axis {
      const char* name;
      const char* sign_name;
      int64_t index, sign;  // the file's axis (0 x, 1 y, 2 z) and its sign
      size_t at = 0;
    };
    Axis right{"CoordAxis", "CoordAxisSign", 0, 1}, up{"UpAxis", "UpAxisSign", 1, 1},
        front{"FrontAxis", "FrontAxisSign", 2, 1};
    double unit_cm = 1.0;
    size_t settings_at = 0;
    const Node* settings = Root("GlobalSettings");
    const Node* properties = settings != nullptr ? settings->Child("Properties70") : nullptr;
    if (properties != nullptr) {
      settings_at = properties->at;
      for (const Node& p : properties->children) {
        if (p.name != "P") continue;
        const std::vector<Value> values = Values(p);
        if (values.size() < 5) continue;
        const std::string_view name = AsString(values[0]).value_or("");
        for (Axis* axis : {&right, &up, &front}) {
          if (name != axis->name && name != axis->sign_name) continue;
          const std::optional<int64_t> value = AsInt(values[4]);
          const bool is_sign = name == axis->sign_name;
          if (!value || (is_sign ? (*value != 1 && *value != -1) : (*value < 0 || *value > 2))) {
            Fail(values[4].at, fmt::format("GlobalSettings' {} must be {}", name,
                                           is_sign ? "1 or -1" : "0, 1 or 2 (the file's x, y or z axis)"));
          }
          (is_sign ? axis->sign : axis->index) = *value;
          if (!is_sign) axis->at = values[4].at;
        }
        if (name == "UnitScaleFactor") {
          const std::optional<double> value = AsNumber(values[4]);
          if (!value || !(*value > 0) || !std::isfinite(*value)) {
            Fail(values[4].at, "GlobalSettings' UnitScaleFactor must be a number > 0 (centimetres per unit)");
          }
          unit_cm = *value;
        }
      }
    }
    if (right.index == up.index || right.index == front.index || up.index == front.index) {
      const size_t at = std::max({right.at, up.at, front.at, settings_at});
      Fail(at, fmt::format("GlobalSettings' CoordAxis, UpAxis and FrontAxis ({}, {}, {}) must be three different axes",
                           right.index, up.index, front.index));
    }
    // world = right * x + up * z + front * (-y), each the file's coordinate along that axis.
    FbxFrame frame;
    frame.world_from_file.setZero();
    frame.world_from_file(0, right.index) = double(right.sign);
    frame.world_from_file(2, up.index) = double(up.sign);
    frame.world_from_file(1, front.index) = -double(front.sign);
    frame.metres_per_unit = unit_cm / 100.0;
    return frame;
  }

  // A number: an ASCII word as IsAssimpNumber has one, a binary D, F, I or L record.
  static std::optional<double> AsNumber(const Value& value) {
    switch (value.type) {
      case 'D': return LittleEndian<double>(value.data, 0);
      case 'F': return double(LittleEndian<float>(value.data, 0));
      case 'I': return double(LittleEndian<int32_t>(value.data, 0));
      case 'L': return double(LittleEndian<int64_t>(value.data, 0));
      case 'w': {
        if (!IsAssimpNumber(value.data)) return std::nullopt;
        return std::strtod(std::string(value.data).c_str(), nullptr);
      }
      default: return std::nullopt;
    }
  }

  const std::string& path_;
  std::string_view file_;
  bool binary_;
  bool is64_ = false;
  std::vector<Node> roots_;
  std::vector<std::string> warnings_;
};

}  // namespace

FbxCheck CheckFbx(const std::string& path, std::string_view file) { return FbxChecker(path, file).Run(); }

}  // namespace shaderlamps
