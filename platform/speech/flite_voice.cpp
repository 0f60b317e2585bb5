#include "speech/flite_voice.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <flite.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <map>
#include <mutex>
#include <unordered_map>

// Flite's voice and language entry points; Debian's flite1-dev installs the libraries but not
// the headers that declare them (lang/*/…h).
extern "C" {
void usenglish_init(cst_voice* v);
cst_lexicon* cmulex_init(void);
}

namespace talkface::platform::speech {
namespace {

using RegisterFn = cst_voice* (*)(const char*);

// The built-in voices are opened when first asked for, not linked: each voice library's tables
// are relocated when it is loaded, about 1.5 MB of memory a voice, so linking all four made every
// start of talkface 5.6 MB bigger (measured: `talkface --version` 12.9 MB against 7.3 MB before
// Flite), even one that says nothing or uses one voice. They come with libflite1, as libflite
// does, so the package's dependency on it covers them.
struct Builtin {
  const char* name;
  const char* library;  // its soname
  const char* entry;    // its register function
};
constexpr Builtin kBuiltins[] = {{"slt", "libflite_cmu_us_slt.so.1", "register_cmu_us_slt"},
                                 {"awb", "libflite_cmu_us_awb.so.1", "register_cmu_us_awb"},
                                 {"rms", "libflite_cmu_us_rms.so.1", "register_cmu_us_rms"},
                                 {"kal16", "libflite_cmu_us_kal16.so.1", "register_cmu_us_kal16"}};

// The library is never closed: Flite's registry keeps pointers into it for the process's life.
core::Result<cst_voice*> register_builtin(const Builtin& b) {
  void* lib = ::dlopen(b.library, RTLD_NOW | RTLD_LOCAL);
  if (lib == nullptr)
    return core::Error{std::string("voice ") + b.name + ": cannot load " + b.library + ": " +
                       ::dlerror() + " (Debian package libflite1)"};
  auto reg = reinterpret_cast<RegisterFn>(::dlsym(lib, b.entry));
  if (reg == nullptr)
    return core::Error{std::string("voice ") + b.name + ": " + b.library + " has no " + b.entry};
  cst_voice* v = reg(nullptr);
  if (v == nullptr)
    return core::Error{std::string("voice ") + b.name + ": Flite did not register it"};
  return v;
}

// Flite's globals (its language table, the voices it registered) are set up once per process
// and live until it ends; FliteVoice objects only point at them.
std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}

void init_flite_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    flite_init();
    // .flitevox files name their language; US English voices say "eng" or "usenglish".
    flite_add_lang("eng", usenglish_init, cmulex_init);
    flite_add_lang("usenglish", usenglish_init, cmulex_init);
  });
}

cst_lexicon* voice_lexicon(cst_voice* v) {
  const cst_val* lex = feat_val(v->features, "lexicon");
  return lex ? val_lexicon(lex) : nullptr;
}

// Each token is one word, as talkface's normaliser already made the words.
cst_val* token_is_one_word(cst_item* token) {
  return cons_val(string_val(item_feat_string(token, "name")), nullptr);
}

// The Segment relation as it stands: after Flite's duration model has set every "end", which
// happens before any sample is made.
FliteSpeech timing_of(const cst_utterance* u, std::size_t word_count) {
  FliteSpeech s;
  std::unordered_map<const cst_item_contents*, int> word_of_segment;
  int w = 0;
  for (const cst_item* word = relation_head(utt_relation(u, "Word")); word;
       word = item_next(word), ++w) {
    const cst_item* ss = item_as(word, "SylStructure");
    for (const cst_item* syl = ss ? item_daughter(ss) : nullptr; syl; syl = item_next(syl))
      for (const cst_item* seg = item_daughter(syl); seg; seg = item_next(seg))
        word_of_segment[seg->contents] = w;
  }
  s.word_ends.assign(word_count, 0.0);
  for (const cst_item* seg = relation_head(utt_relation(u, "Segment")); seg; seg = item_next(seg)) {
    FliteSegment fs;
    fs.phone = item_feat_string(seg, "name");
    fs.end = item_feat_float(seg, "end");
    const auto it = word_of_segment.find(seg->contents);
    if (it != word_of_segment.end() && std::size_t(it->second) < word_count) {
      fs.word = it->second;
      s.word_ends[std::size_t(fs.word)] = fs.end;
    }
    s.segments.push_back(std::move(fs));
  }
  return s;
}

