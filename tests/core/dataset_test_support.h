#pragma once
// A small run for the resume and finish tests: `clips` x `sets` jobs, job j's output
// "c<clip>/s<set>.txt" holding "output of job j", listed by a manifest line as the sweep writes
// one (job, output, hash).
#include <filesystem>
#include <fstream>
#include <string>

#include "core_cpu/content_hash.h"
#include "core_cpu/resume.h"

namespace facemote::test {

struct ToyRun {
  std::size_t clips = 3;
  std::size_t sets = 4;
  std::size_t jobs() const { return clips * sets; }
  std::string output(std::size_t job) const {
    return "c" + std::to_string(job / sets) + "/s" + std::to_string(job % sets) + ".txt";
  }
  std::string content(std::size_t job) const { return "output of job " + std::to_string(job); }
  std::string line(std::size_t job, const std::string& hash) const {
    return "{\"job\":" + std::to_string(job) + ",\"output\":\"" + output(job) + "\",\"hash\":\"" +
           hash + "\"}\n";
  }
  std::string line(std::size_t job) const { return line(job, contentHash(content(job))); }
  JobCatalog catalog(JobRange mine) const {
    return {jobs(),
            mine,
            [this](std::size_t j) { return output(j); },
            [this](std::size_t j, const std::string& h) { return line(j, h); },
            {}};
  }
  // Writes job j's output under `dir` as a finished run leaves it.
  void writeOutput(const std::filesystem::path& dir, std::size_t job) const {
    std::filesystem::create_directories((dir / output(job)).parent_path());
    std::ofstream(dir / output(job), std::ios::binary) << content(job);
  }
};

inline void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace facemote::test
