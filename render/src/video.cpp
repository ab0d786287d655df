#include "groundstar/render/video.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"

extern char** environ;

namespace groundstar::render {
namespace {

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

}  // namespace

std::optional<VideoFormat> video_format_for(const std::filesystem::path& path) {
  const std::string ext = files::extension_of(path);
  if (ext == ".mp4") return VideoFormat::kMp4;
  if (ext == ".webm") return VideoFormat::kWebm;
  return std::nullopt;
}

bool program_available(const std::string& program) {
  if (program.empty()) return false;
  if (program.find('/') != std::string::npos) return ::access(program.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream dirs{std::string(path)};
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    std::filesystem::path candidate =
        dir.empty() ? std::filesystem::path(".") : std::filesystem::path(dir);
    candidate /= program;
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0) {
      return true;
    }
  }
  return false;
}

VideoEncoder::VideoEncoder(const std::filesystem::path& output, const VideoOptions& options)
    : output_(output), options_(options) {
  const std::string where = output.string();
  if (options.width <= 0 || options.height <= 0 || options.width % 2 || options.height % 2) {
    throw InputError(where + ": video size " + std::to_string(options.width) + "x" +
                     std::to_string(options.height) + ": width and height must be even and > 0");
  }
  if (!(options.fps > 0) || options.fps > 1000) {
    throw InputError(where + ": frame rate " + format_number(options.fps) +
                     ": must be in (0, 1000]");
  }
  if (!program_available(options.ffmpeg)) {
    throw InputError(where + ": cannot encode video: program '" + options.ffmpeg +
                     "' not found (install ffmpeg, e.g. scripts/install-deps.sh; or write a PNG "
                     "sequence to a directory DIR/)");
  }
  const std::filesystem::path dir = output.has_parent_path() ? output.parent_path() : ".";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  // The format is given to ffmpeg (-f), so the temporary names need no extension. Both are
  // removed if the run is killed, and those of a crashed run by the next one.
  const std::filesystem::path log_name = output.string() + ".log";
  remove_stale_temp_files(output);
  remove_stale_temp_files(log_name);
  tmp_ = temp_path_for(output);
  log_ = temp_path_for(log_name);
  tmp_guard_ = std::make_unique<TempFileGuard>(tmp_);
  log_guard_ = std::make_unique<TempFileGuard>(log_);

  const int log_fd = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) {
    throw InputError(where + ": cannot write beside it (" + std::strerror(errno) + ")");
  }
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    ::close(log_fd);
    throw InputError(where + ": cannot create a pipe to ffmpeg (" + std::strerror(errno) + ")");
  }

  std::vector<std::string> args = {
      options.ffmpeg,
      "-hide_banner",
      "-loglevel",
      "error",
      "-y",
      "-f",
      "rawvideo",
      "-pix_fmt",
      "rgb24",
      "-s",
      std::to_string(options.width) + "x" + std::to_string(options.height),
      "-r",
      format_number(options.fps),
      "-i",
      "pipe:0"};
  if (options.format == VideoFormat::kMp4) {
    args.insert(args.end(),
                {"-c:v", "libx264", "-preset", options.preset, "-crf", std::to_string(options.crf),
                 "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4"});
  } else {
    args.insert(args.end(),
                {"-c:v", "libvpx-vp9", "-deadline", "realtime", "-cpu-used", "8", "-row-mt", "1",
                 "-b:v", "0", "-crf", std::to_string(std::clamp(options.crf + 10, 0, 63)),
                 "-pix_fmt", "yuv420p", "-f", "webm"});
  }
  args.push_back(tmp_.string());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
  posix_spawn_file_actions_adddup2(&actions, log_fd, 1);
  posix_spawn_file_actions_adddup2(&actions, log_fd, 2);
  pid_t pid = -1;
  const int rc =
      ::posix_spawnp(&pid, options.ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  ::close(log_fd);
  if (rc != 0) {
    ::close(fds[1]);
    std::filesystem::remove(log_, ec);
    throw InputError(where + ": cannot start '" + options.ffmpeg + "' (" + std::strerror(rc) + ")");
  }
  pid_ = pid;
  pipe_fd_ = fds[1];
}

