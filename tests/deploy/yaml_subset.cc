#include "tests/deploy/yaml_subset.h"

#include <cctype>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace uavtrack::testing_util {

const YamlNode* YamlNode::Get(absl::string_view key) const {
  if (kind != Kind::kMap) return nullptr;
  for (const auto& [k, v] : map) {
    if (k == key) return &v;
  }
  return nullptr;
}

const YamlNode* YamlNode::At(absl::string_view path) const {
  const YamlNode* node = this;
  for (absl::string_view part : absl::StrSplit(path, '.')) {
    size_t index = 0;
    if (node->kind == Kind::kSeq && absl::SimpleAtoi(part, &index)) {
      node = index < node->seq.size() ? &node->seq[index] : nullptr;
    } else {
      node = node->Get(part);
    }
    if (node == nullptr) return nullptr;
  }
  return node;
}

std::string YamlNode::ScalarAt(absl::string_view path) const {
  const YamlNode* node = At(path);
  return node != nullptr && node->kind == Kind::kScalar ? node->scalar : "";
}

namespace {

struct Line {
  int number = 0;        // 1-based, for errors
  std::string raw;       // as in the file, for block scalars
  int indent = 0;        // of the content
  std::string content;   // without indentation, comment and trailing blanks
};

// The line's content without a comment: '#' at the start or after a blank,
// outside quotes.
std::string StripComment(absl::string_view text) {
  char quote = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quote != 0) {
      if (c == '\\' && quote == '"') {
        ++i;
      } else if (c == quote) {
        quote = 0;
      }
    } else if ((c == '"' || c == '\'') && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '-')) {
      quote = c;
    } else if (c == '#' && (i == 0 || text[i - 1] == ' ')) {
      return std::string(absl::StripTrailingAsciiWhitespace(text.substr(0, i)));
    }
  }
  // An unterminated quote is reported by Scalar() if the line is not part
  // of a block scalar, whose text is free.
  return std::string(absl::StripTrailingAsciiWhitespace(text));
}

class Parser {
 public:
  explicit Parser(std::vector<Line> lines) : lines_(std::move(lines)) {}

  absl::StatusOr<std::vector<YamlNode>> Documents() {
    std::vector<YamlNode> documents;
    while (true) {
      SkipBlank();
      if (pos_ >= lines_.size()) break;
      if (lines_[pos_].content == "---") {
        ++pos_;
        continue;
      }
      if (lines_[pos_].indent != 0) return Error(lines_[pos_], "a document starts at column 1");
      absl::StatusOr<YamlNode> node = Node(0);
      if (!node.ok()) return node.status();
      documents.push_back(*std::move(node));
      SkipBlank();
      if (pos_ < lines_.size() && lines_[pos_].content != "---") {
        return Error(lines_[pos_], "unexpected indentation");
      }
    }
    return documents;
  }

 private:
  static absl::Status Error(const Line& line, absl::string_view what) {
    return absl::InvalidArgumentError(absl::StrCat("line ", line.number, ": ", what, ": \"", line.raw, "\""));
  }

  void SkipBlank() {
    while (pos_ < lines_.size() && lines_[pos_].content.empty()) ++pos_;
  }

  static bool IsSeqItem(const std::string& content) { return content == "-" || absl::StartsWith(content, "- "); }

  // The block (mapping or sequence) whose first line is the next one, at
  // `indent`.
  absl::StatusOr<YamlNode> Node(int indent) {
    SkipBlank();
    return IsSeqItem(lines_[pos_].content) ? Seq(indent) : Map(indent);
  }

