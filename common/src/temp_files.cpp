#include "groundstar/common/temp_files.hpp"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>
#include <string>

namespace groundstar {

namespace {

// Signals are process-wide, so this table is too: the one mutable static of the project.
// A handler may only make async-signal-safe calls, so paths live in fixed buffers and the
// handler reads a slot only while its state says the path is complete.
constexpr int kFree = 0, kWriting = 1, kLive = 2;
struct Slot {
  std::atomic<int> state{kFree};
  char path[PATH_MAX];
};
std::array<Slot, 64> g_slots;

extern "C" void remove_and_reraise(int sig) {
  for (Slot& s : g_slots) {
    if (s.state.load(std::memory_order_acquire) == kLive) ::unlink(s.path);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

void install_temp_file_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = remove_and_reraise;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

TempFileGuard::TempFileGuard(const std::filesystem::path& path) {
  const std::string p = std::filesystem::absolute(path).string();
  if (p.size() >= PATH_MAX) return;
  for (int i = 0; i < int(g_slots.size()); ++i) {
    int expected = kFree;
    if (g_slots[std::size_t(i)].state.compare_exchange_strong(expected, kWriting)) {
      std::memcpy(g_slots[std::size_t(i)].path, p.c_str(), p.size() + 1);
      g_slots[std::size_t(i)].state.store(kLive, std::memory_order_release);
      slot_ = i;
      return;
    }
  }
}

TempFileGuard::~TempFileGuard() {
  if (slot_ >= 0) g_slots[std::size_t(slot_)].state.store(kFree, std::memory_order_release);
}

std::filesystem::path temp_path_for(const std::filesystem::path& path) {
  return path.string() + ".tmp." + std::to_string(static_cast<long>(::getpid()));
}

void remove_stale_temp_files(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const std::string prefix = path.filename().string() + ".tmp.";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.empty() || pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    // No such process: its owner is gone. (A live process, or one of another user, keeps it.)
    if (::kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      if (it->is_regular_file(rm)) fs::remove(it->path(), rm);
    }
  }
}

}  // namespace groundstar
