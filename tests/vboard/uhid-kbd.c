// uhid-kbd: a virtual USB boot keyboard through /dev/uhid, driven by commands on stdin, for the
// virtual board (tests/vboard). The kernel's hid core gives it a /dev/hidrawN, which is what
// talkface's hidapi (hidraw) keyboard source opens.
//
// Commands, one a line:
//   create         create the device (UHID_CREATE2 with the HID 1.11 boot keyboard descriptor)
//   destroy        destroy it (UHID_DESTROY): the hidraw node goes away, as on an unplug
//   type TEXT      type TEXT (a-z A-Z 0-9 space . , ! ?) as press/release input reports;
//                  waits first (up to 15 s) until someone has opened the hidraw node
//   enter          press and release Enter
//   sleep MS       wait MS milliseconds (still answering the kernel's requests)
//   quit           destroy and exit
// Logs "uhid-kbd: ..." lines on stderr. Exit status 0, or 1 on an error (named on stderr).
//
// Built static for the guest (no shared libraries in the initramfs needed).
#include <errno.h>
#include <fcntl.h>
#include <linux/uhid.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

// HID 1.11, appendix B.1: the boot protocol keyboard (8-byte input report: modifiers, reserved,
// six key codes; 1-byte LED output report).
static const unsigned char kBootKeyboard[] = {
    0x05, 0x01, 0x09, 0x06, 0xa1, 0x01,              // Usage Page (Desktop), Usage (Keyboard), Collection (App)
    0x05, 0x07, 0x19, 0xe0, 0x29, 0xe7, 0x15, 0x00,  // Usage Page (Keys), Usage Min/Max (E0..E7), Logical 0..1
    0x25, 0x01, 0x75, 0x01, 0x95, 0x08, 0x81, 0x02,  // 8 x 1 bit, Input (Data, Var, Abs): modifiers
    0x95, 0x01, 0x75, 0x08, 0x81, 0x01,              // 1 x 8 bit, Input (Const): reserved
    0x95, 0x05, 0x75, 0x01, 0x05, 0x08, 0x19, 0x01,  // 5 x 1 bit, Usage Page (LEDs), Usage Min 1
    0x29, 0x05, 0x91, 0x02,                          // Usage Max 5, Output (Data, Var, Abs): LEDs
    0x95, 0x01, 0x75, 0x03, 0x91, 0x01,              // 1 x 3 bit, Output (Const): padding
    0x95, 0x06, 0x75, 0x08, 0x15, 0x00, 0x25, 0x65,  // 6 x 8 bit, Logical 0..101
    0x05, 0x07, 0x19, 0x00, 0x29, 0x65, 0x81, 0x00,  // Usage Page (Keys), Usage 0..101, Input (Data, Array)
    0xc0,                                            // End Collection
};

static int g_fd = -1;
static int g_created = 0;
static int g_open = 0;  // the hidraw node is open (UHID_OPEN seen, no UHID_CLOSE since)

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int send_event(const struct uhid_event* ev) {
  if (write(g_fd, ev, sizeof *ev) != (ssize_t)sizeof *ev) {
    fprintf(stderr, "uhid-kbd: write to /dev/uhid: %s\n", strerror(errno));
    return -1;
  }
  return 0;
}

// Answers the kernel's events until `ms` milliseconds have passed.
static void pump(int ms) {
  const double end = now_s() + ms * 1e-3;
  for (;;) {
    const int left = (int)((end - now_s()) * 1e3);
    if (left <= 0) return;
    struct pollfd p = {g_fd, POLLIN, 0};
    if (poll(&p, 1, left) <= 0) continue;
    struct uhid_event ev;
    if (read(g_fd, &ev, sizeof ev) <= 0) continue;
    switch (ev.type) {
      case UHID_OPEN: g_open = 1; fprintf(stderr, "uhid-kbd: opened\n"); break;
      case UHID_CLOSE: g_open = 0; fprintf(stderr, "uhid-kbd: closed\n"); break;
      case UHID_GET_REPORT: {  // not used by hidraw readers; answer so that nobody waits
        struct uhid_event r;
        memset(&r, 0, sizeof r);
        r.type = UHID_GET_REPORT_REPLY;
        r.u.get_report_reply.id = ev.u.get_report.id;
        r.u.get_report_reply.err = EIO;
        send_event(&r);
        break;
      }
      case UHID_SET_REPORT: {
        struct uhid_event r;
        memset(&r, 0, sizeof r);
        r.type = UHID_SET_REPORT_REPLY;
        r.u.set_report_reply.id = ev.u.set_report.id;
        send_event(&r);
        break;
      }
      default: break;
    }
  }
}

