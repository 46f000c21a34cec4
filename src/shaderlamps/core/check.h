// Always-on contract checks (Filament's Panic, glog's CHECK): a violated precondition or
// invariant is a programmer error, so it throws CheckError with the expression, the values
// and file:line, in every build type. Bad *input* uses InputError (error.h) instead.
#pragma once

#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <fmt/ostream.h>

namespace shaderlamps {

// Thrown when an SL_CHECK fails. what() reads "file:line: check failed: expr (values)".
class CheckError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace internal {
[[noreturn]] void ThrowCheckError(const char* file, int line, const char* expression,
                                  const std::string& detail);

template <typename A, typename B>
std::string FormatOperands(const A& a, const B& b) {
  if constexpr (fmt::is_formattable<A>::value && fmt::is_formattable<B>::value) {
    return fmt::format("{} vs {}", a, b);
  } else {
    return std::string();
  }
}
}  // namespace internal
}  // namespace shaderlamps

#define SL_CHECK(condition)                                                          \
  do {                                                                               \
    if (!(condition)) {                                                              \
      ::shaderlamps::internal::ThrowCheckError(__FILE__, __LINE__, #condition, ""); \
    }                                                                                \
  } while (false)

// SL_CHECK_MSG(cond, "fmt {}", args...) adds a formatted explanation.
#define SL_CHECK_MSG(condition, ...)                                                   \
  do {                                                                                 \
    if (!(condition)) {                                                                \
      ::shaderlamps::internal::ThrowCheckError(__FILE__, __LINE__, #condition,         \
                                               ::fmt::format(__VA_ARGS__));            \
    }                                                                                  \
  } while (false)

#define SL_CHECK_OP_IMPL(a, b, op)                                                          \
  do {                                                                                      \
    const auto& sl_check_a = (a);                                                           \
    const auto& sl_check_b = (b);                                                           \
    if (!(sl_check_a op sl_check_b)) {                                                      \
      ::shaderlamps::internal::ThrowCheckError(                                             \
          __FILE__, __LINE__, #a " " #op " " #b,                                            \
          ::shaderlamps::internal::FormatOperands(sl_check_a, sl_check_b));                 \
    }                                                                                       \
  } while (false)

#define SL_CHECK_EQ(a, b) SL_CHECK_OP_IMPL(a, b, ==)
#define SL_CHECK_NE(a, b) SL_CHECK_OP_IMPL(a, b, !=)
#define SL_CHECK_LT(a, b) SL_CHECK_OP_IMPL(a, b, <)
#define SL_CHECK_LE(a, b) SL_CHECK_OP_IMPL(a, b, <=)
#define SL_CHECK_GT(a, b) SL_CHECK_OP_IMPL(a, b, >)
#define SL_CHECK_GE(a, b) SL_CHECK_OP_IMPL(a, b, >=)
