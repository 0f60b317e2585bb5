// Flite's US English phone set onto the 39 phonemes or rest: none falls through, iterated over
// the phone set the library itself holds, not a copy of it.
#include "speech/flite_phones.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace sp = talkface::platform::speech;
using talkface::core::Phoneme;

TEST(FlitePhones, EveryPhoneOfFlitesSetMaps) {
  const auto set = sp::flite_phone_set();
  ASSERT_GE(set.size(), 48u);  // 39 + ax axr dx el em en hv nx + pau (h#, brth where present)
  for (const std::string& name : set) EXPECT_TRUE(sp::map_flite_phone(name)) << name;
}

TEST(FlitePhones, TheSetHasTheExtrasTheIssueNames) {
  const auto set = sp::flite_phone_set();
  for (const char* name : {"ax", "dx", "el", "em", "en", "nx", "hv", "pau"})
    EXPECT_NE(std::find(set.begin(), set.end(), name), set.end()) << name;
}

TEST(FlitePhones, ExtrasAndSilences) {
  struct Case {
    const char* name;
    bool rest;
    Phoneme phoneme;
  };
  for (const Case& c : {Case{"ax", false, Phoneme::AH}, Case{"axr", false, Phoneme::ER},
                        Case{"dx", false, Phoneme::D}, Case{"el", false, Phoneme::L},
                        Case{"em", false, Phoneme::M}, Case{"en", false, Phoneme::N},
                        Case{"nx", false, Phoneme::N}, Case{"hv", false, Phoneme::HH},
                        Case{"pau", true, Phoneme::AA}, Case{"h#", true, Phoneme::AA},
                        Case{"brth", true, Phoneme::AA}, Case{"p", false, Phoneme::P},
                        Case{"zh", false, Phoneme::ZH}, Case{"aa", false, Phoneme::AA}}) {
    const auto m = sp::map_flite_phone(c.name);
    ASSERT_TRUE(m) << c.name;
    EXPECT_EQ(m->rest, c.rest) << c.name;
    if (!c.rest) {
      EXPECT_EQ(m->phoneme, c.phoneme) << c.name;
    }
  }
}

TEST(FlitePhones, NamesOutsideTheSetDoNotMap) {
  for (const char* name : {"", "AA", "ah0", "x", "pauu", "q", "sil", "a h"})
    EXPECT_FALSE(sp::map_flite_phone(name)) << name;
}

TEST(FlitePhones, EveryPhonemeRoundTrips) {
  for (int i = 0; i < talkface::core::kPhonemeCount; ++i) {
    const auto p = static_cast<Phoneme>(i);
    const auto m = sp::map_flite_phone(sp::flite_phone(p));
    ASSERT_TRUE(m) << sp::flite_phone(p);
    EXPECT_FALSE(m->rest);
    EXPECT_EQ(m->phoneme, p);
  }
}

TEST(FlitePhones, PronunciationCarriesStressOnVowels) {
  using P = Phoneme;
  EXPECT_EQ(sp::flite_pronunciation({P::HH, P::AH, P::L, P::OW}, 3), "hh ah0 l ow1");
  EXPECT_EQ(sp::flite_pronunciation({P::B, P::IY, P::S, P::IY}, -2), "b iy1 s iy1");
  EXPECT_EQ(sp::flite_pronunciation({P::DH, P::AH}, -1), "dh ah0");
}
