#pragma once
// Video through Debian's ffmpeg program: raw frames piped to `ffmpeg -f rawvideo`, which writes
// H.264 (yuv420p) in MP4 or VP9 in WebM to a temporary beside the target, renamed over it only
// when ffmpeg succeeds.
#include <sys/types.h>

#include <cstddef>
#include <string>

namespace facemote::preview {

enum class VideoFormat { kMp4, kWebm };

// Seconds spent, for the benchmark's "where the time goes".
struct EncoderTimes {
  double blocked = 0;     // waiting for ffmpeg to take frames from the pipe
  double finishing = 0;   // waiting for ffmpeg after the last frame
  double encoderCpu = 0;  // ffmpeg's own CPU time (user + system), from its exit status
};

// The full path of `program` on PATH, or "" when there is none.
std::string findOnPath(const std::string& program);

// One encoder writes one file. Neither copied nor moved: it owns a child process and a
// temporary. Starting one ignores SIGPIPE for good (a CLI loses nothing by it), so a write to an
// ffmpeg that has quit fails with EPIPE instead of killing facemote.
class FfmpegEncoder {
 public:
  // Starts ffmpeg for `width` x `height` frames (both even) at `fps`. Throws std::runtime_error
  // naming the Debian package when ffmpeg is not installed.
  FfmpegEncoder(const std::string& target, VideoFormat format, int width, int height, double fps);
  // An unfinished encoder stops ffmpeg and removes the temporary: no partial video is left.
  ~FfmpegEncoder();
  FfmpegEncoder(const FfmpegEncoder&) = delete;
  FfmpegEncoder& operator=(const FfmpegEncoder&) = delete;

  // One frame as cairo's RGB24 image data: width x height pixels of 4 bytes, rows packed.
  void writeFrame(const unsigned char* pixels);
  // Ends the stream, waits for ffmpeg, and puts the video in place. Throws std::runtime_error
  // with ffmpeg's own message when it failed.
  void finish();
  const EncoderTimes& times() const { return times_; }

 private:
  [[noreturn]] void fail(const std::string& what);
  int wait();  // reaps ffmpeg; its exit status, or -1 if a signal ended it
  void stop() noexcept;

  std::string target_;
  std::string temporary_;
  std::size_t frameBytes_ = 0;
  pid_t pid_ = -1;
  int pipe_ = -1;
  int log_ = -1;  // ffmpeg's stderr, read back for error messages
  bool done_ = false;
  EncoderTimes times_;
};

}  // namespace facemote::preview
