// Reading the SVG of lib/report back in tests, as text: elements, their
// attributes, pixel coordinates and the texts of a group. The writer puts
// each element on its own line and never nests quotes, so no XML parser is
// needed for what the tests check (tests/report runs a real one over it too).
#ifndef UAVTRACK_TESTS_TESTING_SVG_READING_H_
#define UAVTRACK_TESTS_TESTING_SVG_READING_H_

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "gtest/gtest.h"

namespace uavtrack::testing_util {

using Pixel = std::pair<double, double>;

inline int Count(absl::string_view text, absl::string_view needle) {
  int n = 0;
  for (size_t at = text.find(needle); at != absl::string_view::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// Every element starting with `tag` ("<polyline", "<circle class=\"start\""),
// from its "<" to the next ">".
inline std::vector<std::string> Elements(const std::string& doc, const std::string& tag) {
  std::vector<std::string> out;
  for (size_t at = doc.find(tag); at != std::string::npos; at = doc.find(tag, at + 1)) {
    out.push_back(doc.substr(at, doc.find('>', at) - at + 1));
  }
  return out;
}

// The value of attribute `name` of an element, "" when it has none.
inline std::string Attribute(const std::string& element, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const size_t at = element.find(key);
  if (at == std::string::npos) return "";
  const size_t begin = at + key.size();
  return element.substr(begin, element.find('"', begin) - begin);
}

inline double Number(absl::string_view text) {
  double v = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(absl::SimpleAtod(text, &v)) << text;
  return v;
}

// "x1,y1 x2,y2 ..." (a polyline's or polygon's points) as pixels.
inline std::vector<Pixel> PointList(const std::string& points) {
  std::vector<Pixel> out;
  for (absl::string_view pair : absl::StrSplit(points, ' ', absl::SkipEmpty())) {
    const std::vector<absl::string_view> xy = absl::StrSplit(pair, ',');
    EXPECT_EQ(xy.size(), 2u) << pair;
    if (xy.size() == 2) out.emplace_back(Number(xy[0]), Number(xy[1]));
  }
  return out;
}

// The pixel points of every element starting with `tag`, in document order.
inline std::vector<std::vector<Pixel>> Polylines(const std::string& doc, const std::string& tag = "<polyline") {
  std::vector<std::vector<Pixel>> out;
  for (const std::string& e : Elements(doc, tag)) out.push_back(PointList(Attribute(e, "points")));
  return out;
}

// The text from the group opening `<g class="group_class"` (or any other
// start of a group, e.g. `<g class="time-ticks" id="ticks-2"`) to its end.
inline std::string Group(const std::string& doc, const std::string& opening) {
  const size_t begin = doc.find(opening);
  if (begin == std::string::npos) return "";
  return doc.substr(begin, doc.find("</g>", begin) - begin);
}

// The contents of the <text> elements of a group.
inline std::vector<std::string> Texts(const std::string& group) {
  std::vector<std::string> out;
  for (size_t at = group.find("<text"); at != std::string::npos; at = group.find("<text", at + 1)) {
    const size_t open_end = group.find('>', at) + 1;
    out.push_back(group.substr(open_end, group.find("</text>", open_end) - open_end));
  }
  return out;
}

inline std::vector<std::string> TextsOfGroup(const std::string& doc, const std::string& group_class) {
  return Texts(Group(doc, "<g class=\"" + group_class + "\""));
}

// Well-formed as far as counting can tell: the prolog, one root, and as many
// ends (closing tags or "/>") as starts.
inline void ExpectWellFormed(const std::string& doc) {
  ASSERT_EQ(doc.rfind("<?xml", 0), 0u);
  EXPECT_EQ(Count(doc, "<svg "), 1);
  EXPECT_EQ(Count(doc, "</svg>"), 1);
  EXPECT_EQ(doc.substr(doc.size() - 7), "</svg>\n");
  EXPECT_EQ(Count(doc, "<g "), Count(doc, "</g>"));
  EXPECT_EQ(Count(doc, "<text "), Count(doc, "</text>"));
  EXPECT_EQ(Count(doc, "<title>"), Count(doc, "</title>"));
  const int starts = Count(doc, "<") - Count(doc, "</") - Count(doc, "<?");
  EXPECT_EQ(starts, Count(doc, "/>") + Count(doc, "</"));
  EXPECT_EQ(Count(doc, "<"), Count(doc, ">"));  // no stray brackets in text
}

}  // namespace uavtrack::testing_util

#endif  // UAVTRACK_TESTS_TESTING_SVG_READING_H_
