#pragma once
// One error policy for the whole library: exceptions for bad input, assert for
// internal invariants. The CLI maps each class to an exit code (README.md, "Exit codes").

#include <stdexcept>
#include <string>

namespace topomatch {

/// Base of every error topomatch throws on purpose.
class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A file or argument the user supplied is unusable: missing, unreadable,
/// malformed, unsupported. The message names the file and the reason.
class InputError : public Error {
public:
  using Error::Error;
};

/// A database could not be opened, read or written, or is not a topomatch
/// database. Nothing it already held has been modified.
class DatabaseError : public Error {
public:
  using Error::Error;
};

}  // namespace topomatch