// State of one synthesis, reached from Flite's streaming callback through its userdata.
struct Streaming {
  const FliteListener* listener = nullptr;
  std::size_t word_count = 0;
  bool timing_sent = false;
  std::vector<std::int16_t> samples;
  int sample_rate = 0;
};

int stream_chunk(const cst_wave* w, int start, int size, int last, cst_audio_streaming_info* asi) {
  auto* st = static_cast<Streaming*>(asi->userdata);
  if (!st->timing_sent) {
    st->timing_sent = true;
    if (st->listener->on_timing) st->listener->on_timing(timing_of(asi->utt, st->word_count));
  }
  st->sample_rate = w->sample_rate;
  const std::int16_t* from = w->samples + start;
  st->samples.insert(st->samples.end(), from, from + size);
  if (st->listener->on_samples)
    st->listener->on_samples(std::span<const std::int16_t>(from, std::size_t(size)), w->sample_rate,
                             last != 0);
  return CST_AUDIO_STREAM_CONT;
}

// flite_voice_load says only "null" for every failure: a file that is missing, unreadable, a
// directory or no voice at all. The file's own errno and Flite's header (cst_cg_map.c reads
// "CMU_FLITE_CG_VOXDATA-v2.0" and its NUL first) give the reason, before Flite opens it.
constexpr char kVoxHeader[] = "CMU_FLITE_CG_VOXDATA-v2.0";

core::Status check_voice_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return core::Error{"voice " + path + ": cannot read it: " + std::strerror(errno)};
  char head[sizeof kVoxHeader] = {};
  std::size_t got = 0;
  int err = 0;
  while (got < sizeof head) {
    const ssize_t n = ::read(fd, head + got, sizeof head - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) err = errno;
    if (n <= 0) break;
    got += std::size_t(n);
  }
  ::close(fd);
  if (err != 0) return core::Error{"voice " + path + ": cannot read it: " + std::strerror(err)};
  if (got < sizeof head || std::memcmp(head, kVoxHeader, sizeof head) != 0)
    return core::Error{"voice " + path + ": not a Flite voice file that loads (.flitevox): it " +
                       "does not begin with Flite's header " + kVoxHeader};
  return {};
}

struct UttDeleter {
  void operator()(cst_utterance* u) const { delete_utterance(u); }
};

}  // namespace

struct FliteVoice::Impl {
  std::string name;
  cst_voice* voice = nullptr;  // owned by Flite's registry for the process's life
};

const std::vector<std::string>& FliteVoice::builtin_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Builtin& b : kBuiltins) n.emplace_back(b.name);
    return n;
  }();
  return names;
}

bool FliteVoice::is_voice_file(std::string_view voice) {
  return voice.find('/') != std::string_view::npos ||
         (voice.size() > 9 && voice.substr(voice.size() - 9) == ".flitevox");
}

core::Status FliteVoice::check_name(std::string_view voice) {
  if (is_voice_file(voice)) return {};
  for (const Builtin& b : kBuiltins)
    if (voice == b.name) return {};
  std::string list;
  for (const Builtin& b : kBuiltins) list += std::string(list.empty() ? "" : ", ") + b.name;
  return core::Error{"unknown voice '" + std::string(voice) + "' (built-in voices: " + list +
                     "; or a path to a .flitevox file)"};
}

