#include "cli/cli_support.hpp"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "sphbim/types.hpp"

namespace sphbim::cli {
namespace {

int report(int status, const std::string& message) {
  std::cerr << "sphbim: error: " << message << '\n';
  return status;
}

std::string read_stream(std::istream& in, std::size_t max_bytes) {
  // In chunks, stopping one byte beyond the limit (enough for parse_json_text to refuse the
  // document): a buffer of the whole limit, zero-filled, cost a small scene's evaluation
  // about 25 ms of its 50.
  constexpr std::size_t kChunk = 64 * 1024;
  std::string text;
  while (text.size() <= max_bytes && in) {
    const std::size_t at = text.size();
    const std::size_t want = std::min(kChunk, max_bytes + 1 - at);
    text.resize(at + want);
    in.read(text.data() + at, static_cast<std::streamsize>(want));
    text.resize(at + static_cast<std::size_t>(in.gcount()));
  }
  return text;
}

}  // namespace

int run_guarded(const CommandRun& run) {
  try {
    return run();
  } catch (const io::InputError& e) {
    return report(kExitBadInput, e.what());
  } catch (const InvalidScene& e) {
    return report(kExitBadInput, e.what());
  } catch (const NumericalError& e) {
    return report(kExitNumerical, std::string("numerical: ") + e.what());
  } catch (const std::exception& e) {
    return report(kExitFailure, std::string("internal: ") + e.what());
  } catch (...) {
    return report(kExitFailure, "internal: unknown exception");
  }
}

std::string read_input(const std::string& path, const io::ParseLimits& limits) {
  if (path == "-") return read_stream(std::cin, limits.max_bytes);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw io::InputError(path, "is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::InputError(path, std::string("cannot read: ") + std::strerror(errno));
  std::string text = read_stream(in, limits.max_bytes);
  if (in.bad()) throw io::InputError(path, std::string("cannot read: ") + std::strerror(errno));
  return text;
}

AtomicFile::AtomicFile(std::filesystem::path target, std::string option)
    : target_(std::move(target)),
      temporary_(target_.string() + ".tmp." + std::to_string(::getpid())),
      option_(std::move(option)) {
  std::error_code ec;
  if (std::filesystem::is_directory(target_, ec))
    throw io::InputError(option_, "cannot write " + target_.string() + ": is a directory");
  out_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    throw io::InputError(option_, "cannot write " + target_.string() + ": " + std::strerror(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

void AtomicFile::close() {
  if (!out_.is_open()) return;
  out_.close();
  if (!out_) throw std::runtime_error("writing " + temporary_.string() + " failed");
}

void AtomicFile::commit() {
  close();
  std::filesystem::rename(temporary_, target_);  // atomic on one file system
  committed_ = true;
}

void add_limit_options(CLI::App& app, Limits& limits) {
  app.add_option("--max-particles", limits.max_particles,
                 "Refuse scenes needing more particles per probe and realization")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-faces", limits.max_faces, "Refuse scenes needing more face points")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof(set), &set) == 0) {
    const int count = CPU_COUNT(&set);
    if (count > 0) return count;
  }
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void add_threads_option(CLI::App& app, int& threads, const std::string& description) {
  threads = available_cores();
  app.add_option("--threads", threads, description + " (default: every core this process may use)")
      ->check(CLI::Range(1, kMaxThreads))
      ->capture_default_str();
}

}  // namespace sphbim::cli
