#include "io/mesh_file.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace sphbim::io {
namespace {

const char* const kKey = "wall.file";

/// Refusals name the file, and the line for the text formats.
[[noreturn]] void refuse(const std::string& path, const std::string& what) {
  throw InputError(kKey, path + ": " + what);
}
[[noreturn]] void refuse_line(const std::string& path, std::size_t line, const std::string& what) {
  throw InputError(kKey, path + " line " + std::to_string(line) + ": " + what);
}

/// A piece of the input fit to quote in a message: at most 40 bytes, unprintable ones as '?'.
std::string excerpt(std::string_view text) {
  std::string out = "\"";
  for (const char c : text.substr(0, 40))
    out += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  return out + (text.size() > 40 ? "...\"" : "\"");
}

bool equals_ignoring_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

/// A finite double in exactly `text` (correctly rounded by from_chars; a leading '+' allowed).
bool parse_number(std::string_view text, double& x) {
  if (!text.empty() && text.front() == '+') {  // from_chars takes no '+'
    text.remove_prefix(1);
    if (!text.empty() && (text.front() == '+' || text.front() == '-')) return false;
  }
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  return ec == std::errc() && end == text.data() + text.size() && std::isfinite(x);
}

bool parse_integer(std::string_view text, std::int64_t& n) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  return !text.empty() && ec == std::errc() && end == text.data() + text.size();
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

void split(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

/// The lines of a file, read in chunks (a line ends at '\n'; a trailing '\r' is whitespace to
/// the tokenizer). A line longer than kMaxLine is refused rather than buffered.
class LineReader {
 public:
  static constexpr std::size_t kMaxLine = 1 << 20;
  LineReader(std::ifstream& in, const std::string& path) : in_(in), path_(path) {}

  /// The next line (valid until the next call), false at the end of the file.
  bool next(std::string_view& line) {
    for (;;) {
      const std::size_t newline = buffer_.find('\n', at_);
      if (newline != std::string::npos || (end_ && at_ < buffer_.size())) {
        const std::size_t stop = newline == std::string::npos ? buffer_.size() : newline;
        line = std::string_view(buffer_).substr(at_, stop - at_);
        at_ = stop + 1;
        ++number_;
        return true;
      }
      if (end_) return false;
      if (buffer_.size() - at_ > kMaxLine)
        refuse_line(path_, number_ + 1, "longer than " + std::to_string(kMaxLine) + " bytes");
      fill();
    }
  }
  std::size_t number() const { return number_; }

 private:
  void fill() {
    constexpr std::size_t kChunk = 1 << 16;
    buffer_.erase(0, at_);
    at_ = 0;
    const std::size_t had = buffer_.size();
    buffer_.resize(had + kChunk);
    in_.read(buffer_.data() + had, kChunk);
    buffer_.resize(had + static_cast<std::size_t>(in_.gcount()));
    if (in_.bad()) refuse(path_, std::string("cannot read: ") + std::strerror(errno));
    if (buffer_.size() == had) end_ = true;
  }

  std::ifstream& in_;
  const std::string& path_;
  std::string buffer_;
  std::size_t at_ = 0, number_ = 0;
  bool end_ = false;
};

/// Numbers the distinct corners of an STL file in order of first appearance: an open-addressing
/// table of vertex indices, kept at most half full. Coordinates compare with ==, so -0 and +0
/// are one corner (the hash adds +0.0, which turns -0 into +0).
class CornerMerger {
 public:
  explicit CornerMerger(std::vector<Vec3>& vertices) : vertices_(vertices), slots_(1024, -1) {}

  int index_of(const Vec3& p) {
    if (2 * (vertices_.size() + 1) > slots_.size()) grow();
    std::size_t s = slot_of(p);
    for (; slots_[s] >= 0; s = (s + 1) & (slots_.size() - 1))
      if (vertices_[static_cast<std::size_t>(slots_[s])] == p) return slots_[s];
    slots_[s] = static_cast<int>(vertices_.size());
    vertices_.push_back(p);
    return slots_[s];
  }

 private:
  static std::uint64_t mix(std::uint64_t h) {  // splitmix64's finalizer
    h ^= h >> 30;
    h *= 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 27;
    h *= 0x94d049bb133111ebULL;
    return h ^ (h >> 31);
  }
  static std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x + 0.0); }
  std::size_t slot_of(const Vec3& p) const {
    const std::uint64_t h = mix(bits(p.x()) ^ mix(bits(p.y()) ^ mix(bits(p.z()))));
    return static_cast<std::size_t>(h) & (slots_.size() - 1);
  }
  void grow() {
    slots_.assign(2 * slots_.size(), -1);
    for (std::size_t i = 0; i < vertices_.size(); ++i) {
      std::size_t s = slot_of(vertices_[i]);
      while (slots_[s] >= 0) s = (s + 1) & (slots_.size() - 1);
      slots_[s] = static_cast<int>(i);
    }
  }

