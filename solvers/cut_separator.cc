#include "solvers/cut_separator.h"

#include <chrono>
#include <utility>

#include "core/check.h"

namespace coverwalk {

CutSeparator::CutSeparator(std::string name, CutScope scope)
    : name_(std::move(name)), scope_(scope) {}

CutSeparator::~CutSeparator() = default;

int32_t CutSeparator::Separate(const SeparationContext& context,
                               std::vector<LpRow>* cuts) {
  CW_CHECK(context.lp != nullptr && context.lp_result != nullptr &&
               context.backend != nullptr && cuts != nullptr,
           "CutSeparator::Separate: incomplete context");
  const auto start = std::chrono::steady_clock::now();
  const size_t before = cuts->size();
  DoSeparate(context, cuts);
  const int32_t added = static_cast<int32_t>(cuts->size() - before);
  ++stats_.calls;
  stats_.cuts += added;
  stats_.seconds += std::chrono::duration<double>(
                        std::chrono::steady_clock::now() - start)
                        .count();
  return added;
}

}  // namespace coverwalk