VideoEncoder::~VideoEncoder() {
  if (!finished_) abort();
}

std::string VideoEncoder::ffmpeg_errors() const {
  std::ifstream in(log_);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last += (last.empty() ? "" : "; ") + line;
  }
  if (last.size() > 400) last = "..." + last.substr(last.size() - 400);
  return last.empty() ? "no message" : last;
}

void VideoEncoder::writer_loop() {
  // A dead ffmpeg must be an error, not SIGPIPE: the signal is blocked in this thread (it
  // goes to the thread that writes), and write() returns EPIPE.
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &block, nullptr);
  for (;;) {
    std::vector<std::uint8_t> buf;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;  // closing and drained
      buf = std::move(queue_.front());
      queue_.pop_front();
    }
    cv_.notify_all();
    const std::uint8_t* p = buf.data();
    std::size_t left = buf.size();
    int error = 0;
    while (left > 0) {
      const ssize_t n = ::write(pipe_fd_, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        error = errno;
        break;
      }
      p += n;
      left -= std::size_t(n);
    }
    std::lock_guard lock(mutex_);
    spare_.push_back(std::move(buf));
    if (error != 0) {
      write_error_ = error;
      queue_.clear();
      cv_.notify_all();
      return;
    }
  }
}

void VideoEncoder::stop_writer() noexcept {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  cv_.notify_all();
  if (writer_.joinable()) writer_.join();
}

void VideoEncoder::fail_stopped() {
  const std::string where = output_.string();
  stop_writer();
  ::close(pipe_fd_);
  pipe_fd_ = -1;
  ::kill(pid_, SIGKILL);  // it closed its input; do not wait for it to finish otherwise
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  const std::string msg = ffmpeg_errors();
  abort();
  throw InputError(where + ": ffmpeg stopped after " + std::to_string(frames_) +
                   " frame(s): " + msg);
}

void VideoEncoder::write(const Image& frame) {
  const std::string where = output_.string();
  if (finished_ || pipe_fd_ < 0) throw InputError(where + ": video already finished");
  if (frame.width() != options_.width || frame.height() != options_.height) {
    throw InputError(where + ": frame " + std::to_string(frame.width()) + "x" +
                     std::to_string(frame.height()) + " does not match the video's size");
  }
  if (!writer_.joinable()) writer_ = std::thread([this] { writer_loop(); });
  std::vector<std::uint8_t> buf;
  {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return queue_.size() < 2 || write_error_ != 0; });
    if (write_error_ != 0) {
      lock.unlock();
      fail_stopped();
    }
    if (!spare_.empty()) {
      buf = std::move(spare_.front());
      spare_.pop_front();
    }
  }
  buf.assign(frame.bytes().begin(), frame.bytes().end());
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(buf));
  }
  cv_.notify_all();
  ++frames_;
}

void VideoEncoder::finish() {
  const std::string where = output_.string();
  if (finished_) return;
  stop_writer();  // drains the queue into the pipe
  if (write_error_ != 0) fail_stopped();
  ::close(pipe_fd_);
  pipe_fd_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string msg = ffmpeg_errors();
    abort();
    throw InputError(where + ": ffmpeg failed: " + msg);
  }
  std::error_code ec;
  std::filesystem::rename(tmp_, output_, ec);
  if (ec) {
    abort();
    throw InputError(where + ": cannot rename the finished video into place (" + ec.message() +
                     ")");
  }
  std::filesystem::remove(log_, ec);
  finished_ = true;
}

void VideoEncoder::abort() noexcept {
  // Kill ffmpeg first: a writer blocked on a full pipe then fails with EPIPE and exits.
  if (pid_ > 0) ::kill(pid_, SIGKILL);
  {
    std::lock_guard lock(mutex_);
    queue_.clear();
  }
  stop_writer();
  if (pipe_fd_ >= 0) {
    ::close(pipe_fd_);
    pipe_fd_ = -1;
  }
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
  std::filesystem::remove(log_, ec);
  finished_ = true;
}

}  // namespace groundstar::render