  std::vector<Vec3>& vertices_;
  std::vector<int> slots_;
};

// ---- STL ------------------------------------------------------------------------------------

constexpr std::uintmax_t kStlHeader = 84, kStlFacet = 50;

std::uint32_t little_u32(const unsigned char* p) {
  return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 |
         std::uint32_t{p[3]} << 24;
}
double little_float(const unsigned char* p) {
  return static_cast<double>(std::bit_cast<float>(little_u32(p)));
}

/// Text that begins with "solid" (after blanks) and holds no control bytes: an ASCII STL.
bool looks_ascii(std::string_view head) {
  const auto control = [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return (u < 0x20 && c != '\n' && !is_space(c)) || u == 0x7f;
  };
  if (std::any_of(head.begin(), head.end(), control)) return false;
  const std::size_t start = head.find_first_not_of(" \t\r\n\v\f");
  return start != std::string_view::npos && head.size() - start >= 5 &&
         equals_ignoring_case(head.substr(start, 5), "solid");
}

MeshSpec read_binary_stl(std::ifstream& in, const std::string& path, std::uint32_t count,
                         const MeshFileLimits& limits) {
  if (count == 0) refuse(path, "has no triangles (its binary STL header counts 0)");
  if (count > limits.max_triangles)
    refuse(path, "has " + std::to_string(count) + " triangles, above the limit of " +
                     std::to_string(limits.max_triangles));
  MeshSpec mesh;
  mesh.triangles.reserve(count);
  CornerMerger merger(mesh.vertices);
  in.seekg(static_cast<std::streamoff>(kStlHeader));
  constexpr std::size_t kBatch = 4096;
  std::vector<unsigned char> buffer(kBatch * kStlFacet);
  for (std::uint32_t done = 0; done < count;) {
    const std::size_t batch = std::min<std::size_t>(kBatch, count - done);
    in.read(reinterpret_cast<char*>(buffer.data()),
            static_cast<std::streamsize>(batch * kStlFacet));
    if (static_cast<std::size_t>(in.gcount()) != batch * kStlFacet)
      refuse(path, "ended early, in triangle " + std::to_string(done + in.gcount() / kStlFacet));
    for (std::size_t t = 0; t < batch; ++t, ++done) {
      const unsigned char* facet = buffer.data() + t * kStlFacet + 12;  // after the normal
      std::array<int, 3> triangle{};
      for (int c = 0; c < 3; ++c) {
        const Vec3 p(little_float(facet + 12 * c), little_float(facet + 12 * c + 4),
                     little_float(facet + 12 * c + 8));
        if (!p.allFinite())
          refuse(path, "triangle " + std::to_string(done) + " has a non-finite coordinate");
        triangle[static_cast<std::size_t>(c)] = merger.index_of(p);
      }
      mesh.triangles.push_back(triangle);
    }
  }
  return mesh;
}

/// ASCII STL: `solid`, then facets of `facet normal n n n`, `outer loop`, three `vertex x y z`,
/// `endloop`, `endfacet`, then `endsolid`; several solids may follow each other. Keywords in
/// any case.
class AsciiStlReader {
 public:
  AsciiStlReader(std::ifstream& in, const std::string& path, const MeshFileLimits& limits)
      : lines_(in, path), path_(path), limits_(limits), merger_(mesh_.vertices) {}

  MeshSpec read() {
    std::string_view line;
    while (lines_.next(line)) {
      split(line, tokens_);
      if (!tokens_.empty()) step();
    }
    if (state_ != State::between_solids)
      refuse_line(path_, lines_.number(), "the file ends before \"" + expected() + "\"");
    if (mesh_.triangles.empty()) refuse(path_, "has no triangles (no facet)");
    return std::move(mesh_);
  }

