#include "gransph/io/output_dir.hpp"

#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <utility>

#include <fcntl.h>
#include <signal.h>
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

struct OutputLock::Heartbeat {
  std::mutex m;
  std::condition_variable stop;
  bool done = false;
  std::thread thread;
};

OutputLock::OutputLock(const std::string& dir) {
  const std::string path = dir + "/.gransph.lock";
  char host[256] = "";
  gethostname(host, sizeof host - 1);
  const std::string mine = std::string(host) + " " + std::to_string(getpid()) + "\n";
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd >= 0) {
      const bool ok = write(fd, mine.data(), mine.size()) == static_cast<ssize_t>(mine.size());
      close(fd);
      if (!ok) {
        std::remove(path.c_str());
        throw RunError("cannot write the lock file " + path);
      }
      path_ = path;
      // The heartbeat: touch the lock every lock_heartbeat_seconds until released.
      heartbeat_ = std::make_unique<Heartbeat>();
      heartbeat_->thread = std::thread([hb = heartbeat_.get(), path] {
        std::unique_lock<std::mutex> g(hb->m);
        while (!hb->stop.wait_for(g, std::chrono::duration<double>(lock_heartbeat_seconds), [hb] { return hb->done; })) {
          std::error_code ec;
          std::filesystem::last_write_time(path, std::filesystem::file_time_type::clock::now(), ec);
        }
      });
      return;
    }
    if (errno != EEXIST) throw InputError("option -output_dir: cannot create the lock file " + path + ": " + std::strerror(errno));
    // Held: by a live run, or left by one that was killed?
    std::string holder_host;
    long holder_pid = -1;
    if (std::FILE* f = std::fopen(path.c_str(), "r")) {
      char h[256] = "";
      if (std::fscanf(f, "%255s %ld", h, &holder_pid) == 2) holder_host = h;
      std::fclose(f);
    }
    const bool here = holder_host == host;
    const bool gone = here && holder_pid > 0 && kill(static_cast<pid_t>(holder_pid), 0) != 0 && errno == ESRCH;
    std::error_code ec;
    const auto touched = std::filesystem::last_write_time(path, ec);
    const double age = ec ? 0.0
                          : std::chrono::duration<double>(std::filesystem::file_time_type::clock::now() - touched).count();
    if ((gone || age > lock_stale_seconds) && attempt == 0) {
      std::remove(path.c_str());  // stale: its run is gone, or silent for too long
      continue;
    }
    throw InputError("option -output_dir: " + dir + " is in use by another run (pid " + std::to_string(holder_pid) +
                     " on host " + (holder_host.empty() ? "?" : holder_host) + ", lock file " + path +
                     "; remove it if that run is gone)");
  }
  throw InputError("option -output_dir: cannot take the lock file " + path);
}

void OutputLock::release() {
  if (heartbeat_) {
    {
      std::lock_guard<std::mutex> g(heartbeat_->m);
      heartbeat_->done = true;
    }
    heartbeat_->stop.notify_all();
    heartbeat_->thread.join();
    heartbeat_.reset();
  }
  if (!path_.empty()) std::remove(path_.c_str());
  path_.clear();
}

OutputLock::~OutputLock() { release(); }

}  // namespace gransph
