// The control socket's live `set` of voice, wpm and volume, end to end: a headless kiosk with
// --control and ALSA's `file` plugin as its sound card (as run_audio_cli_test), driven by a
// client on the socket.
// - an utterance started after a set is made with the new voice, rate and volume, one that was
//   being said when the set came keeps the old ones (to the sample: what the device recorded is
//   what the speech pipeline makes of each utterance with its settings);
// - status reports what was set; an unknown voice and a voice file that does not load are
//   refused with their reasons, and nothing of such a set is taken;
// - with --speech none (no voice), a set wpm changes the next utterance's duration;
// - a voice is opened on the speech worker, not in a frame: with the set's voice file a FIFO
//   that nobody writes yet, the open blocks the worker and the frames go on (status's frame
//   count rises, other requests are answered) until the test writes the FIFO; a voice that is
//   missing, a directory or no voice file is refused naming the file and the reason, and the
//   kiosk goes on speaking in the voice it had.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "kiosk_process.hpp"
#include "speech_pipeline.hpp"

namespace {

namespace fs = std::filesystem;
namespace tt = talkface::testing;
using nlohmann::json;
using talkface::app::SpeechPipeline;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("talkface_run_set_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// A headless kiosk on a control socket in `dir`, its stderr in dir/kiosk.err.
class Kiosk {
 public:
  Kiosk(const fs::path& dir, const std::vector<std::string>& extra) : sock_(dir / "control.sock") {
    std::vector<std::string> args = {TALKFACE_BIN,    "run",
                                     "--display",     "headless",
                                     "--renderer",    "cpu",
                                     "--size",        "160x90",
                                     "--fps",         "25",
                                     "--data-dir",    TALKFACE_BUILD_ASSETS_DIR,
                                     "--out",         (dir / "kiosk.y4m").string(),
                                     "--control",     sock_.string(),
                                     "--max-seconds", "120"};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = tt::spawn_quiet(args, dir / "kiosk.err");
  }
  ~Kiosk() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (fd_ >= 0) ::close(fd_);
  }

  bool connect() {
    if (pid_ > 0) fd_ = tt::connect_when_up(sock_);
    return fd_ >= 0;
  }

  void send(const json& request) {
    const std::string line = request.dump() + "\n";
    ASSERT_EQ(::write(fd_, line.data(), line.size()), ssize_t(line.size()));
  }

  // The next line that `pred` takes, within 60 s; the lines before it are kept in seen().
  json wait_for(const std::function<bool(const json&)>& pred) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    for (;;) {
      for (std::size_t nl; (nl = buf_.find('\n')) != std::string::npos;) {
        json j = json::parse(buf_.substr(0, nl));
        buf_.erase(0, nl + 1);
        seen_.push_back(j);
        if (pred(j)) return j;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          end - std::chrono::steady_clock::now());
      if (left.count() <= 0) return json();
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, int(left.count())) <= 0) continue;
      char chunk[65536];
      const ssize_t n = ::read(fd_, chunk, sizeof chunk);
      if (n <= 0) return json();
      buf_.append(chunk, std::size_t(n));
    }
  }
  json reply(int id) {
    return wait_for([id](const json& j) { return j.contains("id") && j["id"] == id; });
  }
  json request(json r, int id) {
    r["id"] = id;
    send(r);
    return reply(id);
  }
  void wait_end(const std::string& utterance) {
    const json e = wait_for([&](const json& j) {
      return j.value("event", "") == "utterance-end" && j.value("utterance", "") == utterance;
    });
    ASSERT_FALSE(e.is_null()) << "no utterance-end for " << utterance;
    EXPECT_EQ(e["status"], "done") << utterance;
  }
  const std::vector<json>& seen() const { return seen_; }

  // SIGTERM, then the exit code (-1 if it did not exit by itself).
  int stop() {
    if (pid_ <= 0) return -1;
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  fs::path sock_;
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string buf_;
  std::vector<json> seen_;
};

// What the kiosk's worker makes of `text` with these settings, chunk by chunk.
std::vector<std::int16_t> synthesised(const std::string& text, const std::string& voice, double wpm,
                                      int volume) {
  talkface::app::SpeechOptions o;
  o.voice = voice;
  o.volume = volume;
  auto p = SpeechPipeline::load(TALKFACE_BUILD_ASSETS_DIR, o);
  EXPECT_TRUE(p.ok()) << p.error().message;
  std::vector<std::int16_t> all;
  if (!p.ok()) return all;
  talkface::core::TimingOptions timing;
  timing.words_per_minute = wpm;
  for (const std::string& chunk : SpeechPipeline::chunks(text)) {
    const auto s = p.value().speak(chunk, {}, timing);
    all.insert(all.end(), s.audio.samples.begin(), s.audio.samples.end());
  }
  return all;
}

constexpr char kNoVoiceFile[] =
    ": not a Flite voice file that loads (.flitevox): it does not begin with Flite's header "
    "CMU_FLITE_CG_VOXDATA-v2.0";
