#pragma once
// The Vulkan tests' fixture: a Context with validation on, and any validation message fails the
// test. Header-only because tests/CMakeLists.txt builds exactly tests/vulkan/*_test.cpp.
//
// A missing device or a missing VK_LAYER_KHRONOS_validation is a failure, never a skip: CI runs
// on lavapipe, so "no device" means the environment is broken and every GPU test would be void.
#include <gtest/gtest.h>

#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "host/vk/context.h"
#include "host/vk/validation_log.h"

namespace facemote::vk::test {

// Every recorded message, one per line, for a failure message.
inline std::string joinMessages(const std::vector<std::string>& messages) {
  std::string text;
  for (const std::string& m : messages) {
    text += "\n  " + m;
  }
  return text;
}

// Fails the current test (ADD_FAILURE) if `log` recorded anything; `when` names the moment.
inline void expectNoValidationMessages(const ValidationLog& log, const char* when) {
  const std::vector<std::string> messages = log.messages();
  if (!messages.empty()) {
    ADD_FAILURE() << messages.size() << " validation message(s) " << when << ":"
                  << joinMessages(messages);
  }
}

// Makes a validated Context, with `faults` injected, or fails the test with the reason (no
// device: every device's rejection; no layer: the layer's name). Returns null after a failure.
inline std::unique_ptr<Context> makeValidatedContext(ContextOptions options = {},
                                                     const FaultInjection& faults = {}) {
  options.validation = true;
  // FACEMOTE_TEST_DEVICE=N runs the tests on device N (scripts/gpu_check.sh --device N).
  const char* device = std::getenv("FACEMOTE_TEST_DEVICE");
  if (device && *device != '\0' && !options.deviceIndex) {
    std::uint32_t index = 0;
    const std::string_view text(device);
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), index);
    if (ec != std::errc() || end != text.data() + text.size()) {
      ADD_FAILURE() << "FACEMOTE_TEST_DEVICE='" << text << "' is not a device index";
      return nullptr;
    }
    options.deviceIndex = index;
  }
  try {
    auto context = std::make_unique<Context>(options, faults);
    if (context->validationLog() == nullptr) {
      ADD_FAILURE() << "the Context was made without its validation log";
      return nullptr;
    }
    return context;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "cannot make a validated Vulkan context: " << e.what();
    return nullptr;
  }
}

// Base fixture: context() is a validated Context on the automatically selected device. TearDown
// destroys it and then checks the log, so messages from vkDestroyDevice (leaked objects) and
// vkDestroyInstance fail the test too. Objects a test makes must be destroyed by then: declare
// them as locals in the test body.
class VkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    context_ = makeValidatedContext(options());
    ASSERT_NE(context_, nullptr);
    log_ = context_->validationLog();
  }

  void TearDown() override {
    context_.reset();
    if (log_) {
      expectNoValidationMessages(*log_, "during the test");
    }
  }

  // Overridden by fixtures that need device features.
  virtual ContextOptions options() const { return {}; }

  Context& context() { return *context_; }

 private:
  std::unique_ptr<Context> context_;
  std::shared_ptr<ValidationLog> log_;
};

}  // namespace facemote::vk::test
