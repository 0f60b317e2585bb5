/* loop-rec: the virtual board's recorder of what talkface played (tests/vboard). It captures the
 * other end of snd-aloop's loopback card, 16-bit mono, and writes the samples to RAW and, after
 * every read, one line to TIMES:
 *
 *     T_NS INDEX
 *
 * T_NS is CLOCK_MONOTONIC (the clock of talkface's frame log) and INDEX the position in RAW of the
 * sample being captured at that moment: samples already written + those read now + what the card
 * holds captured but unread (snd_pcm_delay). The host (check_sync.py) maps a frame's predicted
 * flip to the sound heard then with the nearest line.
 *
 *     loop-rec DEVICE RATE RAW TIMES
 *
 * The device may go away (the board unbinds snd-aloop mid-speech) and come back: a failed read
 * closes it, a line "# lost T_NS" is written, and it is opened again every 50 ms; "# open T_NS"
 * marks each open. An overrun (the guest stalled longer than the 2 s buffer) is "# xrun T_NS"; the
 * samples lost there are not in RAW, which is why every line carries its own INDEX.
 * SIGTERM ends it. Linked against alsa-lib (its shared library, taken into the initramfs). */
#include <alsa/asoundlib.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static volatile sig_atomic_t stop;
static void on_term(int sig) {
  (void)sig;
  stop = 1;
}

static long long now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static snd_pcm_t* open_capture(const char* dev, unsigned rate) {
  snd_pcm_t* pcm = NULL;
  if (snd_pcm_open(&pcm, dev, SND_PCM_STREAM_CAPTURE, 0) < 0) return NULL;
  /* 2 s of buffer: TCG can stall the guest for a second; 20 ms periods. */
  if (snd_pcm_set_params(pcm, SND_PCM_FORMAT_S16_LE, SND_PCM_ACCESS_RW_INTERLEAVED, 1, rate, 0,
                         2000000) < 0) {
    snd_pcm_close(pcm);
    return NULL;
  }
  /* Started now: a capture starts by itself only once a read asks for start_threshold frames,
   * which snd_pcm_set_params puts at the whole buffer. Idle, the loopback captures silence. */
  if (snd_pcm_start(pcm) < 0) {
    snd_pcm_close(pcm);
    return NULL;
  }
  return pcm;
}

int main(int argc, char** argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: loop-rec DEVICE RATE RAW TIMES\n");
    return 2;
  }
  const char* dev = argv[1];
  const unsigned rate = (unsigned)atoi(argv[2]);
  FILE* raw = fopen(argv[3], "wb");
  FILE* times = fopen(argv[4], "w");
  if (rate < 8000 || !raw || !times) {
    fprintf(stderr, "loop-rec: bad rate '%s' or cannot create %s / %s\n", argv[2], argv[3],
            argv[4]);
    return 2;
  }
  signal(SIGTERM, on_term);
  signal(SIGINT, on_term);
  snd_lib_error_set_handler(NULL);
  const snd_pcm_uframes_t chunk = rate / 50; /* 20 ms */
  short* buf = malloc(chunk * sizeof *buf);
  long long written = 0;
  snd_pcm_t* pcm = NULL;
  while (!stop) {
    if (!pcm) {
      pcm = open_capture(dev, rate);
      if (!pcm) {
        struct timespec ts = {0, 50000000};
        nanosleep(&ts, NULL);
        continue;
      }
      fprintf(times, "# open %lld\n", now_ns());
      fflush(times);
    }
    snd_pcm_sframes_t n = snd_pcm_readi(pcm, buf, chunk);
    if (n == -EPIPE) {
      fprintf(times, "# xrun %lld\n", now_ns());
      snd_pcm_prepare(pcm);
      continue;
    }
    if (n < 0) {
      if (n == -EINTR) continue;
      fprintf(times, "# lost %lld %s\n", now_ns(), snd_strerror((int)n));
      fflush(times);
      snd_pcm_close(pcm);
      pcm = NULL;
      continue;
    }
    snd_pcm_sframes_t delay = 0;
    if (snd_pcm_delay(pcm, &delay) < 0) delay = 0;
    const long long t = now_ns(); /* right after the card's position was read */
    fwrite(buf, sizeof *buf, (size_t)n, raw);
    written += n;
    fprintf(times, "%lld %lld\n", t, written + delay);
  }
  if (pcm) snd_pcm_close(pcm);
  fclose(raw);
  fclose(times);
  return 0;
}
