#include "gransph/io/output_dir.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <utility>

#include <unistd.h>
#include <vector>

#include "gransph/core/error.hpp"

namespace gransph {

void ensure_directory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError("option -output_dir: cannot create directory '" + dir + "': " + ec.message());
}

namespace {
bool is_run_output(const std::string& name) {
  auto starts = [&](const char* p) { return name.rfind(p, 0) == 0; };
  auto ends = [&](const char* x) {
    const std::string e(x);
    return name.size() >= e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0;
  };
  return starts("checkpoint_") || starts("particles_") || starts("series.csv") || starts("summary.txt") ||
         starts("options_used.txt") || starts("relaxation.csv") || starts("relaxed_state.csv") ||
         starts("silo.csv") || starts("silo_wall.csv") || name == "snapshots" || starts("snapshots.xmf") ||
         ends(".png");
}
}  // namespace

int set_aside_earlier_run(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> found;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (is_run_output(it->path().filename().string())) found.push_back(it->path());
  if (found.empty()) return 0;
  const fs::path previous = fs::path(dir) / "previous";
  fs::remove_all(previous, ec);
  fs::create_directory(previous, ec);
  if (ec) throw RunError("cannot create " + previous.string() + " for the earlier run's files: " + ec.message());
  for (const auto& p : found) {
    fs::rename(p, previous / p.filename(), ec);
    if (ec) throw RunError("cannot move " + p.string() + " into " + previous.string() + ": " + ec.message());
  }
  return static_cast<int>(found.size());
}

void commit_file(const std::string& tmp, const std::string& final_name) {
  if (std::rename(tmp.c_str(), final_name.c_str()) != 0)
    throw RunError("cannot rename " + tmp + " to " + final_name + ": " + std::strerror(errno));
}

OutputFile::OutputFile(std::string path) : path_(std::move(path)), tmp_(path_ + ".part") {
  file_ = std::fopen(tmp_.c_str(), "w");
  if (!file_) throw RunError("cannot write " + tmp_ + ": " + std::strerror(errno));
}

OutputFile::~OutputFile() {
  if (!file_) return;
  std::fclose(file_);
  std::remove(tmp_.c_str());
}

bool OutputFile::flush() {
  errno = 0;
  if (!failed_ && file_ && (std::fflush(file_) != 0 || std::ferror(file_))) {
    failed_ = true;
    error_ = errno ? std::strerror(errno) : "write error";
  }
  return !failed_;
}

void OutputFile::commit() {
  if (!file_) throw RunError("writing " + path_ + " failed: already closed");
  bool ok = flush();
  std::string why = error_;
  if (ok && fsync(fileno(file_)) != 0 && errno != EINVAL) ok = false, why = std::strerror(errno);
  if (std::fclose(file_) != 0 && ok) ok = false, why = std::strerror(errno);
  file_ = nullptr;
  if (!ok) {
    std::remove(tmp_.c_str());
    throw RunError("writing " + path_ + " failed: " + why);
  }
  commit_file(tmp_, path_);
}

}  // namespace gransph