static int create(void) {
  struct uhid_event ev;
  memset(&ev, 0, sizeof ev);
  ev.type = UHID_CREATE2;
  snprintf((char*)ev.u.create2.name, sizeof ev.u.create2.name, "talkface vboard keyboard");
  snprintf((char*)ev.u.create2.phys, sizeof ev.u.create2.phys, "vboard/uhid0");
  memcpy(ev.u.create2.rd_data, kBootKeyboard, sizeof kBootKeyboard);
  ev.u.create2.rd_size = sizeof kBootKeyboard;
  ev.u.create2.bus = BUS_USB;
  ev.u.create2.vendor = 0x1d6b;  // Linux Foundation
  ev.u.create2.product = 0x0104;
  if (send_event(&ev) != 0) return -1;
  g_created = 1;
  g_open = 0;
  fprintf(stderr, "uhid-kbd: created\n");
  return 0;
}

static int destroy(void) {
  if (!g_created) return 0;
  struct uhid_event ev;
  memset(&ev, 0, sizeof ev);
  ev.type = UHID_DESTROY;
  if (send_event(&ev) != 0) return -1;
  g_created = g_open = 0;
  fprintf(stderr, "uhid-kbd: destroyed\n");
  return 0;
}

static int report(unsigned char modifiers, unsigned char key) {
  struct uhid_event ev;
  memset(&ev, 0, sizeof ev);
  ev.type = UHID_INPUT2;
  ev.u.input2.size = 8;
  ev.u.input2.data[0] = modifiers;
  ev.u.input2.data[2] = key;
  return send_event(&ev);
}

// HID usage (keyboard page) and shift for a character; 0 when it has no key here.
static unsigned char usage_of(char c, unsigned char* shift) {
  *shift = 0;
  if (c >= 'a' && c <= 'z') return (unsigned char)(0x04 + (c - 'a'));
  if (c >= 'A' && c <= 'Z') { *shift = 0x02; return (unsigned char)(0x04 + (c - 'A')); }
  if (c >= '1' && c <= '9') return (unsigned char)(0x1e + (c - '1'));
  switch (c) {
    case '0': return 0x27;
    case ' ': return 0x2c;
    case '.': return 0x37;
    case ',': return 0x36;
    case '!': *shift = 0x02; return 0x1e;
    case '?': *shift = 0x02; return 0x38;
    default: return 0;
  }
}

static int press(unsigned char shift, unsigned char key) {
  if (report(shift, key) != 0) return -1;
  pump(40);
  if (report(0, 0) != 0) return -1;
  pump(40);
  return 0;
}

static int wait_open(void) {
  for (int i = 0; i < 150 && !g_open; ++i) pump(100);
  if (!g_open) fprintf(stderr, "uhid-kbd: nobody opened the keyboard within 15 s\n");
  return g_open ? 0 : -1;
}

int main(void) {
  g_fd = open("/dev/uhid", O_RDWR | O_CLOEXEC);
  if (g_fd < 0) {
    fprintf(stderr, "uhid-kbd: /dev/uhid: %s\n", strerror(errno));
    return 1;
  }
  char line[512];
  while (fgets(line, sizeof line, stdin)) {
    line[strcspn(line, "\n")] = 0;
    int st = 0;
    if (strcmp(line, "create") == 0) st = create();
    else if (strcmp(line, "destroy") == 0) st = destroy();
    else if (strcmp(line, "quit") == 0) break;
    else if (strcmp(line, "enter") == 0) st = wait_open() != 0 ? -1 : press(0, 0x28);
    else if (strncmp(line, "sleep ", 6) == 0) pump(atoi(line + 6));
    else if (strncmp(line, "type ", 5) == 0) {
      st = wait_open();
      for (const char* c = line + 5; st == 0 && *c; ++c) {
        unsigned char shift;
        const unsigned char key = usage_of(*c, &shift);
        if (key == 0) {
          fprintf(stderr, "uhid-kbd: no key for '%c'\n", *c);
          st = -1;
        } else {
          st = press(shift, key);
        }
      }
      if (st == 0) fprintf(stderr, "uhid-kbd: typed \"%s\"\n", line + 5);
    } else if (line[0] != 0) {
      fprintf(stderr, "uhid-kbd: unknown command \"%s\"\n", line);
      st = -1;
    }
    if (st != 0) {
      destroy();
      return 1;
    }
  }
  destroy();
  return 0;
}
