#pragma once
// Streams RGB frames to the ffmpeg program through a pipe: MP4 (H.264, yuv420p) or WebM
// (VP9). Nothing is buffered beyond the pipe. The video is written to a temporary name
// beside the output and renamed into place by finish(); destroyed unfinished (an error),
// the encoder kills ffmpeg and removes the temporary file.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "groundstar/common/temp_files.hpp"
#include "groundstar/render/image.hpp"

namespace groundstar::render {

enum class VideoFormat { kMp4, kWebm };

struct VideoOptions {
  int width = 1280, height = 720;
  double fps = 30.0;
  VideoFormat format = VideoFormat::kMp4;
  std::string ffmpeg = "ffmpeg";     // program name (looked up on PATH) or path
  int crf = 23;                      // quality: lower is better and larger
  std::string preset = "ultrafast";  // x264 preset (MP4)
};

/// The format an output name asks for: .mp4 or .webm (case-insensitive); nullopt otherwise.
[[nodiscard]] std::optional<VideoFormat> video_format_for(const std::filesystem::path& path);

/// True if `program` can be started (found on PATH or executable at that path).
[[nodiscard]] bool program_available(const std::string& program);

class VideoEncoder {
 public:
  /// Starts ffmpeg. Throws InputError when ffmpeg cannot be found or started, or the
  /// size is odd or zero.
  VideoEncoder(const std::filesystem::path& output, const VideoOptions& options);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  /// Queues one frame (must match the size) for the writer thread, which feeds the pipe
  /// while the caller renders the next; at most two frames wait. Throws InputError if
  /// ffmpeg has died, with its last error lines.
  void write(const Image& frame);
  /// Closes the pipe, waits for ffmpeg, renames the file into place. Throws InputError
  /// with ffmpeg's message if it failed.
  void finish();
  std::int64_t frames() const { return frames_; }

 private:
  void abort() noexcept;
  std::string ffmpeg_errors() const;
  void writer_loop();
  void stop_writer() noexcept;
  [[noreturn]] void fail_stopped();

  std::filesystem::path output_, tmp_, log_;
  std::unique_ptr<TempFileGuard> tmp_guard_, log_guard_;
  VideoOptions options_;
  int pipe_fd_ = -1;
  int pid_ = -1;
  std::int64_t frames_ = 0;
  bool finished_ = false;

  // The writer thread and its bounded queue.
  std::thread writer_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::vector<std::uint8_t>> queue_, spare_;
  bool closing_ = false;
  int write_error_ = 0;  // errno of a failed write to the pipe
};

}  // namespace groundstar::render
