#include "input/hid_keyboard_source.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <hidapi/hidapi.h>
#include <linux/hidraw.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>

#include "input/hid_keyboard.hpp"
#include "talkface/core/utf8.hpp"

namespace talkface::platform::input {
namespace {

constexpr double kReadInterval = 0.008;         // seconds: a USB keyboard's report interval
constexpr std::size_t kMaxReportsPerPoll = 64;  // so that one chatty device cannot starve the app

// hidapi's strings are wchar_t, UTF-32 on Linux.
std::string utf8_of(const wchar_t* w) {
  std::string s;
  if (w == nullptr) return s;
  for (; *w != 0; ++w) core::append_utf8(s, static_cast<char32_t>(*w));
  return s;
}

// RAII for a hid_device.
struct HidDeviceCloser {
  void operator()(hid_device* d) const { hid_close(d); }
};
using HidDevicePtr = std::unique_ptr<hid_device, HidDeviceCloser>;

struct OpenKeyboard {
  std::string path;
  NodeStamp stamp;  // of the node it was opened from: another stamp is another device
  HidDevicePtr device;
  HidKeyboard keyboard;
};

// The node's stamp, from stat(): none (zeros) when the path cannot be stat'ed.
NodeStamp stamp_of(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return {};
  return {std::uint64_t(st.st_ino),
          std::int64_t(st.st_ctim.tv_sec) * 1000000000LL + st.st_ctim.tv_nsec};
}

std::string basename_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

namespace detail {
struct HidState {
  HidConfig config;
  LogFn log;
  KeyboardLayout layout;
  std::vector<OpenKeyboard> keyboards;
  std::map<std::string, NodeStamp> skipped;  // no keyboard or failed to open: until that node goes
  double next_scan = -std::numeric_limits<double>::infinity();
  bool first_scan = true;
  bool initialised = false;
  HidState(HidConfig c, LogFn l, KeyboardLayout k)
      : config(std::move(c)), log(std::move(l)), layout(std::move(k)) {}
  HidState(const HidState&) = delete;
  HidState& operator=(const HidState&) = delete;
  ~HidState() {
    keyboards.clear();  // close devices before hid_exit
    if (initialised) hid_exit();
  }
};
}  // namespace detail

std::map<std::string, NodeStamp> list_hidraw_nodes(const std::string& dir) {
  std::map<std::string, NodeStamp> nodes;
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return nodes;
  while (const dirent* e = ::readdir(d)) {
    if (std::strncmp(e->d_name, "hidraw", 6) != 0) continue;
    const std::string path = dir + "/" + e->d_name;
    const NodeStamp stamp = stamp_of(path);
    if (stamp != NodeStamp{}) nodes.emplace(path, stamp);  // else gone between readdir and stat
  }
  ::closedir(d);
  return nodes;
}

core::Result<std::vector<std::uint8_t>> read_report_descriptor(const std::string& path) {
  // sysfs first: it needs no access to the node itself.
  std::ifstream sys("/sys/class/hidraw/" + basename_of(path) + "/device/report_descriptor",
                    std::ios::binary);
  if (sys) {
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(sys)),
                                    std::istreambuf_iterator<char>());
    if (!bytes.empty()) return bytes;
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0)
    return core::Error{"hid: " + path + ": cannot read report descriptor: " + std::strerror(errno)};
  int size = 0;
  hidraw_report_descriptor desc{};
  std::string failure;
  if (::ioctl(fd, HIDIOCGRDESCSIZE, &size) < 0) {
    failure = std::string("HIDIOCGRDESCSIZE: ") + std::strerror(errno);
  } else {
    desc.size = static_cast<std::uint32_t>(size);
    if (::ioctl(fd, HIDIOCGRDESC, &desc) < 0)
      failure = std::string("HIDIOCGRDESC: ") + std::strerror(errno);
  }
  ::close(fd);
  if (!failure.empty())
    return core::Error{"hid: " + path + ": cannot read report descriptor: " + failure};
  return std::vector<std::uint8_t>(desc.value, desc.value + desc.size);
}

