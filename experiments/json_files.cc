#include "experiments/json_files.h"

#include "experiments/result_files.h"

namespace coverwalk {

std::string JsonText(const nlohmann::ordered_json& value) {
  return value.dump(2, ' ', /*ensure_ascii=*/false,
                    nlohmann::ordered_json::error_handler_t::replace) +
         "\n";
}

void WriteJsonAtomically(const std::string& path,
                         const nlohmann::ordered_json& value) {
  WriteFileAtomically(path, JsonText(value));
}

}  // namespace coverwalk
