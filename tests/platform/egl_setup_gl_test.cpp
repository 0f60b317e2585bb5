// egl_setup: the EGL steps HeadlessContext and the KMS display share. Error names over a table
// (an unknown code keeps its number), extension lists as whole words, each step's failure worded
// "STEP failed (EGL_…)" with the error EGL really set, and the steps in order on Mesa's
// surfaceless platform (llvmpipe in CI), including a config request nothing can meet.

#include <gtest/gtest.h>

#include <ostream>
#include <string>

#include "gl/egl_setup.hpp"  // EGL/egl.h first: eglext.h needs its types

#include <EGL/eglext.h>

namespace {

namespace gl = talkface::platform::gl;

struct NameCase {
  EGLint code;
  const char* name;
};

void PrintTo(const NameCase& c, std::ostream* os) { *os << c.name; }

class EglErrorName : public ::testing::TestWithParam<NameCase> {};

TEST_P(EglErrorName, NamesTheCode) { EXPECT_EQ(gl::egl_error_name(GetParam().code), GetParam().name); }

INSTANTIATE_TEST_SUITE_P(Codes, EglErrorName,
                         ::testing::Values(NameCase{EGL_SUCCESS, "EGL_SUCCESS"},
                                           NameCase{EGL_NOT_INITIALIZED, "EGL_NOT_INITIALIZED"},
                                           NameCase{EGL_BAD_ALLOC, "EGL_BAD_ALLOC"},
                                           NameCase{EGL_BAD_DISPLAY, "EGL_BAD_DISPLAY"},
                                           NameCase{EGL_BAD_MATCH, "EGL_BAD_MATCH"},
                                           NameCase{EGL_BAD_PARAMETER, "EGL_BAD_PARAMETER"},
                                           NameCase{EGL_CONTEXT_LOST, "EGL_CONTEXT_LOST"},
                                           NameCase{EGL_BAD_DEVICE_EXT, "EGL_BAD_DEVICE_EXT"},
                                           NameCase{0x3abc, "EGL error 0x3abc"}));

struct ExtensionCase {
  const char* list;
  const char* name;
  bool found;
};

void PrintTo(const ExtensionCase& c, std::ostream* os) {
  *os << "'" << (c.list ? c.list : "(null)") << "' / '" << c.name << "'";
}

class HasExtension : public ::testing::TestWithParam<ExtensionCase> {};

TEST_P(HasExtension, MatchesWholeWordsOnly) {
  EXPECT_EQ(gl::has_extension(GetParam().list, GetParam().name), GetParam().found);
}

INSTANTIATE_TEST_SUITE_P(
    Lists, HasExtension,
    ::testing::Values(ExtensionCase{"EGL_A EGL_B EGL_C", "EGL_A", true},
                      ExtensionCase{"EGL_A EGL_B EGL_C", "EGL_B", true},
                      ExtensionCase{"EGL_A EGL_B EGL_C", "EGL_C", true},
                      ExtensionCase{"EGL_A EGL_B ", "EGL_B", true},  // GL strings end in a space
                      ExtensionCase{"EGL_AB EGL_B_x", "EGL_B", false},
                      ExtensionCase{"EGL_KHR_platform_gbm", "EGL_KHR_platform", false},
                      ExtensionCase{"XEGL_A", "EGL_A", false},
                      ExtensionCase{"", "EGL_A", false},
                      ExtensionCase{nullptr, "EGL_A", false},
                      ExtensionCase{"EGL_A", "", false}));

// Each step called where it must fail: the message names the step and the error EGL set.
TEST(EglSetupFailure, InitializeNamesTheDisplayAndTheError) {
  auto r = gl::egl_initialize(EGL_NO_DISPLAY, "no display");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "eglInitialize(no display) failed (EGL_BAD_DISPLAY)");
  EXPECT_EQ(eglGetError(), EGL_SUCCESS) << "the error was read, so EGL's is cleared";
}