  absl::StatusOr<YamlNode> Seq(int indent) {
    YamlNode node;
    node.kind = YamlNode::Kind::kSeq;
    while (true) {
      SkipBlank();
      if (pos_ >= lines_.size() || lines_[pos_].indent < indent) break;
      Line& line = lines_[pos_];
      if (line.indent > indent) return Error(line, "unexpected indentation");
      if (!IsSeqItem(line.content)) break;  // a sibling key of a parent's "key:\n- item"
      if (line.content == "-") {
        ++pos_;
        SkipBlank();
        if (pos_ >= lines_.size() || lines_[pos_].indent <= indent) return Error(line, "empty sequence item");
        absl::StatusOr<YamlNode> item = Node(lines_[pos_].indent);
        if (!item.ok()) return item.status();
        node.seq.push_back(*std::move(item));
        continue;
      }
      // "- rest": the rest is a node starting at its own column, as if it
      // were on a line of its own.
      const std::string rest = line.content.substr(2);
      const size_t spaces = rest.find_first_not_of(' ');
      const int column = indent + 2 + static_cast<int>(spaces);
      if (IsScalarOnly(rest.substr(spaces))) {
        absl::StatusOr<std::string> scalar = Scalar(rest.substr(spaces), line);
        if (!scalar.ok()) return scalar.status();
        YamlNode item;
        item.scalar = *scalar;
        node.seq.push_back(std::move(item));
        ++pos_;
        continue;
      }
      line.indent = column;
      line.content = rest.substr(spaces);
      absl::StatusOr<YamlNode> item = Node(column);
      if (!item.ok()) return item.status();
      node.seq.push_back(*std::move(item));
    }
    return node;
  }

  // A sequence item that is a scalar, not "key: value" or "- nested".
  static bool IsScalarOnly(const std::string& text) {
    if (IsSeqItem(text)) return false;
    if (!text.empty() && (text[0] == '"' || text[0] == '\'')) {
      // A quoted key is followed by ':'; a quoted scalar ends the item.
      const size_t close = text.find(text[0], 1);
      return close == std::string::npos || close + 1 == text.size();
    }
    return KeyEnd(text) == std::string::npos;
  }

  // Where "key:" ends (the ':' followed by a blank or the end), or npos.
  static size_t KeyEnd(const std::string& text) {
    for (size_t i = 0; i < text.size(); ++i) {
      if (text[i] == ':' && (i + 1 == text.size() || text[i + 1] == ' ')) return i;
    }
    return std::string::npos;
  }

  absl::StatusOr<YamlNode> Map(int indent) {
    YamlNode node;
    node.kind = YamlNode::Kind::kMap;
    while (true) {
      SkipBlank();
      if (pos_ >= lines_.size() || lines_[pos_].indent < indent || lines_[pos_].content == "---") break;
      const Line line = lines_[pos_];
      if (line.indent > indent) return Error(line, "unexpected indentation");
      if (IsSeqItem(line.content)) return Error(line, "a sequence item among mapping keys");
      const size_t colon = KeyEnd(line.content);
      if (colon == std::string::npos) return Error(line, "expected \"key: value\"");
      absl::StatusOr<std::string> key = Scalar(line.content.substr(0, colon), line);
      if (!key.ok()) return key.status();
      if (key->empty()) return Error(line, "empty key");
      if (node.Get(*key) != nullptr) return Error(line, absl::StrCat("key \"", *key, "\" twice in one mapping"));
      const std::string value(absl::StripAsciiWhitespace(line.content.substr(colon + 1)));
      ++pos_;
      YamlNode child;
      if (value == "|" || value == "|-") {
        child.scalar = BlockScalar(indent, value == "|-");
      } else if (!value.empty()) {
        absl::StatusOr<std::string> scalar = Scalar(value, line);
        if (!scalar.ok()) return scalar.status();
        child.scalar = *scalar;
      } else {
        SkipBlank();
        const bool nested = pos_ < lines_.size() && lines_[pos_].content != "---" &&
                            (lines_[pos_].indent > indent ||
                             (lines_[pos_].indent == indent && IsSeqItem(lines_[pos_].content)));
        if (nested) {
          absl::StatusOr<YamlNode> block = Node(lines_[pos_].indent);
          if (!block.ok()) return block.status();
          child = *std::move(block);
        }  // else: a null value, kept as the empty scalar
      }
      node.map.emplace_back(*key, std::move(child));
    }
    return node;
  }

