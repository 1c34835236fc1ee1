#include "common/bus/loan.hpp"

namespace farsight::bus {

namespace detail {
std::atomic<std::int64_t>& loanCounter() {
  static std::atomic<std::int64_t> counter{0};
  return counter;
}
}  // namespace detail

std::int64_t outstandingLoans() { return detail::loanCounter().load(); }

}  // namespace farsight::bus