 private:
  enum class State { before_solid, in_solid, in_facet, in_loop, after_loop, between_solids };

  bool is(std::string_view keyword, std::size_t count) const {
    return tokens_.size() == count && equals_ignoring_case(tokens_[0], keyword);
  }
  std::string expected() const {
    switch (state_) {
      case State::before_solid:
        return "solid NAME";
      case State::in_solid:
        return "facet normal nx ny nz\" or \"endsolid NAME";
      case State::in_facet:
        return "outer loop";
      case State::in_loop:
        return corners_ < 3 ? "vertex x y z" : "endloop";
      case State::after_loop:
        return "endfacet";
      case State::between_solids:
        return "solid NAME";
    }
    return "";
  }
  [[noreturn]] void unexpected() const {
    std::string found(tokens_[0]);
    for (std::size_t i = 1; i < tokens_.size(); ++i) found += " " + std::string(tokens_[i]);
    refuse_line(path_, lines_.number(), "expected \"" + expected() + "\", found " + excerpt(found));
  }
  Vec3 point(std::size_t first) const {
    Vec3 p;
    for (int i = 0; i < 3; ++i)
      if (!parse_number(tokens_[first + static_cast<std::size_t>(i)], p[i]))
        refuse_line(
            path_, lines_.number(),
            excerpt(tokens_[first + static_cast<std::size_t>(i)]) + " is not a finite number");
    return p;
  }

  void step() {
    switch (state_) {
      case State::before_solid:
      case State::between_solids:
        if (!equals_ignoring_case(tokens_[0], "solid")) unexpected();
        state_ = State::in_solid;
        return;
      case State::in_solid:
        if (equals_ignoring_case(tokens_[0], "endsolid")) {
          state_ = State::between_solids;
        } else {
          if (!is("facet", 5) || !equals_ignoring_case(tokens_[1], "normal")) unexpected();
          point(2);  // the normal: a number, but the corners' order says the orientation
          state_ = State::in_facet;
        }
        return;
      case State::in_facet:
        if (!is("outer", 2) || !equals_ignoring_case(tokens_[1], "loop")) unexpected();
        state_ = State::in_loop;
        corners_ = 0;
        return;
      case State::in_loop:
        loop_step();
        return;
      case State::after_loop:
        if (!is("endfacet", 1)) unexpected();
        state_ = State::in_solid;
        return;
    }
  }
  void loop_step() {
    if (corners_ == 3 && is("endloop", 1)) {
      if (mesh_.triangles.size() == limits_.max_triangles)
        refuse_line(path_, lines_.number(),
                    "more than " + std::to_string(limits_.max_triangles) + " triangles");
      mesh_.triangles.push_back(triangle_);
      state_ = State::after_loop;
      return;
    }
    if (corners_ < 3 && is("endloop", 1))
      refuse_line(path_, lines_.number(),
                  "a facet needs 3 vertices, this one has " + std::to_string(corners_));
    if (corners_ == 3 && is("vertex", 4))
      refuse_line(path_, lines_.number(), "a facet has 3 vertices, this one has more");
    if (!is("vertex", 4)) unexpected();
    triangle_[static_cast<std::size_t>(corners_++)] = merger_.index_of(point(1));
  }

  LineReader lines_;
  const std::string& path_;
  const MeshFileLimits& limits_;
  MeshSpec mesh_;
  CornerMerger merger_;
  std::vector<std::string_view> tokens_;
  State state_ = State::before_solid;
  int corners_ = 0;
  std::array<int, 3> triangle_{};
};

