#include "protocol.hpp"

#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace sphbim::cli::mpi {
namespace {

template <class T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

void put_text(std::string& out, const std::string& text) {
  put(out, static_cast<std::uint64_t>(text.size()));
  out += text;
}

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  bool done() const { return at_ == bytes_.size(); }
  template <class T>
  T get() {
    T value;
    need(sizeof value);
    std::memcpy(&value, bytes_.data() + at_, sizeof value);
    at_ += sizeof value;
    return value;
  }
  std::string text() {
    const auto size = get<std::uint64_t>();
    need(size);
    std::string t = bytes_.substr(at_, size);
    at_ += size;
    return t;
  }

 private:
  void need(std::size_t size) const {
    if (bytes_.size() - at_ < size) throw std::runtime_error("sphbim-mpi: truncated message");
  }
  const std::string& bytes_;
  std::size_t at_ = 0;
};

}  // namespace

std::string encode(const std::vector<RenderedPoint>& points) {
  std::string out;
  for (const RenderedPoint& p : points) {
    put(out, p.index);
    put(out, static_cast<std::uint8_t>(p.reason ? 1 : 0));
    put(out, p.seconds);
    put_text(out, p.reason.value_or(""));
    put_text(out, p.text);
  }
  return out;
}

std::vector<RenderedPoint> decode(const std::string& bytes) {
  std::vector<RenderedPoint> points;
  Reader in(bytes);
  while (!in.done()) {
    RenderedPoint p;
    p.index = in.get<std::int64_t>();
    const bool failed = in.get<std::uint8_t>() != 0;
    p.seconds = in.get<double>();
    std::string reason = in.text();
    if (failed) p.reason = std::move(reason);
    p.text = in.text();
    points.push_back(std::move(p));
  }
  return points;
}

int broadcast_int(int value) {
  MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return value;
}

std::string broadcast_text(std::string text) {
  auto size = static_cast<std::uint64_t>(text.size());
  MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  text.resize(size);
  // In pieces: MPI counts are int.
  constexpr std::uint64_t kPiece = 1 << 30;
  for (std::uint64_t at = 0; at < size; at += kPiece) {
    const auto piece = static_cast<int>(std::min(kPiece, size - at));
    MPI_Bcast(text.data() + at, piece, MPI_CHAR, 0, MPI_COMM_WORLD);
  }
  return text;
}

TestHooks test_hooks_from_environment() {
  TestHooks hooks;
  if (const char* abort = std::getenv("SPHBIM_MPI_TEST_ABORT")) {
    char* colon = nullptr;
    hooks.abort_rank = static_cast<int>(std::strtol(abort, &colon, 10));
    if (colon && *colon == ':') hooks.abort_after = std::strtoll(colon + 1, nullptr, 10);
  }
  if (const char* fail = std::getenv("SPHBIM_MPI_TEST_FAIL")) {
    hooks.fail_index = std::strtoll(fail, nullptr, 10);
  }
  if (const char* reuse = std::getenv("SPHBIM_MPI_TEST_REUSE")) hooks.reuse = *reuse == '1';
  return hooks;
}

}  // namespace sphbim::cli::mpi