constexpr char kFirst[] = "Good morning. The desk opens at nine.";
constexpr char kSecond[] = "Hello there, welcome.";

TEST(RunSetCliTest, ASetTakesEffectFromTheNextUtterance) {
  const fs::path dir = scratch("voice");
  const fs::path raw = dir / "sound.raw";
  Kiosk k(dir, {"--audio-device", "file:'" + raw.string() + "',raw"});
  ASSERT_TRUE(k.connect()) << tt::slurp(dir / "kiosk.err");

  const json hello = k.request({{"cmd", "hello"}}, 1);
  EXPECT_EQ(hello["voices"], json({"slt", "awb", "rms", "kal16"}));
  ASSERT_EQ(k.request({{"cmd", "say"}, {"text", kFirst}}, 2)["utterance"], "2");
  // The set comes while "2" is said: its reply before that utterance's end.
  const json set = k.request({{"cmd", "set"}, {"voice", "awb"}, {"wpm", 250}, {"volume", 40}}, 3);
  EXPECT_EQ(set, json({{"id", 3}, {"ok", true}, {"voice", "awb"}, {"wpm", 250.0}, {"volume", 40}}));
  for (const json& j : k.seen())
    EXPECT_FALSE(j.value("event", "") == "utterance-end") << "the set came too late: " << j;
  const json status = k.request({{"cmd", "status"}}, 4);
  EXPECT_EQ(status["voice"], "awb");
  EXPECT_EQ(status["wpm"], 250.0);
  EXPECT_EQ(status["volume"], 40);
  EXPECT_EQ(status["speaking"]["utterance"], "2");
  k.wait_end("2");
  ASSERT_EQ(k.request({{"cmd", "say"}, {"text", kSecond}}, 5)["utterance"], "5");
  k.wait_end("5");

  // Refused whole: nothing of these is taken.
  EXPECT_EQ(k.request({{"cmd", "set"}, {"voice", "hal"}, {"wpm", 100}}, 6)["error"],
            "set: unknown voice 'hal' (built-in voices: slt, awb, rms, kal16; or a path to a "
            ".flitevox file)");
  std::ofstream(dir / "broken.flitevox") << "not a voice";
  const std::string broken = (dir / "broken.flitevox").string();
  EXPECT_EQ(k.request({{"cmd", "set"}, {"voice", broken}}, 7)["error"],
            "set: voice " + broken + kNoVoiceFile);
  const json after = k.request({{"cmd", "status"}}, 8);
  EXPECT_EQ(after["voice"], "awb");
  EXPECT_EQ(after["wpm"], 250.0);
  EXPECT_EQ(k.stop(), 0) << tt::slurp(dir / "kiosk.err");

  // The first utterance whole in slt at 165 wpm and full volume, the second in awb.
  std::vector<std::int16_t> want = synthesised(kFirst, "slt", 165, 100);
  ASSERT_GT(SpeechPipeline::chunks(kFirst).size(), 1u);  // the set came between its chunks
  const std::size_t first = want.size();
  const std::vector<std::int16_t> second = synthesised(kSecond, "awb", 250, 40);
  want.insert(want.end(), second.begin(), second.end());
  const auto got = tt::raw_samples(raw);
  ASSERT_EQ(got.size(), want.size()) << "first utterance " << first << " samples";
  EXPECT_TRUE(got == want) << "the recorded samples differ from the synthesised ones";
  // And it is not the same either way: slt would have said the second otherwise.
  EXPECT_NE(synthesised(kSecond, "slt", 165, 100).size(), second.size());
  fs::remove_all(dir);
}

// The duration of the utterance being said, from status.
double speaking_duration(Kiosk& k, int id) {
  const json s = k.request({{"cmd", "status"}}, id);
  return s["speaking"].is_null() ? -1.0 : s["speaking"]["duration"].get<double>();
}

TEST(RunSetCliTest, WithoutAVoiceWpmStillCountsAndVoiceIsRefused) {
  const fs::path dir = scratch("none");
  Kiosk k(dir, {"--speech", "none", "--wpm", "120"});
  ASSERT_TRUE(k.connect()) << tt::slurp(dir / "kiosk.err");
  k.request({{"cmd", "say"}, {"text", kSecond}}, 1);
  const double slow = speaking_duration(k, 2);
  k.request({{"cmd", "stop"}}, 3);
  EXPECT_EQ(k.request({{"cmd", "set"}, {"wpm", 240}}, 4)["wpm"], 240.0);
  k.request({{"cmd", "say"}, {"text", kSecond}}, 5);
  const double fast = speaking_duration(k, 6);
  ASSERT_GT(slow, 0);
  ASSERT_GT(fast, 0);
  EXPECT_LT(fast, slow * 0.7) << "120 wpm: " << slow << " s, 240 wpm: " << fast << " s";
  EXPECT_EQ(k.request({{"cmd", "set"}, {"voice", "awb"}}, 7)["error"],
            "set: \"voice\": the speech engine is none (silent), there is no voice to change");
  EXPECT_EQ(k.stop(), 0) << tt::slurp(dir / "kiosk.err");
  fs::remove_all(dir);
}

