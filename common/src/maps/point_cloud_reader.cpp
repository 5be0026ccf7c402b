#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <sstream>

#include "swarm/maps/maps.h"

namespace swarm::maps {
namespace {

/// Most points a cloud may declare: more is not one scenario's scan.
constexpr std::uint64_t kMaxPoints = 50'000'000;

[[noreturn]] void bad(const std::string& name, const std::string& problem) {
  throw MapError(name + ": " + problem);
}

/// Splits bytes into header lines from `pos`, one per call, without the line end ("\n", "\r\n").
class Lines {
 public:
  Lines(const std::string& bytes, std::size_t pos) : bytes_(bytes), pos_(pos) {}
  bool next(std::string& line) {
    if (pos_ >= bytes_.size()) return false;
    std::size_t end = bytes_.find('\n', pos_);
    if (end == std::string::npos) end = bytes_.size();
    line = bytes_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos_ = end + 1;
    return true;
  }
  std::size_t pos() const { return std::min(pos_, bytes_.size()); }

 private:
  const std::string& bytes_;
  std::size_t pos_;
};

/// One scalar field of a binary record: its offset, size in bytes and kind.
struct Scalar {
  std::size_t offset = 0;
  std::size_t size = 0;
  char kind = 'F';  ///< 'F' float, 'I' signed, 'U' unsigned
};

double decode(const char* p, const Scalar& s, bool big_endian) {
  std::array<unsigned char, 8> b{};
  std::memcpy(b.data(), p, s.size);
  if (big_endian) std::reverse(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(s.size));
  if (s.kind == 'F') {
    if (s.size == 4) {
      float f = 0.0F;
      std::memcpy(&f, b.data(), 4);
      return f;
    }
    double d = 0.0;
    std::memcpy(&d, b.data(), 8);
    return d;
  }
  std::uint64_t u = 0;
  for (std::size_t i = s.size; i-- > 0;) u = (u << 8) | b[i];
  if (s.kind == 'U') return static_cast<double>(u);
  const std::uint64_t sign = std::uint64_t{1} << (8 * s.size - 1);
  return static_cast<double>(static_cast<std::int64_t>((u ^ sign) - sign));
}

void addPoint(const Vec3& p, std::uint64_t index, const std::string& name, std::vector<Vec3>& out) {
  if (!p.allFinite()) bad(name, "point " + std::to_string(index) + " is not finite (NaN or inf)");
  out.push_back(p);
}

/// Reads `count` binary records of `stride` bytes from pos, taking x, y, z.
std::vector<Vec3> readRecords(const std::string& bytes, std::size_t pos, std::uint64_t count,
                              std::size_t stride, const std::array<Scalar, 3>& xyz, bool big_endian,
                              const std::string& name) {
  if (stride == 0 || (bytes.size() - pos) / stride < count) {
    bad(name, "truncated point data (" + std::to_string(count) + " points of " +
                  std::to_string(stride) + " bytes declared, " +
                  std::to_string(bytes.size() - pos) + " bytes present)");
  }
  std::vector<Vec3> out;
  out.reserve(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const char* rec = bytes.data() + pos + i * stride;
    addPoint(Vec3(decode(rec + xyz[0].offset, xyz[0], big_endian),
                  decode(rec + xyz[1].offset, xyz[1], big_endian),
                  decode(rec + xyz[2].offset, xyz[2], big_endian)),
             i, name, out);
  }
  return out;
}

/// Reads `count` text records from pos, taking the tokens at columns cols (x, y, z).
std::vector<Vec3> readTextRecords(const std::string& bytes, std::size_t pos, std::uint64_t count,
                                  std::size_t tokens, const std::array<std::size_t, 3>& cols,
                                  const std::string& name) {
  Lines lines(bytes, pos);
  std::vector<Vec3> out;
  std::string line;
  for (std::uint64_t i = 0; i < count; ++i) {
    if (!lines.next(line))
      bad(name,
          "truncated: " + std::to_string(i) + " of " + std::to_string(count) + " points present");
    std::istringstream ls(line);
    std::vector<double> v(tokens);
    for (double& x : v) {
      std::string tok;
      if (!(ls >> tok)) bad(name, "point " + std::to_string(i) + " has too few values");
      // strtod reads "nan" and "inf" too, which addPoint then rejects by name.
      char* end = nullptr;
      x = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0') {
        bad(name, "point " + std::to_string(i) + " has a non-number (" + tok + ")");
      }
    }
    addPoint(Vec3(v[cols[0]], v[cols[1]], v[cols[2]]), i, name, out);
  }
  return out;
}

std::uint64_t parseCount(const std::string& text, const std::string& name,
                         const std::string& what) {
  std::istringstream s(text);
  long long n = -1;
  if (!(s >> n) || n < 0 || static_cast<std::uint64_t>(n) > kMaxPoints) {
    bad(name, what + " must be 0.." + std::to_string(kMaxPoints) + " (" + text + ")");
  }
  return static_cast<std::uint64_t>(n);
}

std::vector<Vec3> parsePcd(const std::string& bytes, const std::string& name) {
  Lines lines(bytes, 0);
  std::vector<std::string> fields, types;
  std::vector<std::size_t> sizes, counts;
  std::uint64_t points = 0;
  bool have_points = false;
  std::string data, line;
  while (data.empty()) {
    if (!lines.next(line)) bad(name, "truncated PCD header (no DATA line)");
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key) || key[0] == '#') continue;
    std::vector<std::string> rest;
    for (std::string t; ls >> t;) rest.push_back(t);
    const auto numbers = [&](std::vector<std::size_t>& out) {
      for (const std::string& t : rest) out.push_back(parseCount(t, name, key + " entries"));
    };
    if (key == "FIELDS") {
      fields = rest;
    } else if (key == "SIZE") {
      numbers(sizes);
    } else if (key == "TYPE") {
      types = rest;
    } else if (key == "COUNT") {
      numbers(counts);
    } else if (key == "POINTS") {
      if (rest.size() != 1) bad(name, "POINTS needs one value");
      points = parseCount(rest[0], name, "POINTS");
      have_points = true;
    } else if (key == "DATA") {
      if (rest.size() != 1) bad(name, "DATA needs one value");
      data = rest[0];
    } else if (key != "VERSION" && key != "WIDTH" && key != "HEIGHT" && key != "VIEWPOINT") {
      bad(name, "not a PCD file (unknown header line \"" + key + "\")");
    }
  }
  if (fields.empty() || !have_points) bad(name, "PCD header lacks FIELDS or POINTS");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (sizes.size() != fields.size() || types.size() != fields.size() ||
      counts.size() != fields.size()) {
    bad(name, "PCD header's FIELDS, SIZE, TYPE and COUNT differ in length");
  }
  std::array<Scalar, 3> xyz{};
  std::array<std::size_t, 3> cols{};
  std::array<bool, 3> found{};
  std::size_t offset = 0, column = 0;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    if (counts[f] < 1 || counts[f] > 4096 || sizes[f] > 8 ||
        (sizes[f] != 1 && sizes[f] != 2 && sizes[f] != 4 && sizes[f] != 8) ||
        (types[f] != "F" && types[f] != "I" && types[f] != "U")) {
      bad(name, "PCD field " + fields[f] + " has a bad SIZE, TYPE or COUNT");
    }
    for (int a = 0; a < 3; ++a) {
      if (fields[f] != std::string(1, static_cast<char>('x' + a))) continue;
      if (types[f] != "F" || (sizes[f] != 4 && sizes[f] != 8) || counts[f] != 1) {
        bad(name, "PCD field " + fields[f] + " must be one float (TYPE F, SIZE 4 or 8)");
      }
      const auto u = static_cast<std::size_t>(a);
      xyz[u] = Scalar{offset, sizes[f], 'F'};
      cols[u] = column;
      found[u] = true;
    }
    offset += sizes[f] * counts[f];
    column += counts[f];
  }
  if (!found[0] || !found[1] || !found[2]) bad(name, "PCD file lacks field x, y or z");
  if (data == "ascii") return readTextRecords(bytes, lines.pos(), points, column, cols, name);
  if (data == "binary") return readRecords(bytes, lines.pos(), points, offset, xyz, false, name);
  if (data == "binary_compressed") {
    bad(name, "binary_compressed PCD is not supported: save it as binary or ascii");
  }
  bad(name, "unknown PCD DATA kind (" + data + ")");
}

