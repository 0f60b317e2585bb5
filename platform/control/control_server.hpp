#pragma once
/// \file control_server.hpp
/// ControlServer: the control socket (docs/control.md). A Unix stream socket at a path, mode
/// 0660 after bind (the unit's UMask=0077 would leave it 0600), so the owner's group may speak
/// to the kiosk. Non-blocking throughout: the frame loop calls poll() once a frame and it never
/// waits (poll(2) with a zero timeout, then non-blocking accept, recv and send).
///
/// Bounds: at most `max_clients` at once, the next told why and closed; a client that leaves
/// more than `max_unread` bytes of replies and events unread is dropped (said in the log), so a
/// stuck agent costs the kiosk a bounded amount of memory; a line over the protocol's limit is
/// answered with an error and the rest of it skipped. Each connection's peer uid and pid
/// (SO_PEERCRED) are logged. Single-threaded: every call from the frame loop's thread.

#include <poll.h>
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "control/control_protocol.hpp"
#include "control/line_reader.hpp"
#include "io/unique_fd.hpp"
#include "talkface/core/result.hpp"

namespace talkface::platform::control {

struct ServerOptions {
  std::string path;                     ///< the socket's path
  std::size_t max_clients = 16;         ///< connections at once
  std::size_t max_unread = 256 * 1024;  ///< bytes waiting for one client before it is dropped
  /// Time one poll() may spend taking clients' lines: past it, what they sent waits in the
  /// sockets for the next frame (read 4 KiB at a time, the first client taken in turn), so 8
  /// clients flooding cost a frame about this much (bench/control_frames_bench.cpp).
  std::chrono::microseconds read_budget{1000};
  ProtocolLimits limits;
};

/// A connection's number, unique for the server's life (never reused).
using ClientId = std::uint64_t;

class ControlServer {
 public:
  using LogFn = std::function<void(const std::string&)>;
  /// One complete line from a client (without its newline). Replies go through send().
  using LineFn = std::function<void(ClientId, std::string_view line)>;
  /// A client gone (closed, failed or dropped): after this its id is unknown to send().
  using GoneFn = std::function<void(ClientId)>;

  /// Binds and listens. A socket file left by a kiosk that died is replaced; one that a live
  /// process answers on, or a path that is not a socket, is an error naming the path.
  static core::Result<ControlServer> listen(ServerOptions options, LogFn log);

  ControlServer(ControlServer&&) noexcept;
  ControlServer& operator=(ControlServer&&) noexcept;
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;
  /// Closes every connection and removes the socket file.
  ~ControlServer();

  /// Accepts, reads and writes what can be without waiting; `on_line` for each line read,
  /// `on_gone` for each client that left.
  void poll(const LineFn& on_line, const GoneFn& on_gone);

  /// Queues a line for one client (written by this call as far as the socket takes it, the rest
  /// by later polls). Unknown ids are ignored: the client may have gone.
  void send(ClientId client, std::string_view line);
  /// Queues a line for every client, or only those subscribed to visemes.
  void broadcast(std::string_view line, bool viseme_only = false);
  /// Whether `client` gets viseme events.
  void subscribe_visemes(ClientId client, bool on);

  std::size_t client_count() const { return clients_.size(); }
  const std::string& path() const { return opt_.path; }
  /// Connections refused (too many) and clients dropped (unread output), for the run's summary.
  std::size_t refused() const { return refused_; }
  std::size_t dropped() const { return dropped_; }

 private:
  struct Client {
    ClientId id = 0;
    UniqueFd fd;
    LineReader reader;
    std::string out;  // bytes not yet written
    pid_t pid = 0;
    uid_t uid = 0;
    bool viseme = false;
    bool gone = false;
  };
  ControlServer(ServerOptions options, LogFn log, UniqueFd listener);
  void accept_all();
  // Reads while `deadline` is ahead; false once it has passed.
  bool read_from(Client& c, const LineFn& on_line, std::chrono::steady_clock::time_point deadline);
  void flush(Client& c);
  void queue(Client& c, std::string_view line);
  void drop(Client& c, const std::string& why);

  ServerOptions opt_;
  LogFn log_;
  UniqueFd listener_;
  std::vector<Client> clients_;
  ClientId next_id_ = 1;
  std::vector<pollfd> pfds_;  // reused by poll(), so an idle frame allocates nothing
  std::size_t first_ = 0;     // the client read first by the next poll, in turn
  std::size_t refused_ = 0, dropped_ = 0;
};

}  // namespace talkface::platform::control
