// libFuzzer target: the scenario and footstep-plan parsers must accept or reject any bytes with
// a typed error (tubempc::Error); anything else (another exception, a crash, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tubempc/common/errors.hpp"
#include "tubempc/fit/gait_log.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/io/plan.hpp"
#include "tubempc/io/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const tubempc::Scenario s = tubempc::parse_scenario(text);
    (void)s;
  } catch (const tubempc::Error&) {
    // a typed rejection: fine
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL(untyped exception, scenario): %s\n", e.what());
    std::abort();
  }
  try {
    // The gait scenario parser (plan files are not read: a relative plan.file resolves in a
    // folder that does not exist).
    const tubempc::GaitScenario g = tubempc::parse_gait_scenario(text, "/nonexistent-fuzz-dir");
    (void)g;
  } catch (const tubempc::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL(untyped exception, gait scenario): %s\n", e.what());
    std::abort();
  }
  try {
    const tubempc::GaitLog l = tubempc::parse_gait_log(text);  // the log reader of `tubempc fit`
    (void)l;
  } catch (const tubempc::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL(untyped exception, gait log): %s\n", e.what());
    std::abort();
  }
  try {
    const tubempc::PlanePlan p = tubempc::parse_plan(text);
    (void)p;
  } catch (const tubempc::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL(untyped exception): %s\n", e.what());  // a finding
    std::abort();
  }
  return 0;
}