// Writes `text` into the FIFO at `path` once its reader (the kiosk's worker) has it open; false
// if no reader came within 60 s.
bool feed_fifo(const fs::path& path, const std::string& text) {
  for (int i = 0; i < 600; ++i) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);  // ENXIO: no reader
    if (fd >= 0) {
      const bool ok = ::write(fd, text.data(), text.size()) == ssize_t(text.size());
      ::close(fd);
      return ok;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

TEST(RunSetCliTest, AVoiceOpensOnTheWorkerWhileTheFramesGoOn) {
  const fs::path dir = scratch("slow");
  const fs::path raw = dir / "sound.raw";
  Kiosk k(dir, {"--audio-device", "file:'" + raw.string() + "',raw"});
  ASSERT_TRUE(k.connect()) << tt::slurp(dir / "kiosk.err");
  // A built-in voice opened on the worker: the reply comes once it is open, and counts.
  EXPECT_EQ(k.request({{"cmd", "set"}, {"voice", "awb"}}, 1),
            json({{"id", 1}, {"ok", true}, {"voice", "awb"}}));
  k.request({{"cmd", "say"}, {"text", kSecond}}, 2);
  k.wait_end("2");

  // The open of a FIFO blocks until someone writes it: the worker waits, the frame loop not.
  const fs::path slow = dir / "slow.flitevox";
  ASSERT_EQ(::mkfifo(slow.c_str(), 0600), 0) << std::strerror(errno);
  k.send({{"cmd", "set"}, {"id", 3}, {"voice", slow.string()}, {"wpm", 300}});
  const json first = k.request({{"cmd", "status"}}, 4);
  ASSERT_FALSE(first.is_null()) << "no status reply: the frame loop waits for the voice";
  const std::uint64_t from = first["counters"]["frames"];
  std::uint64_t frames = from;
  for (int id = 5; frames < from + 25 && id < 1000; ++id) {  // a second of frames at 25 fps
    const json st = k.request({{"cmd", "status"}}, id);
    ASSERT_FALSE(st.is_null()) << "no status reply while the voice opens";
    EXPECT_EQ(st["voice"], "awb");  // nothing of the set is taken before its voice is open
    EXPECT_EQ(st["wpm"], 165.0);
    EXPECT_GE(st["counters"]["frames"].get<std::uint64_t>(), frames);
    frames = st["counters"]["frames"];
  }
  EXPECT_GE(frames, from + 25);
  for (const json& j : k.seen()) EXPECT_NE(j.value("id", json()), json(3)) << "answered early";

  // Written: no voice file, refused naming it and why; nothing of the set taken.
  ASSERT_TRUE(feed_fifo(slow, "not a voice\n"));
  EXPECT_EQ(k.reply(3)["error"], "set: voice " + slow.string() + kNoVoiceFile);
  const fs::path missing = dir / "missing.flitevox";
  EXPECT_EQ(k.request({{"cmd", "set"}, {"voice", missing.string()}}, 1001)["error"],
            "set: voice " + missing.string() + ": cannot read it: No such file or directory");
  const fs::path folder = dir / "voices/";
  fs::create_directories(folder);
  EXPECT_EQ(k.request({{"cmd", "set"}, {"voice", folder.string()}}, 1002)["error"],
            "set: voice " + folder.string() + ": cannot read it: Is a directory");
  if (::geteuid() != 0) {  // root reads a file of mode 0000 all the same
    const fs::path locked = dir / "locked.flitevox";
    std::ofstream(locked) << "CMU_FLITE_CG_VOXDATA-v2.0";
    fs::permissions(locked, fs::perms::none);
    EXPECT_EQ(k.request({{"cmd", "set"}, {"voice", locked.string()}}, 1003)["error"],
              "set: voice " + locked.string() + ": cannot read it: Permission denied");
  }
  const json after = k.request({{"cmd", "status"}}, 1004);
  EXPECT_EQ(after["voice"], "awb");
  EXPECT_EQ(after["wpm"], 165.0);

  // And the kiosk speaks on in awb, to the sample. Made in the same order as the kiosk made
  // them: Flite carries state from one synthesis to the next in a process (the second of two
  // alike differed from the first after 19 samples), so the second is not the first's copy.
  k.request({{"cmd", "say"}, {"text", kSecond}}, 1005);
  k.wait_end("1005");
  EXPECT_EQ(k.stop(), 0) << tt::slurp(dir / "kiosk.err");
  std::vector<std::int16_t> want = synthesised(kSecond, "awb", 165, 100);
  const std::vector<std::int16_t> again = synthesised(kSecond, "awb", 165, 100);
  want.insert(want.end(), again.begin(), again.end());
  const auto got = tt::raw_samples(raw);
  ASSERT_EQ(got.size(), want.size());
  EXPECT_TRUE(got == want) << "the recorded samples differ from awb's";
  fs::remove_all(dir);
}

}  // namespace