core::Result<std::unique_ptr<HidKeyboardSource>> HidKeyboardSource::create(const HidConfig& config,
                                                                           LogFn log) {
  auto layout = KeyboardLayout::create(config.layout);
  if (!layout) return layout.error();
  return create(config, std::move(layout).value(), std::move(log));
}

core::Result<std::unique_ptr<HidKeyboardSource>> HidKeyboardSource::create(const HidConfig& config,
                                                                           KeyboardLayout layout,
                                                                           LogFn log) {
  if (hid_init() != 0)
    return core::Error{"hid: cannot initialise hidapi: " + utf8_of(hid_error(nullptr))};
  auto s = std::make_unique<detail::HidState>(config, log ? std::move(log) : LogFn(log_to_stderr),
                                              std::move(layout));
  s->initialised = true;
  s->log("hid: layout " + s->layout.name() +
         (s->layout.composes() ? ", dead keys compose" : ", dead keys off") + ", repeat after " +
         std::to_string(static_cast<int>(config.repeat.delay * 1000 + 0.5)) + " ms at " +
         std::to_string(static_cast<int>(config.repeat.rate + 0.5)) + " Hz");
  return std::unique_ptr<HidKeyboardSource>(new HidKeyboardSource(std::move(s)));
}

HidKeyboardSource::HidKeyboardSource(std::unique_ptr<detail::HidState> s) : s_(std::move(s)) {}
HidKeyboardSource::~HidKeyboardSource() = default;

core::Status HidKeyboardSource::open_path(const std::string& path, double now, EventQueue& out) {
  return open_named(path, stamp_of(path), std::string(), now, out);
}

core::Status HidKeyboardSource::open_named(const std::string& path, NodeStamp stamp,
                                           const std::string& product, double now,
                                           EventQueue& out) {
  for (const auto& k : s_->keyboards)
    if (k.path == path) return {};
  auto descriptor = read_report_descriptor(path);
  if (!descriptor) return descriptor.error();
  const std::string name = product.empty() ? basename_of(path) : product;
  auto keyboard = HidKeyboard::create(descriptor.value(), s_->layout, s_->config.repeat, name);
  if (!keyboard) return core::Error{"hid: " + path + " (" + keyboard.error().message + ")"};
  errno = 0;
  HidDevicePtr dev(hid_open_path(path.c_str()));
  if (!dev) {
    const int err = errno;
    std::string why = utf8_of(hid_error(nullptr));
    if (why.empty()) why = err != 0 ? std::strerror(err) : "unknown error";
    return core::Error{"hid: " + path + " (" + name + "): cannot open: " + why};
  }
  hid_set_nonblocking(dev.get(), 1);
  s_->keyboards.push_back({path, stamp, std::move(dev), std::move(keyboard).value()});
  const HidKeyboard& kb = s_->keyboards.back().keyboard;
  s_->log("hid: keyboard \"" + name + "\" (" + path + "): " + kb.format_summary() +
          (s_->first_scan ? "" : ", added"));
  InputEvent e;
  e.kind = InputEvent::Kind::DeviceAdded;
  e.time = now;
  set_device_name(e, name);
  out.push(e);
  return {};
}

