// control_frames_bench: the frame loop never waits for a client of the control socket,
// measured. It runs a headless kiosk with --control (paced to the wall clock) and
// --frame-times twice: once with no client (idle), once with 8 clients sending requests as fast
// as the kiosk takes them, each reading its replies as they come. It prints the p50, p99 and
// largest frame interval of both runs and the difference of the p99s (the goal: within 2 ms).
//
//     control_frames_bench [SECONDS] [FPS]     (default 30 s a run at 30 fps)
//
// The clients send status, hello, set captions, subscribe, an unknown command and malformed
// JSON, round and round: every kind of line the frame loop parses and answers. No say: a
// headless kiosk's frame waits for the synthesis of the chunk its time needs (a simulated clock
// gives the same video however fast the voice is; firmware_app/kiosk_voice.hpp), which is the
// voice's wait, not a client's.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "kiosk_process.hpp"

namespace {

namespace fs = std::filesystem;

constexpr int kClients = 8;

struct Figures {
  std::size_t intervals = 0;
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
};

// The frame intervals of a --frame-times file, the first second left out (start-up: the
// first frames are made before the pacing has its footing).
Figures intervals(const fs::path& log, int fps) {
  std::ifstream in(log);
  std::vector<long long> t;
  for (long long ns; in >> ns;) t.push_back(ns);
  std::vector<double> d;
  for (std::size_t i = std::size_t(fps) + 1; i < t.size(); ++i)
    d.push_back(double(t[i] - t[i - 1]) / 1e6);
  Figures f;
  f.intervals = d.size();
  if (d.empty()) return f;
  std::sort(d.begin(), d.end());
  const auto at = [&](double q) {
    return d[std::min(d.size() - 1, std::size_t(q * double(d.size())))];
  };
  f.p50_ms = at(0.50);
  f.p99_ms = at(0.99);
  f.max_ms = d.back();
  return f;
}

pid_t start_kiosk(const fs::path& dir, const fs::path& sock, const fs::path& log, int fps) {
  return talkface::testing::spawn_quiet(
      {TALKFACE_BIN, "run", "--display", "headless", "--renderer", "cpu", "--size", "320x180",
       "--fps", std::to_string(fps), "--data-dir", TALKFACE_BUILD_ASSETS_DIR, "--out",
       (dir / "kiosk.y4m").string(), "--control", sock.string(), "--frame-times", log.string()},
      dir / "kiosk.err");
}

// One client: writes whenever the socket takes more, reads whenever replies are there, until
// `stop`. Returns the reply and event lines read.
std::uint64_t flood(int fd, const std::atomic<bool>& stop) {
  static const char* const kLines[] = {
      "{\"cmd\":\"status\",\"id\":1}\n",
      "{\"cmd\":\"hello\",\"id\":2}\n",
      "{\"cmd\":\"set\",\"captions\":true,\"id\":3}\n",
      "{\"cmd\":\"subscribe\",\"viseme\":false,\"id\":4}\n",
      "{\"cmd\":\"shout\",\"id\":5}\n",
      "{\"cmd\":\"say\",\n",
  };
  std::string out;
  for (const char* l : kLines) out += l;
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  std::size_t sent = 0;  // of out, round and round
  std::uint64_t lines = 0;
  char buf[65536];
  while (!stop.load(std::memory_order_relaxed)) {
    pollfd p{fd, POLLIN | POLLOUT, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    if (p.revents & (POLLERR | POLLHUP)) break;
    if (p.revents & POLLIN) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n <= 0) break;
      lines += std::uint64_t(std::count(buf, buf + n, '\n'));
    }
    if (p.revents & POLLOUT) {
      const ssize_t n = ::write(fd, out.data() + sent, out.size() - sent);
      if (n > 0) sent = (sent + std::size_t(n)) % out.size();
    }
  }
  return lines;
}

struct Run {
  Figures frames;
  std::uint64_t lines = 0;  // read by the clients
  int exit_code = -1;
};

Run run(const fs::path& dir, int clients, int seconds, int fps) {
  const fs::path sock = dir / "control.sock", log = dir / "frames.txt";
  fs::remove(sock);
  Run r;
  const pid_t pid = start_kiosk(dir, sock, log, fps);
  if (pid <= 0) return r;
  // One connection to know the kiosk is up; closed at once for the idle run.
  const int probe = talkface::testing::connect_when_up(sock);
  if (probe < 0) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    return r;
  }
  ::close(probe);
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  std::vector<std::uint64_t> lines(std::size_t(clients), 0);
  for (int c = 0; c < clients; ++c) {
    const int fd = talkface::testing::connect_when_up(sock);
    threads.emplace_back([fd, &stop, &lines, c] {
      lines[std::size_t(c)] = flood(fd, stop);
      ::close(fd);
    });
  }
  std::this_thread::sleep_for(std::chrono::seconds(seconds + 1));  // the first second is left out
  stop = true;
  for (std::thread& t : threads) t.join();
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.frames = intervals(log, fps);
  for (std::uint64_t n : lines) r.lines += n;
  return r;
}

void print(const char* what, const Run& r, int seconds) {
  std::printf(
      "%-9s %6zu intervals  p50 %7.3f ms  p99 %7.3f ms  max %7.3f ms  %9.0f lines/s read"
      "  exit %d\n",
      what, r.frames.intervals, r.frames.p50_ms, r.frames.p99_ms, r.frames.max_ms,
      double(r.lines) / seconds, r.exit_code);
}

}  // namespace

int main(int argc, char** argv) {
  const int seconds = argc > 1 ? std::atoi(argv[1]) : 30;
  const int fps = argc > 2 ? std::atoi(argv[2]) : 30;
  if (seconds < 2 || fps < 1 || fps > 240) {
    std::fprintf(stderr, "usage: control_frames_bench [SECONDS >= 2] [FPS 1-240]\n");
    return 2;
  }
  const fs::path dir =
      fs::temp_directory_path() / ("control_frames_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::printf("headless kiosk, cpu renderer 320x180 at %d fps (%.3f ms a frame), %d s a run\n", fps,
              1000.0 / fps, seconds);
  const Run idle = run(dir, 0, seconds, fps);
  print("idle", idle, seconds);
  const Run loaded = run(dir, kClients, seconds, fps);
  print("8 clients", loaded, seconds);
  std::printf("p99 difference: %+.3f ms (goal: within 2 ms)\n",
              loaded.frames.p99_ms - idle.frames.p99_ms);
  const bool ok = idle.exit_code == 0 && loaded.exit_code == 0 && idle.frames.intervals > 0 &&
                  loaded.frames.intervals > 0;
  if (!ok)
    std::fprintf(stderr, "a run failed: see %s/kiosk.err\n", dir.c_str());
  else
    fs::remove_all(dir);
  return ok ? 0 : 1;
}