core::Result<FliteVoice> FliteVoice::load(const std::string& voice) {
  if (auto ok = check_name(voice); !ok) return ok.error();
  init_flite_once();
  std::lock_guard lock(registry_mutex());
  // One cst_voice per name for the process: Flite's built-in voices are static data, and a
  // .flitevox is mapped once however often it is asked for.
  static std::map<std::string, cst_voice*> loaded;
  auto impl = std::make_unique<Impl>();
  impl->name = voice;
  if (const auto it = loaded.find(voice); it != loaded.end()) {
    impl->voice = it->second;
    return FliteVoice(std::move(impl));
  }
  if (is_voice_file(voice)) {
    if (auto ok = check_voice_file(voice); !ok) return ok.error();
    // flite_voice_load prints its own complaint on stderr and returns null.
    impl->voice = flite_voice_load(voice.c_str());
    if (impl->voice == nullptr)
      return core::Error{"voice " + voice + ": not a Flite voice file that loads (.flitevox)"};
  } else {
    for (const Builtin& b : kBuiltins) {
      if (voice != b.name) continue;
      auto v = register_builtin(b);
      if (!v) return v.error();
      impl->voice = v.value();
    }
  }
  if (voice_lexicon(impl->voice) == nullptr)
    return core::Error{"voice " + voice + ": it has no lexicon (not a US English voice?)"};
  loaded[voice] = impl->voice;
  return FliteVoice(std::move(impl));
}

FliteVoice::FliteVoice(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FliteVoice::FliteVoice(FliteVoice&&) noexcept = default;
FliteVoice& FliteVoice::operator=(FliteVoice&&) noexcept = default;
FliteVoice::~FliteVoice() = default;

const std::string& FliteVoice::name() const { return impl_->name; }

bool FliteVoice::in_lexicon(std::string_view word) const {
  const std::string w(word);
  return in_lex(voice_lexicon(impl_->voice), w.c_str(), nullptr, nullptr) != 0;
}

std::string FliteVoice::lexicon_phones(std::string_view word) const {
  const std::string w(word);
  cst_val* phones = lex_lookup(voice_lexicon(impl_->voice), w.c_str(), nullptr, nullptr);
  std::string out;
  for (const cst_val* p = phones; p; p = val_cdr(p)) {
    if (!out.empty()) out += ' ';
    out += val_string(val_car(p));
  }
  delete_val(phones);
  return out;
}

FliteSpeech FliteVoice::synthesize(const std::vector<FliteWord>& words, double duration_stretch,
                                   const FliteListener& listener) const {
  if (words.empty()) return {};
  std::unique_ptr<cst_utterance, UttDeleter> u(new_utterance());
  utt_init(u.get(), impl_->voice);
  feat_set_float(u->features, "duration_stretch", float(duration_stretch));
  feat_set(u->features, "tokentowords_func", itemfunc_val(&token_is_one_word));
  cst_relation* tokens = utt_relation_create(u.get(), "Token");
  for (const FliteWord& w : words) {
    cst_item* t = relation_append(tokens, nullptr);
    item_set_string(t, "name", w.text.c_str());
    item_set_string(t, "whitespace", " ");
    item_set_string(t, "prepunctuation", "");
    item_set_string(t, "punc", w.punc.c_str());
    item_set_string(t, "phones", w.phones.c_str());
  }
  Streaming st;
  st.listener = &listener;
  st.word_count = words.size();
  cst_audio_streaming_info* asi = new_audio_streaming_info();
  asi->asc = &stream_chunk;
  asi->userdata = &st;
  // The utterance's features own the info from here and delete it with the utterance.
  feat_set(u->features, "streaming_info", audio_streaming_info_val(asi));
  utt_synth_tokens(u.get());

  FliteSpeech out = timing_of(u.get(), words.size());
  if (st.timing_sent) {
    out.audio.sample_rate = st.sample_rate;
    out.audio.samples = std::move(st.samples);
    return out;
  }
  // The voice does not stream: the whole chunk is one piece.
  if (const cst_wave* w = utt_wave(u.get())) {
    out.audio.sample_rate = w->sample_rate;
    out.audio.samples.assign(w->samples, w->samples + w->num_samples);
  }
  if (listener.on_timing) {
    FliteSpeech timing = out;
    timing.audio = {};
    listener.on_timing(timing);
  }
  if (listener.on_samples) listener.on_samples(out.audio.samples, out.audio.sample_rate, true);
  return out;
}

}  // namespace talkface::platform::speech
