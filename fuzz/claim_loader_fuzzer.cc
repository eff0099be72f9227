// libFuzzer target: the claim loader must turn any JSON document into either a
// Claim or one InputError, never a crash, a hang or another exception.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string_view>

#include "src/claims/claim.h"
#include "src/common/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const nlohmann::json document = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (document.is_discarded()) return 0;
  try {
    proofline::claims::claim_from_document(document, "fuzz.json", "/fuzz");
  } catch (const proofline::InputError&) {
  }
  return 0;
}