TEST(EglSetupFailure, ChooseConfigOnNoDisplay) {
  auto r = gl::egl_choose_config(EGL_NO_DISPLAY, gl::EglConfigRequest{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "eglChooseConfig failed (EGL_BAD_DISPLAY)");
}

TEST(EglSetupFailure, CreateContextOnNoDisplay) {
  auto r = gl::egl_create_gles2_context(EGL_NO_DISPLAY, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "eglCreateContext(GLES2) failed (EGL_BAD_DISPLAY)");
}

TEST(EglSetupFailure, PlatformDisplayOfAnUnknownPlatform) {
  // 0x3fff is no platform EGL knows: EGL_EXT_platform_base says EGL_BAD_PARAMETER.
  auto r = gl::egl_platform_display(0x3fff, nullptr, "no such platform");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "eglGetPlatformDisplayEXT(no such platform) failed (EGL_BAD_PARAMETER)");
}

TEST(EglSetupFailure, FailureReadsTheCurrentError) {
  EXPECT_EQ(eglInitialize(EGL_NO_DISPLAY, nullptr, nullptr), EGLBoolean(EGL_FALSE));
  EXPECT_EQ(gl::egl_failure("step"), "step failed (EGL_BAD_DISPLAY)");
  EXPECT_EQ(gl::egl_failure("step"), "step failed (EGL_SUCCESS)") << "read once, then cleared";
}

// The steps in order on the surfaceless platform, as HeadlessContext takes them.
class EglSetupSurfaceless : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!gl::has_extension(gl::egl_client_extensions(), "EGL_MESA_platform_surfaceless"))
      GTEST_FAIL() << "this EGL lacks EGL_MESA_platform_surfaceless (CI has Mesa)";
    auto d = gl::egl_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, "surfaceless");
    ASSERT_TRUE(d.ok()) << d.error().message;
    display_ = d.value();
    auto v = gl::egl_initialize(display_, "surfaceless");
    ASSERT_TRUE(v.ok()) << v.error().message;
    version_ = v.value();
  }
  void TearDown() override {
    if (display_ != EGL_NO_DISPLAY) eglTerminate(display_);
  }
  EGLDisplay display_ = EGL_NO_DISPLAY;
  gl::EglVersion version_;
};

TEST_F(EglSetupSurfaceless, ConfigContextAndSummary) {
  EXPECT_TRUE(version_.major > 1 || (version_.major == 1 && version_.minor >= 4));
  auto config = gl::egl_choose_config(display_, gl::EglConfigRequest{});
  ASSERT_TRUE(config.ok()) << config.error().message;
  EGLint renderable = 0;
  ASSERT_TRUE(eglGetConfigAttrib(display_, config.value(), EGL_RENDERABLE_TYPE, &renderable));
  EXPECT_NE(renderable & EGL_OPENGL_ES2_BIT, 0);
  auto context = gl::egl_create_gles2_context(display_, config.value());
  ASSERT_TRUE(context.ok()) << context.error().message;
  ASSERT_TRUE(eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context.value()));
  const std::string summary = gl::egl_gl_summary(display_, version_);
  EXPECT_EQ(summary.rfind("EGL " + std::to_string(version_.major) + "." + std::to_string(version_.minor) + " (", 0),
            0u)
      << summary;
  EXPECT_NE(summary.find("), GL_RENDERER "), std::string::npos) << summary;
  EXPECT_NE(summary.find("OpenGL ES"), std::string::npos) << summary;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  EXPECT_TRUE(eglDestroyContext(display_, context.value()));
}

TEST_F(EglSetupSurfaceless, UnmetConfigRequestSaysWhatWasAsked) {
  gl::EglConfigRequest want;
  want.surface_type = EGL_WINDOW_BIT;  // the surfaceless platform has no windows
  want.alpha_bits = 8;
  want.native_visual = 0x34325258;  // XR24
  auto r = gl::egl_choose_config(display_, want);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message,
            "no EGL config for GLES2 on a window surface, 8-bit RGB and 8-bit alpha with native visual 0x34325258");
}

}  // namespace
