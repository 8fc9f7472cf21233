// libFuzzer target: the QP exchange-format reader accepts or rejects any bytes with a typed
// error (tubempc::Error); an accepted QP must survive the round trip unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/qp_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const tubempc::QpProblem qp = tubempc::qp_from_json(text);
    const tubempc::QpProblem back = tubempc::qp_from_json(tubempc::qp_to_json(qp));
    if (!(back.H == qp.H && back.f == qp.f && back.E == qp.E && back.e == qp.e && back.A == qp.A && back.l == qp.l &&
          back.u == qp.u)) {
      std::fprintf(stderr, "FAIL: the round trip changed the QP\n");
      std::abort();
    }
  } catch (const tubempc::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL(untyped exception): %s\n", e.what());
    std::abort();
  }
  return 0;
}