MeshSpec read_stl(std::ifstream& in, const std::string& path, std::uintmax_t size,
                  const MeshFileLimits& limits) {
  std::array<char, kStlHeader> head{};
  const auto head_size = static_cast<std::size_t>(std::min(size, kStlHeader));
  in.read(head.data(), static_cast<std::streamsize>(head_size));
  if (static_cast<std::size_t>(in.gcount()) != head_size)
    refuse(path, std::string("cannot read: ") + std::strerror(errno));
  const auto* bytes = reinterpret_cast<const unsigned char*>(head.data());
  const std::uint32_t count = size >= kStlHeader ? little_u32(bytes + 80) : 0;
  if (size >= kStlHeader && size == kStlHeader + kStlFacet * count)
    return read_binary_stl(in, path, count, limits);
  if (looks_ascii(std::string_view(head.data(), head_size))) {
    in.seekg(0);
    return AsciiStlReader(in, path, limits).read();
  }
  if (size < kStlHeader)
    refuse(path, "is neither binary STL (" + std::to_string(size) +
                     " bytes, fewer than its 84-byte header) nor ASCII STL (it does not begin "
                     "with \"solid\")");
  refuse(path, "is not a whole binary STL file: its header counts " + std::to_string(count) +
                   " triangles, which take 84 + 50 * " + std::to_string(count) + " = " +
                   std::to_string(kStlHeader + kStlFacet * count) + " bytes, but the file has " +
                   std::to_string(size) + " (truncated, or not STL)");
}

// ---- OBJ ------------------------------------------------------------------------------------

/// Wavefront OBJ: `v x y z [w | r g b]` and `f a b c ...` (each `v`, `v/vt`, `v//vn` or
/// `v/vt/vn`, 1-based, negative counting back from the last vertex so far), polygons fanned
/// about their first vertex. vt, vn, vp, g, o, s, usemtl, mtllib and comments are ignored;
/// any other statement (l, p, curves, surfaces) is refused. A line ending in '\' continues.
class ObjReader {
 public:
  ObjReader(std::ifstream& in, const std::string& path, const MeshFileLimits& limits)
      : lines_(in, path), path_(path), limits_(limits) {}

