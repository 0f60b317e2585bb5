// talkface: one binary, git-style subcommands.
#include <cstdio>
#include <cstring>
int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0) {
    std::puts("usage: talkface <command> [options]");
    return argc < 2 ? 2 : 0;
  }
  return 2;
}
