#pragma once
/** @file
 * Returned errors for bad input (docs/ARCHITECTURE.md, convention 7): a missing file, bad data or a shader that
 * does not compile comes back as a Result holding a one-line message that names the thing and what
 * was expected. Programmer mistakes are asserts, not Results.
 */
#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace atmo {

/** @brief A failure: one line naming the file/variable/option and what was expected. */
struct Error {
  std::string message;
  /**
   * @brief The failure is a bad value the user gave (an option, or a state file's key), not bad
   * data or a failing system: commands exit 2 for it instead of 1.
   */
  bool usage = false;
};

/** @brief Either a value or an Error (a small stand-in for C++23 std::expected). */
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}      // NOLINT: implicit by design, like expected
  Result(Error error) : state_(std::move(error)) {}  // NOLINT

  /** @brief True when a value is held. */
  [[nodiscard]] bool ok() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return ok(); }

  /** @brief The value; precondition: ok(). */
  T& value() & {
    assert(ok());
    return std::get<T>(state_);
  }
  const T& value() const& {
    assert(ok());
    return std::get<T>(state_);
  }
  T&& value() && {
    assert(ok());
    return std::get<T>(std::move(state_));
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  /** @brief The error; precondition: !ok(). */
  [[nodiscard]] const Error& error() const {
    assert(!ok());
    return std::get<Error>(state_);
  }

 private:
  std::variant<T, Error> state_;
};

/** @brief Result of an operation that yields nothing but may fail. */
struct Ok {};
using Status = Result<Ok>;

/** @brief Builds an Error from a format string and arguments (fmt syntax). */
Error makeError(std::string message);
/** @brief An Error marked as a bad value the user gave (exit 2). */
Error makeUsageError(std::string message);

}  // namespace atmo
