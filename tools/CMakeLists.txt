# Build-time tools: they run on the build machine and turn Debian's data into talkface's own
# compact forms (lexicon, letter-to-sound model, default face). Not installed.