  // The lines after "key: |" indented deeper than the key, taken as they
  // are (comments included); the last newline kept unless `strip`.
  std::string BlockScalar(int parent_indent, bool strip) {
    int block_indent = -1;
    std::string text;
    size_t end = pos_;
    for (size_t i = pos_; i < lines_.size(); ++i) {
      const std::string& raw = lines_[i].raw;
      const size_t first = raw.find_first_not_of(' ');
      if (first == std::string::npos) continue;  // blank: belongs to whoever comes next
      if (static_cast<int>(first) <= parent_indent) break;
      if (block_indent < 0) block_indent = static_cast<int>(first);
      if (static_cast<int>(first) < block_indent) break;
      end = i + 1;
    }
    for (size_t i = pos_; i < end; ++i) {
      const std::string& raw = lines_[i].raw;
      text += raw.size() > static_cast<size_t>(block_indent) ? raw.substr(block_indent) : "";
      text += "\n";
    }
    pos_ = end;
    if (strip) {
      while (!text.empty() && text.back() == '\n') text.pop_back();
    }
    return text;
  }

  // A scalar on one line: quoted (with its escapes) or plain.
  static absl::StatusOr<std::string> Scalar(const std::string& text, const Line& line) {
    if (text.empty()) return text;
    if (text[0] == '"') {
      std::string out;
      for (size_t i = 1; i < text.size(); ++i) {
        if (text[i] == '"') {
          if (i + 1 != text.size()) return Error(line, "text after a closing quote");
          return out;
        }
        if (text[i] == '\\' && i + 1 < text.size()) {
          const char e = text[++i];
          if (e == 'n') {
            out += '\n';
          } else if (e == 't') {
            out += '\t';
          } else if (e == '"' || e == '\\' || e == '/') {
            out += e;
          } else {
            return Error(line, "an escape outside the subset");
          }
        } else {
          out += text[i];
        }
      }
      return Error(line, "unterminated double quote");
    }
    if (text[0] == '\'') {
      std::string out;
      for (size_t i = 1; i < text.size(); ++i) {
        if (text[i] == '\'') {
          if (i + 1 < text.size() && text[i + 1] == '\'') {
            out += '\'';
            ++i;
            continue;
          }
          if (i + 1 != text.size()) return Error(line, "text after a closing quote");
          return out;
        }
        out += text[i];
      }
      return Error(line, "unterminated single quote");
    }
    // Plain: none of YAML's indicators at the start (flow collections,
    // anchors, aliases, tags, block scalars, directives, reserved), and no
    // ": " inside, which would make it a mapping.
    if (absl::string_view("[]{}&*!|>%@`,?").find(text[0]) != absl::string_view::npos) {
      return Error(line, "a plain scalar starting with an indicator (outside the subset)");
    }
    if (KeyEnd(text) != std::string::npos) return Error(line, "\": \" inside a plain scalar");
    return text;
  }

  std::vector<Line> lines_;
  size_t pos_ = 0;
};

}  // namespace

absl::StatusOr<std::vector<YamlNode>> ParseYamlSubset(absl::string_view text) {
  std::vector<Line> lines;
  int number = 0;
  for (absl::string_view raw : absl::StrSplit(text, '\n')) {
    ++number;
    Line line;
    line.number = number;
    line.raw = std::string(absl::StripSuffix(raw, "\r"));
    const size_t first = line.raw.find_first_not_of(' ');
    if (first != std::string::npos && line.raw[first] == '\t') {
      return absl::InvalidArgumentError(absl::StrCat("line ", number, ": a tab in the indentation"));
    }
    line.indent = first == std::string::npos ? 0 : static_cast<int>(first);
    line.content = StripComment(first == std::string::npos ? "" : absl::string_view(line.raw).substr(first));
    lines.push_back(std::move(line));
  }
  return Parser(std::move(lines)).Documents();
}

}  // namespace uavtrack::testing_util
