// Errors are values: every stage returns Result<T>, either the value or an Error whose message says what is
// wrong and what to try. No exceptions cross a stage boundary (the wasm build cannot catch them cheaply).
#pragma once
#include <string>
#include <utility>
#include <variant>

namespace sky {

// What went wrong, in words a person can act on. `kind` lets the CLI choose its exit code.
struct Error {
  enum class Kind { BadArgument, InvalidInput, CannotBuild, Cancelled };
  Kind kind = Kind::InvalidInput;
  std::string message;
};

inline Error invalidInput(std::string message) { return {Error::Kind::InvalidInput, std::move(message)}; }
inline Error cannotBuild(std::string message) { return {Error::Kind::CannotBuild, std::move(message)}; }
inline Error badArgument(std::string message) { return {Error::Kind::BadArgument, std::move(message)}; }
inline Error cancelled() { return {Error::Kind::Cancelled, "cancelled"}; }

template <class T>
class Result {
 public:
  Result(T value) : state_(std::move(value)) {}
  Result(Error error) : state_(std::move(error)) {}
  bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() { return std::get<0>(state_); }
  const T& value() const { return std::get<0>(state_); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() { return value(); }
  const Error& error() const { return std::get<1>(state_); }

 private:
  std::variant<T, Error> state_;
};

}  // namespace sky
