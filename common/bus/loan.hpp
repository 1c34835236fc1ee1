#pragma once
// Loan: the samples a loaned dds_take lent us, returned to the reader when
// the Loan goes out of scope — on every path, exceptions included
// (CYCLONEDDS.md: keep no pointer into a loan after it is returned).

#include <dds/dds.h>

#include <atomic>
#include <cstdint>

namespace farsight::bus {

// Loans taken and not yet returned, process-wide. Zero whenever no handler
// is running; tests use it to prove loans are returned.
std::int64_t outstandingLoans();

namespace detail {
std::atomic<std::int64_t>& loanCounter();
}

class Loan {
 public:
  Loan(dds_entity_t reader, void** samples, std::int32_t count) : reader_(reader), samples_(samples), count_(count) {
    if (count_ > 0) detail::loanCounter().fetch_add(1, std::memory_order_relaxed);
  }
  ~Loan() {
    if (count_ > 0) {
      dds_return_loan(reader_, samples_, count_);
      detail::loanCounter().fetch_sub(1, std::memory_order_relaxed);
    }
  }
  Loan(const Loan&) = delete;
  Loan& operator=(const Loan&) = delete;

 private:
  dds_entity_t reader_;
  void** samples_;
  std::int32_t count_;
};

}  // namespace farsight::bus
