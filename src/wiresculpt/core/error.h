// Typed exceptions at the library boundary. The library never prints or exits; front ends
// catch these and decide what the user sees (the CLI maps InputError to exit code 2, anything
// else to exit code 1).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace ws {

// Base of every error WireSculpt throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where in an input file a problem was found. Either a 1-based line (text formats) or a byte
// offset (binary formats), or neither when the problem concerns the file as a whole.
struct FileLocation {
  std::optional<std::uint64_t> line;
  std::optional<std::uint64_t> byte_offset;
};

// The input cannot be used: missing or unreadable file, malformed content, a mesh with nothing
// left after repair. what() is the full message, "FILE:LINE: problem" or "FILE: byte N: problem".
class InputError : public Error {
 public:
  InputError(std::string file, std::string problem, FileLocation where = {});
  const std::string& file() const { return file_; }
  const std::string& problem() const { return problem_; }
  const FileLocation& where() const { return where_; }

 private:
  static std::string format(const std::string& file, const std::string& problem,
                            const FileLocation& where);
  std::string file_;
  std::string problem_;
  FileLocation where_;
};

// A user-given option is out of range or inconsistent with the others. When the problem is one
// option's, key() is its params key ("a", "a-star", "K", as in a params file) and the message
// starts with that key ("a must be in [0, 2], got 3"); a front end may show the key as its own
// name for the option (the CLI shows "--a"). key() is empty for problems of no single option.
class OptionError : public Error {
 public:
  explicit OptionError(const std::string& message) : Error(message) {}
  OptionError(std::string key, const std::string& message) : Error(message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// An output file or folder cannot be written. what() is "PATH: reason", the reason as the
// operating system gives it (no space left on device, permission denied).
class OutputError : public Error {
 public:
  OutputError(std::string path, std::string reason)
      : Error(path + ": " + reason), path_(std::move(path)), reason_(std::move(reason)) {}
  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string path_;
  std::string reason_;
};

// A numerical solve failed (factorization not positive definite, NaN in a result).
class SolverError : public Error {
 public:
  using Error::Error;
};

// The work was cancelled through the Progress callback's cancel flag.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

}  // namespace ws