void HidKeyboardSource::rescan(double now, EventQueue& out) {
  // The scan reads /dev only: which hidraw nodes exist, and their inode and ctime, which the
  // kernel makes anew for each device. Keyboards whose node went or was replaced are dropped;
  // hidapi's enumeration (a walk through sysfs for the product names) runs only when a node is
  // new, never once a second, and so never in the middle of the kernel tearing a device down.
  const std::map<std::string, NodeStamp> nodes = list_hidraw_nodes(s_->config.dev_dir);
  auto same = [&](const std::string& path, NodeStamp stamp) {
    const auto it = nodes.find(path);
    return it != nodes.end() && it->second == stamp;
  };
  for (std::size_t i = s_->keyboards.size(); i-- > 0;)
    if (!same(s_->keyboards[i].path, s_->keyboards[i].stamp)) drop(i, now, out);
  for (auto it = s_->skipped.begin(); it != s_->skipped.end();)
    it = same(it->first, it->second) ? std::next(it)
                                     : s_->skipped.erase(it);  // retry when replugged

  std::vector<std::pair<std::string, NodeStamp>> fresh;
  for (const auto& [path, stamp] : nodes) {
    bool known = s_->skipped.count(path) > 0;
    for (const auto& k : s_->keyboards) known = known || k.path == path;
    if (!known) fresh.emplace_back(path, stamp);
  }
  if (!fresh.empty()) {
    std::map<std::string, std::string>
        product;  // path -> product; a device lists once per collection
    hid_device_info* list = hid_enumerate(0, 0);
    for (hid_device_info* d = list; d != nullptr; d = d->next) {
      if (d->path == nullptr) continue;
      std::string name = utf8_of(d->product_string);
      if (name.empty()) {
        char id[16];
        std::snprintf(id, sizeof id, "%04x:%04x", d->vendor_id, d->product_id);
        name = id;
      }
      product.emplace(d->path, name);
    }
    hid_free_enumeration(list);
    for (const auto& [path, stamp] : fresh) {
      const auto p = product.find(path);
      core::Status st =
          open_named(path, stamp, p == product.end() ? std::string() : p->second, now, out);
      if (!st) {
        s_->log(st.error().message + ", skipped");
        s_->skipped.emplace(path, stamp);
      }
    }
  }
  if (s_->first_scan && s_->keyboards.empty()) s_->log("hid: no keyboard found; watching for one");
  s_->first_scan = false;
}

void HidKeyboardSource::drop(std::size_t i, double now, EventQueue& out) {
  OpenKeyboard& k = s_->keyboards[i];
  s_->log("hid: " + k.keyboard.name() + " (" + k.path + ") removed");
  InputEvent e;
  e.kind = InputEvent::Kind::DeviceRemoved;
  e.time = now;
  set_device_name(e, k.keyboard.name());
  out.push(e);
  s_->keyboards.erase(s_->keyboards.begin() + static_cast<std::ptrdiff_t>(i));
}

void HidKeyboardSource::poll(double now, EventQueue& out) {
  if (now >= s_->next_scan) {
    s_->next_scan = now + s_->config.rescan_interval;
    rescan(now, out);
  }
  std::uint8_t buf[512];
  for (std::size_t i = s_->keyboards.size(); i-- > 0;) {
    OpenKeyboard& k = s_->keyboards[i];
    bool failed = false;
    for (std::size_t r = 0; r < kMaxReportsPerPoll; ++r) {
      const int n = hid_read(k.device.get(), buf, sizeof buf);
      if (n < 0) {
        failed = true;
        break;
      }
      if (n == 0) break;
      k.keyboard.on_report({buf, static_cast<std::size_t>(n)}, now, out);
    }
    if (failed) {
      // Pulled out: the read fails before the next scan sees it gone.
      drop(i, now, out);
      continue;
    }
    k.keyboard.tick(now, out);
  }
}

double HidKeyboardSource::next_wakeup(double now) const {
  double t = s_->next_scan;
  if (!s_->keyboards.empty()) t = std::min(t, now + kReadInterval);
  for (const auto& k : s_->keyboards) t = std::min(t, k.keyboard.next_wakeup());
  return t;
}

std::vector<std::string> HidKeyboardSource::open_paths() const {
  std::vector<std::string> paths;
  for (const auto& k : s_->keyboards) paths.push_back(k.path);
  return paths;
}

}  // namespace talkface::platform::input
