// talkface-lexicon-compile CMUDICT OUT: converts Debian's CMUdict text into talkface's compact
// lexicon (core/text/include/talkface/core/text/lexicon.hpp describes the layout). Runs at build time.
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "talkface/core/text/cmudict_reader.hpp"
#include "talkface/core/text/lexicon.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: talkface-lexicon-compile CMUDICT.dict OUT.bin\n");
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "talkface-lexicon-compile: %s: cannot open (is pocketsphinx-en-us installed?)\n", argv[1]);
    return 1;
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto dict = talkface::core::read_cmudict(text, argv[1]);
  if (!dict) {
    std::fprintf(stderr, "talkface-lexicon-compile: %s\n", dict.error().message.c_str());
    return 1;
  }
  const auto bytes = talkface::core::Lexicon::compile(dict.value().entries);
  const std::string tmp = std::string(argv[2]) + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!out) {
      std::fprintf(stderr, "talkface-lexicon-compile: %s: write failed\n", tmp.c_str());
      return 1;
    }
  }
  // Rename into place so that an interrupted build never leaves a half-written lexicon.
  if (std::rename(tmp.c_str(), argv[2]) != 0) {
    std::fprintf(stderr, "talkface-lexicon-compile: %s: rename failed\n", argv[2]);
    return 1;
  }
  std::printf("talkface-lexicon-compile: %zu lines, %zu words, %zu bytes -> %s\n", dict.value().lines,
              dict.value().entries.size(), bytes.size(), argv[2]);
  return 0;
}