/// Size in bytes of a PLY scalar type; 0 for an unknown name.
std::size_t plyScalar(const std::string& type, char& kind) {
  static const std::array<std::pair<const char*, std::pair<std::size_t, char>>, 16> kTypes{{
      {"char", {1, 'I'}},
      {"int8", {1, 'I'}},
      {"uchar", {1, 'U'}},
      {"uint8", {1, 'U'}},
      {"short", {2, 'I'}},
      {"int16", {2, 'I'}},
      {"ushort", {2, 'U'}},
      {"uint16", {2, 'U'}},
      {"int", {4, 'I'}},
      {"int32", {4, 'I'}},
      {"uint", {4, 'U'}},
      {"uint32", {4, 'U'}},
      {"float", {4, 'F'}},
      {"float32", {4, 'F'}},
      {"double", {8, 'F'}},
      {"float64", {8, 'F'}},
  }};
  for (const auto& [n, v] : kTypes) {
    if (type == n) {
      kind = v.second;
      return v.first;
    }
  }
  return 0;
}

std::vector<Vec3> parsePly(const std::string& bytes, const std::string& name) {
  Lines lines(bytes, 0);
  std::string line;
  if (!lines.next(line) || line != "ply") bad(name, "not a PLY file (first line must be \"ply\")");
  std::string format;
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::size_t stride = 0;  ///< bytes of one binary record
    std::size_t tokens = 0;  ///< values of one text record
    bool has_list = false;
    std::array<Scalar, 3> xyz{};
    std::array<std::size_t, 3> cols{};
    std::array<bool, 3> found{};
  };
  std::vector<Element> elements;
  while (true) {
    if (!lines.next(line)) bad(name, "truncated PLY header (no end_header)");
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "end_header") break;
    if (key == "comment" || key == "obj_info" || key.empty()) continue;
    if (key == "format") {
      ls >> format;
    } else if (key == "element") {
      Element e;
      std::string count;
      ls >> e.name >> count;
      e.count = parseCount(count, name, "element " + e.name + " count");
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) bad(name, "PLY property before any element");
      Element& e = elements.back();
      std::string type, prop;
      ls >> type;
      if (type == "list") {
        e.has_list = true;
        continue;
      }
      ls >> prop;
      char kind = 'F';
      const std::size_t size = plyScalar(type, kind);
      if (size == 0) bad(name, "unknown PLY property type (" + type + ")");
      for (int a = 0; a < 3; ++a) {
        if (prop != std::string(1, static_cast<char>('x' + a))) continue;
        const auto u = static_cast<std::size_t>(a);
        e.xyz[u] = Scalar{e.stride, size, kind};
        e.cols[u] = e.tokens;
        e.found[u] = true;
      }
      e.stride += size;
      ++e.tokens;
    } else {
      bad(name, "unknown PLY header line (" + key + ")");
    }
  }
  const bool ascii = format == "ascii";
  if (!ascii && format != "binary_little_endian" && format != "binary_big_endian") {
    bad(name, "unknown PLY format (" + format + ")");
  }
  std::size_t pos = lines.pos();
  for (const Element& e : elements) {
    if (e.name != "vertex") {
      if (e.has_list) bad(name, "PLY element " + e.name + " with lists precedes the vertices");
      if (ascii) {
        Lines skip(bytes, pos);
        for (std::uint64_t i = 0; i < e.count; ++i) {
          if (!skip.next(line)) bad(name, "truncated PLY element " + e.name);
        }
        pos = skip.pos();
      } else {
        if (e.stride != 0 && (bytes.size() - pos) / e.stride < e.count) {
          bad(name, "truncated PLY element " + e.name);
        }
        pos += e.stride * e.count;
      }
      continue;
    }
    if (e.has_list) bad(name, "PLY vertices with list properties are not supported");
    if (!e.found[0] || !e.found[1] || !e.found[2]) bad(name, "PLY vertices lack x, y or z");
    if (ascii) return readTextRecords(bytes, pos, e.count, e.tokens, e.cols, name);
    return readRecords(bytes, pos, e.count, e.stride, e.xyz, format == "binary_big_endian", name);
  }
  bad(name, "PLY file has no vertex element");
}

std::vector<Vec3> parseText(const std::string& bytes, const std::string& name) {
  Lines lines(bytes, 0);
  std::vector<Vec3> out;
  std::string line;
  int line_no = 0;
  while (lines.next(line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    Vec3 p;
    if (!(ls >> p.x() >> p.y() >> p.z()) || !p.allFinite()) {
      bad(name, "bad point on line " + std::to_string(line_no) + " (" + line + ")");
    }
    if (out.size() >= kMaxPoints) bad(name, "more than " + std::to_string(kMaxPoints) + " points");
    out.push_back(p);
  }
  return out;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                    [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

}  // namespace

CloudFormat cloudFormatOf(const std::string& name) {
  if (endsWith(name, ".pcd")) return CloudFormat::kPcd;
  if (endsWith(name, ".ply")) return CloudFormat::kPly;
  return CloudFormat::kText;
}

std::vector<Vec3> parsePointCloud(const std::string& bytes, const std::string& name,
                                  CloudFormat format) {
  switch (format) {
    case CloudFormat::kPcd:
      return parsePcd(bytes, name);
    case CloudFormat::kPly:
      return parsePly(bytes, name);
    case CloudFormat::kText:
      break;
  }
  return parseText(bytes, name);
}

}  // namespace swarm::maps
