#include "align/mfcc.hpp"

#include <aubio/aubio.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

namespace talkface::platform::align {
namespace {

constexpr int kMinRate = 16000;  // Slaney's 40 bands reach 6,854 Hz: Nyquist must be above
constexpr int kMaxRate = 192000;

core::Error error(std::string_view name, const std::string& reason) {
  return core::Error{std::string(name) + ": " + reason};
}

// aubio's objects, freed however compute_mfcc leaves.
struct AubioDeleter {
  void operator()(aubio_pvoc_t* p) const { del_aubio_pvoc(p); }
  void operator()(aubio_mfcc_t* p) const { del_aubio_mfcc(p); }
  void operator()(fvec_t* p) const { del_fvec(p); }
  void operator()(cvec_t* p) const { del_cvec(p); }
};
template <class T>
using AubioPtr = std::unique_ptr<T, AubioDeleter>;

}  // namespace

core::Result<MfccFeatures> compute_mfcc(std::span<const std::int16_t> samples, int sample_rate,
                                        std::string_view name, const MfccOptions& options) {
  if (sample_rate < kMinRate || sample_rate > kMaxRate)
    return error(name, "sample rate " + std::to_string(sample_rate) +
                           " Hz: MFCCs need 16000 to 192000 Hz (the mel bands reach 6.9 kHz)");
  if (!(options.window_s > 0) || !(options.hop_s > 0) || options.hop_s > options.window_s)
    return error(name, "MFCC frames need 0 < hop <= window");
  if (!(options.floor_db > 0)) return error(name, "the MFCC floor must be above 0 dB");
  if (options.filters < 2 || options.coefficients < 2 || options.coefficients > options.filters)
    return error(name, "MFCC needs 2 <= coefficients <= filters");
  if (samples.empty()) return error(name, "the sound is empty (no samples)");
  const auto window = std::size_t(std::lround(options.window_s * sample_rate));
  const auto hop = std::size_t(std::lround(options.hop_s * sample_rate));
  // The first frames would see the zeros aubio_pvoc's buffer starts with; they are computed
  // (to fill the buffer) but not kept, so every frame kept lies wholly inside the sound.
  const std::size_t warmup = (window + hop - 1) / hop - 1;
  const std::size_t first_end = (warmup + 1) * hop;
  if (samples.size() < first_end)
    return error(name, "the sound is " + std::to_string(samples.size()) +
                           " samples, shorter than one MFCC frame (" + std::to_string(first_end) +
                           " samples)");

  // aubio is built with FFTW here (libfftw3-single3), so the 400-sample frame of 25 ms at
  // 16 kHz needs no padding to a power of two.
  AubioPtr<aubio_pvoc_t> pvoc(new_aubio_pvoc(uint_t(window), uint_t(hop)));
  AubioPtr<aubio_mfcc_t> mfcc(
      new_aubio_mfcc(uint_t(window), options.filters, options.coefficients, uint_t(sample_rate)));
  AubioPtr<fvec_t> in(new_fvec(uint_t(hop)));
  AubioPtr<cvec_t> spectrum(new_cvec(uint_t(window)));
  AubioPtr<fvec_t> out(new_fvec(options.coefficients));
  if (!pvoc || !mfcc || !in || !spectrum || !out)
    return error(name, "aubio refused the MFCC settings (window " + std::to_string(window) +
                           ", hop " + std::to_string(hop) + " samples)");

  MfccFeatures f;
  f.sample_rate = sample_rate;
  f.window = window;
  f.hop = hop;
  f.coefficients = options.coefficients;
  f.samples = samples.size();
  f.first_end = first_end;
  const std::size_t hops = samples.size() / hop;
  f.values.reserve((hops - warmup) * f.coefficients);
  // aubio_pvoc's magnitude of a full-scale sine is window / 4.
  int peak = 1;
  for (std::int16_t x : samples) peak = std::max(peak, std::abs(int(x)));
  const auto floor =
      smpl_t(double(peak) / 32768 * double(window) / 4 * std::pow(10.0, -options.floor_db / 20));
  for (std::size_t h = 0; h < hops; ++h) {
    for (std::size_t i = 0; i < hop; ++i) in->data[i] = smpl_t(samples[h * hop + i]) / 32768;
    aubio_pvoc_do(pvoc.get(), in.get(), spectrum.get());
    if (h < warmup) continue;
    for (uint_t i = 0; i < spectrum->length; ++i)
      spectrum->norm[i] = std::max(spectrum->norm[i], floor);
    aubio_mfcc_do(mfcc.get(), spectrum.get(), out.get());
    f.values.insert(f.values.end(), out->data, out->data + f.coefficients);
  }
  return f;
}

}  // namespace talkface::platform::align