  MeshSpec read() {
    std::string_view line;
    while (lines_.next(line)) {
      line = line.substr(0, line.find('#'));
      while (!line.empty() && is_space(line.back())) line.remove_suffix(1);
      if (!line.empty() && line.back() == '\\') {  // continued on the next line
        if (joined_.empty()) statement_line_ = lines_.number();
        joined_.append(line.substr(0, line.size() - 1)).push_back(' ');
        continue;
      }
      if (joined_.empty()) {
        statement_line_ = lines_.number();
        statement(line);
      } else {
        joined_.append(line);
        statement(joined_);
        joined_.clear();
      }
    }
    if (!joined_.empty()) statement(joined_);
    if (forward_index_ > static_cast<std::int64_t>(mesh_.vertices.size()))
      refuse_line(path_, forward_line_,
                  "vertex index " + std::to_string(forward_index_) +
                      " is out of range (the file has " + std::to_string(mesh_.vertices.size()) +
                      " vertices)");
    if (mesh_.triangles.empty()) refuse(path_, "has no triangles (no f line)");
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void bad(const std::string& what) const {
    refuse_line(path_, statement_line_, what);
  }

  void statement(std::string_view line) {
    split(line, tokens_);
    if (tokens_.empty()) return;
    const std::string_view keyword = tokens_[0];
    if (keyword == "v") return vertex();
    if (keyword == "f") return face();
    static constexpr std::array<std::string_view, 8> kIgnored = {"vt", "vn", "vp",     "g",
                                                                 "o",  "s",  "usemtl", "mtllib"};
    if (std::find(kIgnored.begin(), kIgnored.end(), keyword) != kIgnored.end()) return;
    bad("unsupported statement " + excerpt(keyword) +
        " (sphbim reads v and f, and ignores vt, vn, vp, g, o, s, usemtl and mtllib)");
  }

  void vertex() {
    const std::size_t values = tokens_.size() - 1;
    if (values != 3 && values != 4 && values != 6)
      bad("expected \"v x y z\" (with an optional w, or r g b), found " + std::to_string(values) +
          " numbers");
    if (mesh_.vertices.size() == limits_.max_vertices())
      bad("more than " + std::to_string(limits_.max_vertices()) + " vertices");
    std::array<double, 6> x{};
    for (std::size_t i = 0; i < values; ++i)
      if (!parse_number(tokens_[i + 1], x[i]))
        bad(excerpt(tokens_[i + 1]) + " is not a finite number");
    mesh_.vertices.emplace_back(x[0], x[1], x[2]);
  }

  /// The 0-based vertex of one face corner; one beyond the vertices so far is checked at the
  /// end of the file (a positive index may name a later vertex).
  int corner(std::string_view ref) {
    const std::size_t slash = ref.find('/');
    const std::string_view v = ref.substr(0, slash);
    if (slash != std::string_view::npos) {
      const std::string_view rest = ref.substr(slash + 1);  // vt, vt/vn or /vn: indices unused
      const std::size_t second = rest.find('/');
      const std::string_view vt = rest.substr(0, second);
      const std::string_view vn =
          second == std::string_view::npos ? std::string_view("0") : rest.substr(second + 1);
      std::int64_t unused = 0;
      if ((!vt.empty() || second == std::string_view::npos) && !parse_integer(vt, unused))
        bad("bad face vertex " + excerpt(ref) + " (expected v, v/vt, v//vn or v/vt/vn)");
      if (!parse_integer(vn, unused))
        bad("bad face vertex " + excerpt(ref) + " (expected v, v/vt, v//vn or v/vt/vn)");
    }
    std::int64_t index = 0;
    if (!parse_integer(v, index))
      bad("bad face vertex " + excerpt(ref) + " (expected v, v/vt, v//vn or v/vt/vn)");
    const auto so_far = static_cast<std::int64_t>(mesh_.vertices.size());
    const auto most = static_cast<std::int64_t>(limits_.max_vertices());
    if (index == 0) bad("vertex index 0 is out of range (OBJ counts vertices from 1)");
    if (index < 0) {
      if (index < -so_far)
        bad("vertex index " + std::to_string(index) + " is out of range (" +
            std::to_string(so_far) + " vertices so far)");
      return static_cast<int>(so_far + index);
    }
    if (index > most)
      bad("vertex index " + std::to_string(index) + " is out of range (above the limit of " +
          std::to_string(most) + " vertices)");
    if (index > so_far && index > forward_index_) {
      forward_index_ = index;
      forward_line_ = statement_line_;
    }
    return static_cast<int>(index - 1);
  }

  void face() {
    const std::size_t n = tokens_.size() - 1;
    if (n < 3) bad("a face needs at least 3 vertices, this one has " + std::to_string(n));
    if (n - 2 > limits_.max_triangles - mesh_.triangles.size())
      bad("more than " + std::to_string(limits_.max_triangles) + " triangles");
    corners_.clear();
    for (std::size_t i = 1; i <= n; ++i) corners_.push_back(corner(tokens_[i]));
    for (std::size_t i = 1; i + 1 < n; ++i)  // a fan about the first corner
      mesh_.triangles.push_back({corners_[0], corners_[i], corners_[i + 1]});
  }

  LineReader lines_;
  const std::string& path_;
  const MeshFileLimits& limits_;
  MeshSpec mesh_;
  std::vector<std::string_view> tokens_;
  std::vector<int> corners_;
  std::string joined_;
  std::size_t statement_line_ = 0, forward_line_ = 0;
  std::int64_t forward_index_ = 0;
};

// ---- Writing --------------------------------------------------------------------------------

/// The shortest decimal that reads back to `x`.
std::string shortest(double x) {
  std::array<char, 32> text{};
  const auto [end, ec] = std::to_chars(text.data(), text.data() + text.size(), x);
  return std::string(text.data(), ec == std::errc() ? end : text.data());
}

const Vec3& corner_of(const MeshSpec& mesh, const std::array<int, 3>& t, int c) {
  return mesh.vertices.at(static_cast<std::size_t>(t[static_cast<std::size_t>(c)]));
}

Vec3 unit_normal(const MeshSpec& mesh, const std::array<int, 3>& t) {
  // (b - a) x (c - a) written out: Eigen's cross() is in <Eigen/Geometry>, the engine's only.
  const Vec3& a = corner_of(mesh, t, 0);
  const Vec3 u = corner_of(mesh, t, 1) - a, v = corner_of(mesh, t, 2) - a;
  const Vec3 n(u.y() * v.z() - u.z() * v.y(), u.z() * v.x() - u.x() * v.z(),
               u.x() * v.y() - u.y() * v.x());
  const double length = n.norm();
  return length > 0 && std::isfinite(length) ? Vec3(n / length) : Vec3::Zero();
}

void put_u32(unsigned char* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
void put_float(unsigned char* p, double x, std::size_t vertex) {
  if (!(std::abs(x) <= static_cast<double>(std::numeric_limits<float>::max())))
    throw std::range_error("vertex " + std::to_string(vertex) + " has coordinate " + shortest(x) +
                           ", beyond single precision (binary STL)");
  put_u32(p, std::bit_cast<std::uint32_t>(static_cast<float>(x)));
}

}  // namespace

MeshSpec read_mesh_file(const std::string& path, const MeshFileLimits& limits) {
  // 1. The format by extension, then a regular file within the size limit.
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".stl" && extension != ".obj")
    refuse(path, "unknown extension " + excerpt(extension) + " (sphbim reads .stl and .obj)");
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) refuse(path, "does not exist");
  if (ec) refuse(path, "cannot read: " + ec.message());
  if (!std::filesystem::is_regular_file(status)) refuse(path, "is not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) refuse(path, "cannot read: " + ec.message());
  if (size > limits.max_bytes)
    refuse(path, "is " + std::to_string(size) + " bytes, above the limit of " +
                     std::to_string(limits.max_bytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) refuse(path, std::string("cannot read: ") + std::strerror(errno));
  // 2. The triangles.
  if (extension == ".stl") return read_stl(in, path, size, limits);
  return ObjReader(in, path, limits).read();
}

void write_stl(const MeshSpec& mesh, std::ostream& out) {
  if (mesh.triangles.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::range_error("binary STL holds at most 2^32 - 1 triangles");
  std::array<unsigned char, kStlHeader> header{};
  const std::string_view title = "sphbim mesh (binary STL)";  // never "solid...": that is ASCII
  std::copy(title.begin(), title.end(), header.begin());
  put_u32(header.data() + 80, static_cast<std::uint32_t>(mesh.triangles.size()));
  out.write(reinterpret_cast<const char*>(header.data()), header.size());
  std::array<unsigned char, kStlFacet> facet{};
  for (const auto& t : mesh.triangles) {
    const Vec3 n = unit_normal(mesh, t);
    for (int i = 0; i < 3; ++i) put_float(facet.data() + 4 * i, n[i], 0);
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < 3; ++i)
        put_float(facet.data() + 12 + 12 * c + 4 * i, corner_of(mesh, t, c)[i],
                  static_cast<std::size_t>(t[static_cast<std::size_t>(c)]));
    out.write(reinterpret_cast<const char*>(facet.data()), facet.size());
  }
}

void write_stl_ascii(const MeshSpec& mesh, std::ostream& out) {
  out << "solid sphbim\n";
  for (const auto& t : mesh.triangles) {
    const Vec3 n = unit_normal(mesh, t);
    out << "  facet normal " << shortest(n.x()) << ' ' << shortest(n.y()) << ' ' << shortest(n.z())
        << "\n    outer loop\n";
    for (int c = 0; c < 3; ++c) {
      const Vec3& p = corner_of(mesh, t, c);
      out << "      vertex " << shortest(p.x()) << ' ' << shortest(p.y()) << ' ' << shortest(p.z())
          << '\n';
    }
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid sphbim\n";
}

void write_obj(const MeshSpec& mesh, std::ostream& out) {
  out << "# sphbim mesh: " << mesh.vertices.size() << " vertices, " << mesh.triangles.size()
      << " triangles, counter-clockwise seen from outside\n";
  for (const Vec3& p : mesh.vertices)
    out << "v " << shortest(p.x()) << ' ' << shortest(p.y()) << ' ' << shortest(p.z()) << '\n';
  for (const auto& t : mesh.triangles)
    out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
}

Json mesh_wall_json(const MeshSpec& mesh) {
  Json vertices = Json::array(), triangles = Json::array();
  for (const Vec3& p : mesh.vertices) vertices.push_back({p.x(), p.y(), p.z()});
  for (const auto& t : mesh.triangles) triangles.push_back({t[0], t[1], t[2]});
  return {{"type", "mesh"},
          {"vertices", std::move(vertices)},
          {"triangles", std::move(triangles)},
          {"fluid", mesh.fluid == FluidSide::inside ? "inside" : "outside"}};
}

}  // namespace sphbim::io
