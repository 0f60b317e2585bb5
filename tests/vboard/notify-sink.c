// notify-sink: the board's stand-in for systemd's notification socket. Binds an AF_UNIX
// datagram socket at PATH and writes each message talkface sends (sd_notify: READY=1,
// STATUS=..., WATCHDOG=1, STOPPING=1) as one line to stdout, after the CLOCK_MONOTONIC time it
// arrived, newlines inside a message as '|':
//
//   notify-sink PATH >notify.log
//   12.345678 READY=1|STATUS=showing the face at 640x480
//
// It runs until killed. Built static, like uhid-kbd, for the board's initramfs.
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

int main(int argc, char** argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: notify-sink PATH\n");
    return 2;
  }
  const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  struct sockaddr_un a;
  memset(&a, 0, sizeof a);
  a.sun_family = AF_UNIX;
  if (strlen(argv[1]) >= sizeof a.sun_path) {
    fprintf(stderr, "notify-sink: %s: path too long\n", argv[1]);
    return 1;
  }
  strcpy(a.sun_path, argv[1]);
  unlink(argv[1]);
  if (fd < 0 || bind(fd, (struct sockaddr*)&a, sizeof a) != 0) {
    perror("notify-sink: bind");
    return 1;
  }
  char buf[4096];
  for (;;) {
    const ssize_t n = recv(fd, buf, sizeof buf - 1, 0);
    if (n < 0) continue;
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    for (ssize_t i = 0; i < n; ++i)
      if (buf[i] == '\n') buf[i] = '|';
    buf[n] = '\0';
    printf("%ld.%06ld %s\n", (long)t.tv_sec, t.tv_nsec / 1000, buf);
    fflush(stdout);
  }
}
