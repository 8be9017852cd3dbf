#pragma once
// The error hierarchy. Every user-facing error is an nefsim::Error whose what() is one
// complete line: where, what is wrong, the offending value and, where it helps, the fix.

#include <stdexcept>
#include <string>

namespace nefsim {

/// A problem with the user's model, input or run: reported, never a crash.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A value that breaks a documented constraint, named as "<object>.<attr>: <message>".
class ValidationError : public Error {
 public:
  ValidationError(std::string object, std::string attr, const std::string& message)
      : Error(object + "." + attr + ": " + message),
        object_(std::move(object)),
        attr_(std::move(attr)),
        message_(message) {}
  const std::string& object() const { return object_; }
  const std::string& attr() const { return attr_; }
  /// The message without the object and attribute prefix.
  const std::string& message() const { return message_; }

 private:
  std::string object_, attr_, message_;
};

/// A model that is well-formed field by field but cannot be built (loops, shapes, solves).
class BuildError : public Error {
 public:
  using Error::Error;
};

/// A failure while a model runs (non-finite state, a node model that throws).
class SimulationError : public Error {
 public:
  using Error::Error;
};

/// An error located in a model file: "<file>:<line>:<col>: <path>: <message>".
class ModelFileError : public Error {
 public:
  ModelFileError(const std::string& file, int line, int col, const std::string& path,
                 const std::string& message)
      : Error(file + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " +
              (path.empty() ? std::string() : path + ": ") + message),
        file_(file),
        line_(line),
        col_(col),
        path_(path) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int col() const { return col_; }
  const std::string& path() const { return path_; }

 private:
  std::string file_;
  int line_, col_;
  std::string path_;
};

/// A broken internal invariant: a bug in nefsim, not in the user's model.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace nefsim
