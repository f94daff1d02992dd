#include "preview/ffmpeg_encoder.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "core_cpu/errno_text.h"

extern char** environ;

namespace facemote::preview {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// ".NAME.tmp-PID-N" beside the target, as writeFileAtomic names its temporaries.
std::string temporaryFor(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  return (target.parent_path() / ("." + target.filename().string() + ".tmp-" +
                                  std::to_string(::getpid()) + "-" + std::to_string(counter++)))
      .string();
}

std::string formatFps(double fps) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", fps);
  return text;
}

// cairo's RGB24 pixel is a native-endian 0x00RRGGBB word.
const char* rawPixelFormat() {
  return std::endian::native == std::endian::little ? "bgr0" : "0rgb";
}

std::vector<std::string> ffmpegArguments(VideoFormat format, int width, int height, double fps,
                                         const std::string& output) {
  std::vector<std::string> args{"ffmpeg",
                                "-hide_banner",
                                "-loglevel",
                                "error",
                                "-y",
                                "-f",
                                "rawvideo",
                                "-pix_fmt",
                                rawPixelFormat(),
                                "-video_size",
                                std::to_string(width) + "x" + std::to_string(height),
                                "-framerate",
                                formatFps(fps),
                                "-i",
                                "pipe:0"};
  // crf 18 for H.264 is close to visually lossless; VP9's scale differs (31 is its usual
  // "good quality" point). yuv420p is what browsers play.
  const std::vector<std::string> codec =
      format == VideoFormat::kMp4
          ? std::vector<std::string>{"-c:v",      "libx264",    "-preset",  "fast",
                                     "-crf",      "18",         "-pix_fmt", "yuv420p",
                                     "-movflags", "+faststart", "-f",       "mp4"}
          : std::vector<std::string>{"-c:v",      "libvpx-vp9", "-crf",      "31",  "-b:v",    "0",
                                     "-deadline", "good",       "-cpu-used", "4",   "-row-mt", "1",
                                     "-pix_fmt",  "yuv420p",    "-f",        "webm"};
  args.insert(args.end(), codec.begin(), codec.end());
  args.push_back(output);
  return args;
}

// The last `limit` bytes ffmpeg wrote to its stderr, on one line.
std::string logTail(int fd, std::size_t limit = 600) {
  const off_t size = ::lseek(fd, 0, SEEK_END);
  if (size <= 0) return "";
  const off_t from = size > static_cast<off_t>(limit) ? size - static_cast<off_t>(limit) : 0;
  std::string text(static_cast<std::size_t>(size - from), '\0');
  const ssize_t n = ::pread(fd, text.data(), text.size(), from);
  text.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

void syncAndRename(const std::string& temporary, const std::string& target) {
  const int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(target + ": cannot sync the video ffmpeg wrote: " + errnoText(err));
  }
  ::close(fd);
  if (::rename(temporary.c_str(), target.c_str()) != 0) {
    throw std::runtime_error(target +
                             ": cannot rename temporary file over it: " + errnoText(errno));
  }
  const fs::path dir = fs::path(target).parent_path();
  const int dirFd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dirFd >= 0) {
    ::fsync(dirFd);  // best effort: the video is already in place
    ::close(dirFd);
  }
}

}  // namespace

std::string findOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t colon = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, colon - start);
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = colon + 1;
  }
  return "";
}

FfmpegEncoder::FfmpegEncoder(const std::string& target, VideoFormat format, int width, int height,
                             double fps)
    : target_(target),
      temporary_(temporaryFor(target)),
      frameBytes_(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4) {
  const std::string ffmpeg = findOnPath("ffmpeg");
  if (ffmpeg.empty()) {
    throw std::runtime_error(target +
                             ": cannot write video: the ffmpeg program is not on PATH; "
                             "install Debian's ffmpeg package (apt-get install ffmpeg)");
  }
  std::FILE* log = std::tmpfile();
  int fds[2];
  if (!log || ::pipe2(fds, O_CLOEXEC) != 0) {
    if (log) std::fclose(log);
    throw std::runtime_error(target + ": cannot start ffmpeg: " + errnoText(errno));
  }
  log_ = ::dup(::fileno(log));
  std::fclose(log);
  pipe_ = fds[1];
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, log_, 2);
  std::vector<std::string> args = ffmpegArguments(format, width, height, fps, temporary_);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int err = ::posix_spawn(&pid_, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (err != 0) {
    pid_ = -1;
    stop();
    throw std::runtime_error(target + ": cannot start " + ffmpeg + ": " + errnoText(err));
  }
  // A write to a pipe ffmpeg has closed must fail with EPIPE, not kill facemote.
  ::signal(SIGPIPE, SIG_IGN);
}

FfmpegEncoder::~FfmpegEncoder() {
  stop();
}

void FfmpegEncoder::writeFrame(const unsigned char* pixels) {
  const auto start = Clock::now();
  std::size_t left = frameBytes_;
  while (left > 0) {
    const ssize_t n = ::write(pipe_, pixels + (frameBytes_ - left), left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("ffmpeg stopped taking frames (" + errnoText(errno) + ")");
    left -= static_cast<std::size_t>(n);
  }
  times_.blocked += secondsSince(start);
}

void FfmpegEncoder::finish() {
  const auto start = Clock::now();
  ::close(pipe_);
  pipe_ = -1;
  const int status = wait();
  times_.finishing = secondsSince(start);
  if (status != 0) fail("ffmpeg failed (exit " + std::to_string(status) + ")");
  syncAndRename(temporary_, target_);
  done_ = true;
  stop();
}

void FfmpegEncoder::fail(const std::string& what) {
  if (pipe_ >= 0) {
    ::close(pipe_);
    pipe_ = -1;
  }
  if (pid_ > 0) wait();
  const std::string said = log_ >= 0 ? logTail(log_) : "";
  stop();
  throw std::runtime_error(target_ + ": " + what + (said.empty() ? "" : ": " + said));
}

int FfmpegEncoder::wait() {
  int status = 0;
  struct rusage usage {};
  pid_t r;
  do {
    r = ::wait4(pid_, &status, 0, &usage);
  } while (r < 0 && errno == EINTR);
  pid_ = -1;
  times_.encoderCpu = usage.ru_utime.tv_sec + usage.ru_utime.tv_usec * 1e-6 +
                      usage.ru_stime.tv_sec + usage.ru_stime.tv_usec * 1e-6;
  if (r < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void FfmpegEncoder::stop() noexcept {
  if (pipe_ >= 0) ::close(pipe_);
  pipe_ = -1;
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  if (log_ >= 0) ::close(log_);
  log_ = -1;
  if (!done_) ::unlink(temporary_.c_str());
}

}  // namespace facemote::preview
