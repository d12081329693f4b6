#include "gransph/io/time_series.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "gransph/core/error.hpp"
#include "gransph/io/output_dir.hpp"

namespace gransph {

TimeSeries::TimeSeries(const std::string& path, int rank, long resume_step)
    : tmp_(path + ".part"), path_(path) {
  if (rank != 0) return;
  const std::string header =
      "time,step,dt,kinetic_energy,n_material,max_speed,mass,momentum_x,momentum_y,"
      "momentum_z,wall_seconds,pressure_noise\n";
  // A restart continues the series: keep the earlier rows (same columns) before the restart
  // step, from the file a killed run left under its temporary name, else the finished one.
  std::string kept;
  if (resume_step >= 0) {
    std::FILE* old = std::fopen(tmp_.c_str(), "r");
    if (!old) old = std::fopen(path.c_str(), "r");
    char line[4096];
    if (old && std::fgets(line, sizeof line, old) && line == header) {
      while (std::fgets(line, sizeof line, old)) {
        const std::size_t len = std::strlen(line);
        const char* comma = std::strchr(line, ',');
        if (len > 0 && line[len - 1] == '\n' && comma && std::strtol(comma + 1, nullptr, 10) < resume_step)
          kept += line;
      }
    }
    if (old) std::fclose(old);
  }
  file_ = std::make_unique<OutputFile>(path);
  std::fputs(header.c_str(), file_->get());
  std::fputs(kept.c_str(), file_->get());
}

TimeSeries::~TimeSeries() {
  try {
    close();
  } catch (...) {
    // the run is ending with another error already; the partial file is gone with the object
  }
}

void TimeSeries::close() {
  if (!file_) return;
  auto file = std::move(file_);
  file->commit();
}

bool TimeSeries::write(const Diagnostics& d, double wall) {
  if (!file_) return true;
  std::fprintf(file_->get(), "%.9e,%ld,%.6e,%.9e,%lld,%.6e,%.12e,%.9e,%.9e,%.9e,%.3f,%.6e\n", d.time, d.step,
               d.dt, d.kinetic_energy, static_cast<long long>(d.n_material), d.max_speed, d.mass,
               d.momentum[0], d.momentum[1], d.momentum[2], wall, d.pressure_noise);
  return file_->flush();
}

}  // namespace gransph
